"""Speed and validation fitness and penalties on hand-made summaries (no simulation needed)."""

import json

import jax.numpy as jnp
import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.measures import objectives
from swing_mjx.physics.simulate import COL, NS, Summary

BALL = jnp.asarray([0.2, -1.0, 0.03])
PEN = config.Penalty()


def summary(**kw):
    at = np.zeros(NS)
    at[COL["v_x"]] = 40.0
    at[COL["rc_y"]], at[COL["rc_z"]] = -1.0, 0.03
    base = dict(
        impact=True,
        at_impact=at,
        toe_max=0.05,
        lead_min=-0.04,
        plane_max=160.0,
        torque_peak=np.zeros(4),
        q_min=np.deg2rad([0.0, 20.0, 0.0, 70.0]),
        q_max=np.deg2rad([150.0, 120.0, 90.0, 180.0]),
        chest_gap_min=0.2,
        ball_gap_min=0.0,
        rc_z_min=0.02,
        finite=True,
        sse=np.zeros(3),
        n_ref=0,
        t_start=0.0,
        ref_short=0.0,
    )
    base.update(kw)
    return Summary(**{k: jnp.asarray(v) for k, v in base.items()})


def fitness(s):
    return objectives.score(objectives.SPEED, s, BALL, PEN), objectives.penalties(s, BALL, PEN)


def test_clean_hit_scores_its_speed():
    f, p = fitness(summary())
    assert float(f) == pytest.approx(40.0)
    assert all(float(v) == 0.0 for v in p.values())


def test_penalties_are_graded():
    at = np.asarray(summary().at_impact).copy()
    at[COL["face"]] = PEN.face_tolerance_deg + 4.0
    at[COL["rc_z"]] = 0.03 + PEN.miss_tolerance + 0.1
    q_max = np.deg2rad([150.0, PEN.q_max_deg[1] + 2.0, 90.0, 180.0])  # shoulder 2 deg past its range
    f, p = fitness(summary(at_impact=at, q_max=q_max, chest_gap_min=PEN.arm_torso_clearance - 0.05))
    assert float(p["face"]) == pytest.approx(4.0 * PEN.face_per_deg)
    assert float(p["miss"]) == pytest.approx(0.1 * PEN.miss_per_m, rel=1e-5)
    assert float(p["range"]) == pytest.approx(2.0 * PEN.range_per_deg, rel=1e-5)
    assert float(p["arm_torso"]) == pytest.approx(0.05 * PEN.arm_torso_per_m, rel=1e-5)
    assert float(f) == pytest.approx(40.0 - sum(float(v) for v in p.values()), rel=1e-6)


def test_a_proper_position_at_impact_penalises_loft_and_lie_beyond_tolerance():
    """Dynamic loft 8 deg above the static loft and the toe 3 deg down (within tolerance): only the
    loft pays, for the 2 deg beyond its tolerance; either sign of the change counts."""
    at = np.asarray(summary().at_impact).copy()
    at[COL["loft_change"]] = PEN.loft_tolerance_deg + 2.0
    at[COL["lie"]] = -(PEN.lie_tolerance_deg - 3.0)
    f, p = fitness(summary(at_impact=at))
    assert float(p["loft"]) == pytest.approx(2.0 * PEN.loft_per_deg, rel=1e-6)
    assert float(p["lie"]) == 0.0
    at[COL["loft_change"]], at[COL["lie"]] = -(PEN.loft_tolerance_deg + 1.0), -(PEN.lie_tolerance_deg + 4.0)
    f, p = fitness(summary(at_impact=at))
    assert float(p["loft"]) == pytest.approx(PEN.loft_per_deg, rel=1e-6)
    assert float(p["lie"]) == pytest.approx(4.0 * PEN.lie_per_deg, rel=1e-6)
    assert float(f) == pytest.approx(40.0 - 1.0 - 4.0, rel=1e-6)


def test_no_impact_is_graded_by_how_short_the_club_stayed():
    near = fitness(summary(impact=False, ball_gap_min=0.1))[0]
    far = fitness(summary(impact=False, ball_gap_min=0.7))[0]
    assert float(far) < float(near) < 0.0


def test_non_finite_swings_score_worst():
    f, _ = fitness(summary(finite=False))
    assert float(f) == objectives.WORST
    at = np.asarray(summary().at_impact).copy()
    at[COL["v_x"]] = np.nan
    f2, _ = fitness(summary(at_impact=at))
    assert float(f2) == objectives.WORST
    worst_finite = fitness(summary(impact=False, ball_gap_min=100.0))[0]
    assert float(worst_finite) > objectives.WORST


def test_validation_fitness_is_minus_the_rmse():
    s = summary(sse=np.array([4.0, 16.0, 36.0]) * 10, n_ref=10)  # per-angle RMSE 2, 4, 6 deg
    assert float(objectives.score(objectives.VALIDATE, s, BALL, PEN)) == pytest.approx(-np.sqrt(56 / 3))
    assert objectives.VALIDATE.extra(s)["rmse_deg"] == pytest.approx({"torso": 2.0, "arm": 4.0, "club": 6.0})


def test_validation_charges_the_golfer_time_a_swing_does_not_reach():
    """A swing whose torso turns too late for the horizon (10 ms of the golfer's downswing left)
    or never (BIG) cannot score its partial RMSE: 100 deg per s short, capped at 1 s."""
    rmse = np.sqrt(56 / 3)
    short = summary(sse=np.array([4.0, 16.0, 36.0]) * 10, n_ref=10, ref_short=0.01)
    never = summary(sse=np.zeros(3), n_ref=0, t_start=-1.0, ref_short=1e9)
    assert float(objectives.score(objectives.VALIDATE, short, BALL, PEN)) == pytest.approx(-(rmse + 1.0))
    assert float(objectives.score(objectives.VALIDATE, never, BALL, PEN)) == pytest.approx(-100.0)
    assert objectives.VALIDATE.extra(short)["golfer_time_not_reached_s"] == pytest.approx(0.01)


def _at(**fields):
    at = np.zeros(NS)
    at[COL["v_x"]] = 40.0
    at[COL["rc_y"]], at[COL["rc_z"]] = -1.0, 0.03
    for k, v in fields.items():
        at[COL[k]] = v
    return at


@pytest.mark.parametrize(
    "kw, status, field, value",
    [
        ({}, "impact", "miss_distance_m", 0.0),
        ({"at_impact": _at(rc_y=-1.48)}, "miss", "miss_distance_m", 0.48),
        ({"impact": False, "ball_gap_min": 0.15}, "no_impact", "short_of_ball_m", 0.15),
        ({"finite": False, "at_impact": _at(v_x=np.nan)}, "diverged", None, None),
    ],
)
def test_report_status_names_what_happened_at_the_ball(kw, status, field, value):
    from swing_mjx.evaluation import summary as swing_summary
    from swing_mjx.outputs import report

    r = swing_summary.swing_report(summary(**kw), ball=np.asarray(BALL), miss_tolerance=PEN.miss_tolerance)
    assert r["status"] == status
    if field is not None:
        assert r[field] == pytest.approx(value, abs=1e-6)
    line = report.format_report(r).splitlines()[0]
    assert {"impact": "impact at", "miss": "MISS", "no_impact": "no impact", "diverged": "diverged"}[
        status
    ] in line
    if status == "miss":
        assert "0.480 m from the ball" in line
    text = report.to_json(r)  # strict JSON: a diverged swing's NaN velocity is null
    assert "NaN" not in text and json.loads(text)["status"] == status


def test_strict_json_turns_every_non_finite_number_into_null():
    from swing_mjx.outputs import report

    text = report.to_json(
        {"a": float("nan"), "b": [1.0, float("inf")], "c": np.float32(-np.inf), "d": np.arange(2)}
    )
    assert json.loads(text) == {"a": None, "b": [1.0, None], "c": None, "d": [0, 1]}


def test_validation_result_reports_rmse_scales_and_fit():
    from swing_mjx.evaluation import summary as swing_summary
    from swing_mjx.outputs import report

    s = summary(sse=jnp.asarray([4.0, 16.0, 36.0]) * 10, n_ref=10)
    rep, f = swing_summary.summary_report(objectives.VALIDATE, PEN, s, BALL)
    result = {
        "report": rep,
        "variables": {"tm_scale": 0.981, "omega_scale": 1.004},
        "golfer_fit_r2": {"torso": 0.9991, "arm": 0.9987, "club": 0.9962},
    }
    text = report.format_result(result)
    assert "RMSE to the golfer torso 2.00  arm 4.00  club 6.00 deg" in text
    assert "Tm x0.981, omega_max x1.004" in text and "club 0.9962" in text
    assert f == pytest.approx(-np.sqrt((4 + 16 + 36) / 3)) and "-RMSE deg" in text
