"""Geometry readings as traced model fields (readings.py) and their scoring against the targets."""

import dataclasses

import jax.numpy as jnp
import numpy as np
import pytest

from swing_mjx import geometry, readings, run, simulate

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
    traced = run.summary_jit(su, timing, p, simulate.Ref.none())
    own = run.summary_jit(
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
        readings.build_reading(cfg, {"shoulder_axis_azimuth_deg": 30.0, "top_arm_azimuth_deg": 200.0})


def _result(**over):
    rep = {
        "impact": True,
        "clubhead_velocity_mps": [42.0, -5.0, 4.0],
        "velocity_contribution_mps": {
            "torso": [10, 0, 0],
            "shoulder": [20, -3, 2],
            "arm": [5, 0, 0],
            "wrist": [4, -2, 2],
            "shaft": [3.0, 0, 0],
        },
        "shaft_deflection_cm": {"toe_max": 7.0, "lead_lag_min": -4.0, "lead_at_impact": 4.0},
        "peak_torque_nm": {"torso": 136.0, "shoulder": 85.0, "arm": 40.0, "wrist": 30.0},
        "swing_plane_deg": {"max": 165.0, "at_impact": 130.0},
        "q_min_deg": {"torso": 0.0, "shoulder": 10.0, "arm": -20.0, "wrist": 60.0},
        "penalties": {"miss": 0.0},
        "address": {"hub_height_m": 1.42},
    }
    rep.update(over)
    x = {"onset_torso": 0.0, "onset_shoulder": 0.07, "onset_arm": 0.17, "onset_wrist": 0.16}
    return {"report": rep, "variables": x}


def test_the_papers_swing_meets_every_target():
    m = readings.measures(_result())
    assert m["shaft_share"] == pytest.approx(3.0 / 42.0)
    assert readings.score(m) == 0.0


def test_each_shortfall_is_in_its_own_scale():
    m = readings.measures(_result(clubhead_velocity_mps=[42.0, 2.0, -1.0]))
    s = readings.shortfalls(m)
    assert s["gy_mps"] == pytest.approx(2.0) and s["gz_mps"] == pytest.approx(1.0)
    r = _result(shaft_deflection_cm={"toe_max": 19.0, "lead_lag_min": -12.0, "lead_at_impact": 9.0})
    s = readings.shortfalls(readings.measures(r))
    assert (s["toe_max_cm"], s["lag_min_cm"], s["lead_at_impact_cm"]) == pytest.approx((2.0, 2.0, 0.5))
    late = _result()
    late["variables"]["onset_torso"] = 0.1  # after the shoulder: not proximal to distal
    assert readings.shortfalls(readings.measures(late))["onset_inversion_s"] == pytest.approx(3.0)
    assert readings.score(readings.measures(_result(impact=False))) >= 100 * len(readings.TARGETS)
