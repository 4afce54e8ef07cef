"""The clubhead-velocity split and the generators' work (contributions.py) on cases known by hand."""

import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.measures import contributions
from swing_mjx.measures.trajectory import Trajectory
from swing_mjx.names import JOINTS
from swing_mjx.physics import controls, model, native, simulate
from swing_mjx.physics.simulate import COL


def _swing(built, cfg, n_steps=1500):
    return native.trajectory(built, cfg, controls.from_config(controls.Timing, cfg.timing), n_steps)


def test_split_sums_to_the_clubhead_velocity(built, cfg):
    rows, qpos, qvel = _swing(built, cfg)
    t = rows[:, COL["t"]]
    for k in (200, 900, 1400):  # at sample times the split needs no interpolation
        split = contributions.velocity_split(built, qpos, qvel, t, t[k])
        v = rows[k, [COL["v_x"], COL["v_y"], COL["v_z"]]]
        assert split.sum(axis=0) == pytest.approx(v, abs=1e-9)
    # between samples it is interpolated like the outcome values
    mid = 0.5 * (t[900] + t[901])
    split = contributions.velocity_split(built, qpos, qvel, t, mid)
    v = 0.5 * (rows[900, COL["v_x"] : COL["v_z"] + 1] + rows[901, COL["v_x"] : COL["v_z"] + 1])
    assert split.sum(axis=0) == pytest.approx(v, abs=1e-9)


def test_a_rigid_club_has_no_shaft_term(cfg):
    c = config.merge(cfg, {"shaft": {"flex": "rigid"}})
    b = model.build(c)
    rows, qpos, qvel = _swing(b, c, 600)
    split = contributions.velocity_split(b, qpos, qvel, rows[:, COL["t"]], rows[500, COL["t"]])
    assert np.all(split[4] == 0.0)
    assert np.linalg.norm(split[:4].sum(axis=0)) > 1.0


def test_generator_work_by_hand():
    """Constant torques (10, 20, 30, 40 N m) at constant speeds (2, -1, 0, 1 rad/s) for 50 ms."""
    n, dt = 100, 0.001
    rows = np.zeros((n, simulate.NS))
    rows[:, COL["t"]] = np.arange(n) * dt
    rows[:, COL["tau_torso"] : COL["tau_wrist"] + 1] = [10.0, 20.0, 30.0, 40.0]
    rows[:, COL["qd_torso"] : COL["qd_wrist"] + 1] = [2.0, -1.0, 0.0, 1.0]
    w = contributions.generator_work(rows, 0.05, dt)
    assert w == pytest.approx([1.0, -1.0, 0.0, 2.0])
    assert contributions.generator_work(rows, None, dt) == pytest.approx(2 * w)


def test_generator_peaks_by_hand():
    """Each generator's torque a triangle peaking at its own step; its joint's speed t - 0.02 s
    (so the speed at a peak is known); a larger torque after impact is not a peak before it."""
    n, dt = 100, 0.001
    rows = np.zeros((n, simulate.NS))
    t = np.arange(n) * dt
    rows[:, COL["t"]] = t
    peaks = [10, 25, 40, 55]  # the steps of the peaks: 0.010, 0.025, 0.040, 0.055 s
    for j, k in enumerate(peaks):
        rows[:, COL["tau_torso"] + j] = 100.0 - np.abs(np.arange(n) - k)
        rows[:, COL["qd_torso"] + j] = t - 0.02
    rows[70:, COL["tau_wrist"]] = 500.0  # after impact
    when, speed = contributions.generator_peaks(rows, 0.06)
    assert when == pytest.approx(t[peaks]) and speed == pytest.approx(t[peaks] - 0.02)
    assert speed[0] < 0 < speed[1]  # the torso's peak while its joint turns back: lengthening
    when, _ = contributions.generator_peaks(rows, None)
    assert when[3] == pytest.approx(0.07)


def test_report_without_impact_has_no_split(built, cfg):
    rows, qpos, qvel = _swing(built, cfg, 50)
    r = contributions.report(Trajectory(built, rows, qpos, qvel, None))
    assert r["velocity_contribution_mps"] is None
    assert set(r["generator_work_j"]) == set(r["peak_torque_joint_speed_radps"]) == set(JOINTS)


def test_kick_is_the_lead_deflections_rate_at_impact():
    """On rows whose lead deflection is known by hand, a quadratic in time, the kick is its slope at
    impact, between the stored steps too; a constant deflection has none."""
    from swing_mjx.physics.simulate import NS

    t = np.arange(0.0, 0.3, 0.0005)
    rows = np.zeros((len(t), NS))
    rows[:, COL["t"]] = t
    rows[:, COL["lead"]] = 0.5 * 40.0 * t**2 - 0.2 * t  # d/dt = 40 t - 0.2 m/s
    for t_imp in (0.2, 0.25025, 0.12345):
        assert contributions.kick(rows, t_imp) == pytest.approx(40.0 * t_imp - 0.2, abs=1e-9)
    rows[:, COL["lead"]] = 0.04
    assert contributions.kick(rows, 0.2) == 0.0


def test_the_report_carries_the_kick_and_a_rigid_club_has_none(built, cfg):
    rows, qpos, qvel = _swing(built, cfg)
    t_imp = float(rows[1200, COL["t"]])
    rep = contributions.report(Trajectory(built, rows, qpos, qvel, t_imp))
    lead = rows[:, COL["lead"]]
    by_hand = (lead[1201] - lead[1199]) / (rows[1201, COL["t"]] - rows[1199, COL["t"]])
    assert rep["kick_mps"] == pytest.approx(by_hand, rel=1e-9)
    assert abs(rep["kick_mps"]) > 0.01
    c = config.merge(cfg, {"shaft": {"flex": "rigid"}})
    b = model.build(c)
    rows, qpos, qvel = _swing(b, c, 600)
    assert contributions.report(Trajectory(b, rows, qpos, qvel, float(rows[500, COL["t"]])))[
        "kick_mps"
    ] == pytest.approx(0.0, abs=1e-9)
    assert contributions.report(Trajectory(b, rows, qpos, qvel, None))["kick_mps"] is None
