"""Speed and validation fitness and penalties on hand-made summaries (no simulation needed)."""

import jax.numpy as jnp
import numpy as np
import pytest

from swing_mjx import config, objectives
from swing_mjx.simulate import COL, NS, Summary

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
        rc_x_max=0.5,
        rc_z_min=0.02,
        finite=True,
        sse=np.zeros(3),
        n_ref=0,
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


def test_no_impact_is_graded_by_how_short_the_club_stayed():
    near = fitness(summary(impact=False, rc_x_max=0.1))[0]
    far = fitness(summary(impact=False, rc_x_max=-0.5))[0]
    assert float(far) < float(near) < 0.0


def test_non_finite_swings_score_worst():
    f, _ = fitness(summary(finite=False))
    assert float(f) == objectives.WORST
    at = np.asarray(summary().at_impact).copy()
    at[COL["v_x"]] = np.nan
    f2, _ = fitness(summary(at_impact=at))
    assert float(f2) == objectives.WORST
    worst_finite = fitness(summary(impact=False, rc_x_max=-100.0))[0]
    assert float(worst_finite) > objectives.WORST


def test_validation_fitness_is_minus_the_rmse():
    s = summary(sse=np.array([4.0, 16.0, 36.0]) * 10, n_ref=10)  # per-angle RMSE 2, 4, 6 deg
    assert float(objectives.score(objectives.VALIDATE, s, BALL, PEN)) == pytest.approx(-np.sqrt(56 / 3))
    assert objectives.VALIDATE.extra(s)["rmse_deg"] == pytest.approx({"torso": 2.0, "arm": 4.0, "club": 6.0})
