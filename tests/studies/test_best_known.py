"""The best-known optimum file: it belongs to the default's problem, its genes give the fitness it
states at the search's step and by the report, and a config of another problem is never compared
with it."""

import json

import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.evaluation import analysis
from swing_mjx.search import native_search, problem
from swing_mjx.studies import best_known


@pytest.fixture(scope="module")
def stored():
    return best_known.load()


def test_the_default_problem_is_the_files(stored):
    cfg = config.load(stored.config)
    assert (
        best_known.differences(cfg, stored) == []
    )  # else: earn it again (experiments/2026-12-22_best_known)
    assert best_known.of(cfg) == stored
    # the search's own settings do not change the problem
    searched = config.load(stored.config, ['optimiser.strategy="cmaes"', "optimiser.seed=3", "sim.dt=0.001"])
    assert best_known.of(searched) == stored


def test_the_balls_settings_are_part_of_a_problem_only_where_it_flies():
    """The speed objective never flies the ball, so its settings are not the speed problem's; under
    `carry` they are."""
    speed = config.load("configs/paper.toml", ['ball.aero="smits_smith_1994"'])
    assert not any(k.startswith("ball.") for k in best_known.problem_keys(speed))
    carry = config.load("configs/carry.toml")
    assert best_known.problem_keys(carry)["ball.aero"] == "bearman_harvey_1976"


def test_another_problem_is_not_compared(stored):
    for override in ('shaft.flex="S"', "penalty.face_per_deg=2.0", "optimiser.onset_bounds=[0.0, 0.3]"):
        cfg = config.load(stored.config, [override])
        assert best_known.of(cfg) is None
        assert best_known.differences(cfg, stored) == [override.split("=")[0]]


def test_its_genes_give_its_fitness(stored):
    step = stored.search_step
    cfg = config.load(
        stored.config,
        [
            f'sim.integrator="{step["integrator"]}"',
            f"sim.dt={step['dt']}",
            f'optimiser.engine="{step["engine"]}"',
        ],
    )
    prob = problem.make_problem(cfg)
    x = stored.genes_of(prob.names)
    assert np.all((x >= prob.lo) & (x <= prob.hi))
    f = float(native_search.evaluate(prob, x[None])[0][0])
    assert f == pytest.approx(stored.search_fitness, abs=2e-3)
    rep, _ = analysis.analyse(prob, x)
    assert rep["fitness"] == pytest.approx(stored.report_fitness, abs=2e-3)
    # and it is at least as good as the default's own member, the paper's GA's optimum
    assert stored.report_fitness >= analysis.analyse(prob, analysis.config_member(prob))[0]["fitness"]


def test_a_broken_file_is_one_line(tmp_path):
    bad = tmp_path / "best_known.json"
    bad.write_text(json.dumps({"genes": {}}))
    with pytest.raises(config.ConfigError, match="cannot read"):
        best_known.load(bad)
    with pytest.raises(config.ConfigError, match="no gene onset_torso"):
        best_known.BestKnown(**{**json.loads(best_known.PATH.read_text()), "genes": {}}).genes_of(
            ("onset_torso",)
        )


def test_a_run_says_where_it_ended_against_the_best_known(stored):
    """A run of the default's problem at the file's step is compared with it: reached within 0.01,
    below it (another optimum), or above it (to be earned again); another problem, another step or
    a jittered mean is not compared."""
    from swing_mjx.outputs import report

    cfg = config.load(stored.config)
    reached = best_known.standing(cfg, stored.search_fitness - 0.004)
    assert reached["below"] == pytest.approx(0.004) and reached["report_fitness"] == stored.report_fitness
    assert report.best_known_line(reached).endswith("this run reached it")
    below = report.best_known_line(best_known.standing(cfg, stored.search_fitness - 0.093))
    assert "this run ended 0.093 below it: another optimum, or a search stopped early" in below
    above = report.best_known_line(best_known.standing(cfg, stored.search_fitness + 0.05))
    assert "this run is 0.050 above it: earn it again" in above
    for override in ('shaft.flex="rigid"', "sim.dt=0.001", "optimiser.timing_jitter_ms=1.0"):
        assert best_known.standing(config.load(stored.config, [override]), 30.0) is None
    text = report.format_result({"report": {"impact": False, "status": "no_impact"}, "best_known": reached})
    assert "best known" in text and "this run reached it" in text
