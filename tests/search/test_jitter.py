"""The fitness as a golfer repeats the swing (jitter.py): its perturbations, and the same means on
both engines."""

import numpy as np
import pytest

from swing_mjx import cli, config
from swing_mjx.evaluation import analysis
from swing_mjx.search import jitter, native_search, problem

NAMES = ("onset_torso", "onset_arm", "duration_torso", "tm_scale")


def test_the_perturbations_come_in_opposite_pairs_on_the_searched_timed_genes_only():
    lo, hi = np.array([0.0, 0.1, 0.0, 0.7]), np.array([0.25, 0.1, 0.4, 1.3])  # onset_arm held
    moves = jitter.offsets(NAMES, lo, hi, 1.0, 4000, seed=3)
    assert moves.shape == (4000, 4)
    np.testing.assert_array_equal(moves[0::2], -moves[1::2])
    assert np.all(moves[:, 1] == 0) and np.all(moves[:, 3] == 0)
    assert np.std(moves[:, 0]) == pytest.approx(1e-3, rel=0.05)  # 1 ms
    np.testing.assert_array_equal(moves, jitter.offsets(NAMES, lo, hi, 1.0, 4000, seed=3))
    assert not np.array_equal(moves, jitter.offsets(NAMES, lo, hi, 1.0, 4000, seed=4))
    assert jitter.offsets(NAMES, lo, hi, 1.0, 5, seed=0).shape == (5, 4)  # an odd count: one unpaired
    assert jitter.offsets(NAMES, lo, hi, 0.0, 8, seed=0) is None


def test_a_linear_score_pools_to_its_value_at_the_member_and_the_copies_stay_in_bounds():
    """Pairs of opposite sign cancel in the mean of a linear function of the genes; a copy moved
    past a bound is clipped to it."""
    lo, hi = np.zeros(4), np.array([0.25, 0.25, 0.4, 1.3])
    moves = jitter.offsets(NAMES, lo, hi, 2.0, 8, seed=0)
    x = np.array([[0.1, 0.12, 0.2, 1.0], [0.05, 0.2, 0.3, 0.9]])
    copies = jitter.spread(x, moves, lo, hi)
    assert copies.shape == (16, 4)
    np.testing.assert_allclose(copies[:8] - x[0], moves, atol=1e-15)
    weights = np.array([3.0, -2.0, 0.5, 7.0])
    np.testing.assert_allclose(jitter.pooled(copies @ weights, 8), x @ weights, atol=1e-12)
    edge = jitter.spread(np.array([[0.0, 0.25, 0.0, 1.3]]), moves, lo, hi)
    assert np.all(edge >= lo) and np.all(edge <= hi)


@pytest.fixture(scope="module")
def jittered(cfg, su):
    opt = {
        "strategy": "ga",
        "population": 6,
        "generations": 1,
        "timing_jitter_ms": 1.0,
        "timing_jitter_samples": 4,
    }
    return problem.make_problem(config.merge(cfg, {"optimiser": opt}), su)


def test_each_engine_scores_a_member_as_the_mean_of_its_perturbed_swings(jittered, params):
    """The C engine's jittered fitness is the mean of its unperturbed fitness of the four moved
    swings, and MJX's jittered batch gives the same means (float32 against float64)."""
    x0 = analysis.config_member(jittered)
    moves = jitter.of_problem(jittered)
    copies = np.clip(x0 + moves, jittered.lo, jittered.hi)
    plain = problem.make_problem(config.merge(jittered.cfg, {"optimiser": {"timing_jitter_ms": 0.0}}))
    one_by_one = native_search.evaluate(plain, copies)
    pooled = native_search.evaluate(jittered, x0[None])
    for got, each in zip(pooled, one_by_one):
        assert float(got[0]) == pytest.approx(float(np.mean(each)), abs=1e-9)
    import jax

    on_mjx = jax.jit(problem.batch_evaluate(jittered, 1))(x0[None], params)
    for mjx, c in zip(on_mjx, pooled):
        assert float(mjx[0]) == pytest.approx(float(c[0]), abs=0.05 + 0.01 * abs(float(c[0])))


def test_jitter_costs_the_default_more_the_larger_it_is(jittered):
    """The default's optimum loses at most 1.45 m/s to one gene moved by 1 ms (the report's
    `timing_sensitivity`): the mean over a 1 ms jitter costs it some of that (0.64 m/s measured at
    this Euler step), and half the jitter less (0.20)."""
    x0 = analysis.config_member(jittered)
    plain = problem.make_problem(config.merge(jittered.cfg, {"optimiser": {"timing_jitter_ms": 0.0}}))
    half = problem.make_problem(config.merge(jittered.cfg, {"optimiser": {"timing_jitter_ms": 0.5}}))
    unjittered = float(native_search.evaluate(plain, x0[None])[0][0])
    cost = unjittered - float(native_search.evaluate(jittered, x0[None])[0][0])
    cost_half = unjittered - float(native_search.evaluate(half, x0[None])[0][0])
    assert 0.1 < cost < 1.5 and 0.0 < cost_half < cost


@pytest.mark.parametrize(
    "key, value", [("timing_jitter_ms", "-1"), ("timing_jitter_samples", "0"), ("timing_jitter_seed", "-2")]
)
def test_a_bad_jitter_setting_is_one_line(key, value, capsys):
    rc = cli.main(["simulate", "configs/paper.toml", "--set", f"optimiser.{key}={value}"])
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and key in err


def test_a_jittered_run_says_so_in_its_result(tmp_path, capsys):
    from conftest import TINY

    out = tmp_path / "run"
    sets = [
        *TINY,
        "optimiser.generations=1",
        'optimiser.engine="native"',
        "optimiser.timing_jitter_ms=1",
        "optimiser.timing_jitter_samples=2",
    ]
    rc = cli.main(
        ["optimise", "configs/quick.toml", "--out", str(out)] + sum([["--set", s] for s in sets], [])
    )
    text = capsys.readouterr().out
    import json

    best = json.loads((out / "best.json").read_text())
    assert rc == 0 and best["timing_jitter"] == {"ms": 1.0, "samples": 2, "seed": 0}
    assert "timing jitter      fitness" in text and "N(0, 1 ms)" in text
