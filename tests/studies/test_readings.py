"""Geometry readings as traced model fields (readings.py) and their scoring against the targets."""

import dataclasses

import jax.numpy as jnp
import numpy as np
import pytest

from swing_mjx.physics import geometry, simulate
from swing_mjx.search import problem
from swing_mjx.studies import readings

OTHER = {
    "wrist_axis_deg": 25.0,
    "address_q_arm_deg": 80.0,
    "top_arm_elevation_deg": 12.0,
    "ball_offset": [0.05, 0, 0],
}


@pytest.mark.slow  # two whole-horizon compiles (~2.5 min on 2 cores): make test-all
def test_a_traced_reading_runs_as_its_own_model(cfg, built, su, params, timing):
    """One compiled simulation, another reading's frames and axes passed in as values, gives what
    that reading's own model gives."""
    c, b = readings.build_reading(cfg, OTHER)
    assert readings.same_structure(built, b)
    assert not np.allclose(b.mj.body_quat, built.mj.body_quat)
    p = dataclasses.replace(params, geometry=simulate.GeometryParams.from_built(b))
    traced = problem.summary_jit(su, timing, p, simulate.Ref.none())
    own = problem.summary_jit(
        simulate.setup(b, c), timing, simulate.default_params(b, c.timing), simulate.Ref.none()
    )
    assert bool(own.impact) and bool(traced.impact)
    # float32 over ~1700 steps, constants folded differently: equal to 1e-4, where a wrong frame or
    # axis differs at order 1
    for f in (
        "at_impact",
        "toe_max",
        "lead_min",
        "plane_max",
        "torque_peak",
        "q_min",
        "q_max",
        "chest_gap_min",
    ):
        np.testing.assert_allclose(getattr(traced, f), getattr(own, f), rtol=1e-4, atol=1e-4, err_msg=f)


def test_stack_puts_readings_on_a_leading_axis(cfg, built):
    _, b = readings.build_reading(cfg, OTHER)
    g = readings.stack([simulate.GeometryParams.from_built(x) for x in (built, b, built)])
    assert g.body_quat.shape == (3,) + built.mj.body_quat.shape
    assert jnp.allclose(g.ball[1], jnp.asarray(b.ball))


def test_unbuildable_readings_are_named(cfg):
    with pytest.raises(geometry.GeometryError, match="behind the golfer"):
        readings.build_reading(
            cfg,
            {"shoulder_axis_azimuth_deg": 30.0, "top_arm_azimuth_deg": 200.0, "top_arm_elevation_deg": 23.46},
        )


@pytest.mark.slow  # two compiles of the batched evaluation (~1 min on 2 cores): make test-all
def test_readings_are_searched_as_a_sweeps_points():
    """optimise_readings runs the paper's GA through the sweep's multi-point search: with common
    random numbers, a reading's result is the one it gets searched alone, whatever the config's
    strategy says."""
    from conftest import TINY

    from swing_mjx import config

    cfg = config.load("configs/quick.toml", TINY + ['optimiser.strategy="cmaes"'])
    prob = problem.make_problem(cfg)
    _, other = readings.build_reading(cfg, OTHER)
    both = readings.stack([simulate.GeometryParams.from_built(b) for b in (prob.setup.built, other)])
    alone = readings.stack([simulate.GeometryParams.from_built(prob.setup.built)])
    best_x, best_f = readings.optimise_readings(prob, both, 8, 2, 3, log=lambda s: None)
    one_x, one_f = readings.optimise_readings(prob, alone, 8, 2, 3, log=lambda s: None)
    assert best_x.shape == (2, len(prob.names)) and best_f.shape == (2,)
    np.testing.assert_allclose(best_x[0], one_x[0], rtol=1e-6)
    assert best_f[0] == pytest.approx(float(one_f[0]), abs=1e-4)
    assert best_f[1] != pytest.approx(float(best_f[0]), abs=1e-6)  # the other reading is another swing


def test_drawn_readings_are_a_latin_hypercube_inside_the_ranges():
    """`draw`: n readings, each key's n values one in each of n equal bins of its range."""
    rows = readings.draw(16, seed=3)
    assert len(rows) == 16
    for key, (lo, hi) in readings.RANGES.items():
        bins = sorted(int((r[key] - lo) / (hi - lo) * 16) for r in rows)
        assert bins == list(range(16)), key


def test_a_reading_that_cannot_be_built_says_why(cfg):
    """`build_one`: a top arm that makes no such angle with the shoulder axis is one line, not an error."""
    row = {k: (lo + hi) / 2 for k, (lo, hi) in readings.RANGES.items()} | {"arm_cone_deg": 179.0}
    got = readings.build_one(row, cfg, 0.0, False)
    assert got == "no top arm at that elevation makes that angle with Sz"
