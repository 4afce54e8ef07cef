"""The clubhead-velocity split and the generators' work (contributions.py) on cases known by hand."""

import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.measures import contributions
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
    r = contributions.report(built, rows, qpos, qvel, None)
    assert r["velocity_contribution_mps"] is None
    assert set(r["generator_work_j"]) == set(r["peak_torque_joint_speed_radps"]) == set(JOINTS)
