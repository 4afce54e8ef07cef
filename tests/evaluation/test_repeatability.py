"""A report's timing sensitivity (repeatability.py): the copies moved, the losses by hand, and the
default's knife edge."""

import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.evaluation import analysis, repeatability
from swing_mjx.outputs import report
from swing_mjx.search import problem


def test_the_losses_of_four_copies_known_by_hand():
    labels = [("onset_torso", -1.0), ("onset_torso", 1.0), ("onset_arm", -1.0), ("onset_arm", 1.0)]
    sens = repeatability.losses(10.0, np.array([9.0, 7.0, 10.5, 8.0]), labels, 1.0)
    assert sens["worst_loss"] == 3.0 and sens["worst_gene"] == "onset_torso" and sens["worst_shift_ms"] == 1.0
    assert sens["median_loss"] == 1.5  # losses 1, 3, -0.5, 2
    assert sens["losses"]["onset_arm -1 ms"] == -0.5
    assert repeatability.losses(10.0, np.array([]), [], 1.0) is None
    line = report.sensitivity_line(sens, "m/s")
    assert "worst loss 3.00 m/s (onset_torso +1 ms), median 1.50" in line


@pytest.fixture(scope="module")
def paper():
    """The default at the search's own step (RK4 0.5 ms), the torso's onset held at its own 0.014567 s."""
    held = {"optimiser": {"onset_fixed": [0.014567, -1, -1, -1]}}
    return problem.make_problem(config.merge(config.load("configs/paper.toml"), held))


def test_every_searched_timed_gene_moves_both_ways_inside_its_range(paper):
    x0 = analysis.config_member(paper)
    for gene in ("onset_wrist", "duration_wrist"):  # the default's are at their lower bound
        x0[paper.names.index(gene)] = 0.1
    x0[paper.names.index("onset_arm")] = paper.lo[paper.names.index("onset_arm")] + 0.0005  # near its bound
    copies, labels = repeatability.moved(paper, x0, 1.0)
    genes = [g for g, _ in labels]
    assert "onset_torso" not in genes  # held
    assert labels.count(("onset_arm", 1.0)) == 1 and ("onset_arm", -1.0) not in labels  # -1 ms is below 0
    assert len(labels) == 13 and copies.shape == (13, x0.size)
    for x, (g, s) in zip(copies, labels):
        changed = np.flatnonzero(x != x0)
        assert [paper.names[i] for i in changed] == [g]
        assert x[changed[0]] - x0[changed[0]] == pytest.approx(s / 1000.0)


def test_the_defaults_timing_tolerance(paper):
    """One gene moved by 1 ms costs the default's optimum at most 1.45 m/s at the search's step
    (`M_Arm`'s onset a millisecond late; median 0.13), where the default before 2026-12-24 lost up
    to 27 m/s (experiments/2026-12-23_timing_tolerance). Its generators stay on past impact, so
    their durations cost nothing, and `M_Wrist` switched on for a millisecond costs 0.7."""
    sens = repeatability.timing_sensitivity(paper, analysis.config_member(paper))
    assert sens["fitness"] == pytest.approx(38.29, abs=0.05)
    assert 1.0 < sens["worst_loss"] < 2.0 and sens["median_loss"] < 0.3  # 1.45 and 0.13 measured
    assert sens["losses"]["onset_arm +1 ms"] == pytest.approx(sens["worst_loss"])
    assert sens["losses"]["duration_torso +1 ms"] == pytest.approx(0.0, abs=1e-3)
    text = report.format_report({"impact": False, "status": "no_impact", "timing_sensitivity": sens})
    assert "timing sensitivity" in text
