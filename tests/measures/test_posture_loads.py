"""The golfer's posture (posture.py) and the grip's load (loads.py) on poses and laws known by hand."""

import dataclasses
import json

import mujoco
import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.measures import checks, loads, posture
from swing_mjx.measures.trajectory import Trajectory
from swing_mjx.outputs import report
from swing_mjx.physics import controls, model, native
from swing_mjx.physics.simulate import COL, COLUMNS
from swing_mjx.studies import readings


def test_club_lie_by_hand():
    """A shaft rising 58 deg toward the golfer (+y) over a sole line pointing to the toe (-y)."""
    up = np.array([0.0, np.cos(np.radians(58.0)), np.sin(np.radians(58.0))])
    assert posture.club_lie_deg(up, np.array([0.0, -1.0, 0.0])) == pytest.approx(58.0)
    assert posture.club_lie_deg(up, np.array([0.0, 1.0, 0.0])) == pytest.approx(122.0)  # sole reversed


def test_address_of_a_straight_wrist(cfg):
    """Wrist straight at the address: the hub puts the clubhead point at the ball's height, the lie
    is the shaft's own elevation (its sole line is horizontal in its vertical plane)."""
    b = model.build(config.merge(cfg, {"geometry": {"address_wrist_deg": 0.0}}))
    at = posture.address(b)
    d = mujoco.MjData(b.mj)
    d.qpos[:] = model.paper_q_to_qpos(b.address_q, b.mj.nq)
    mujoco.mj_kinematics(b.mj, d)
    wrist = d.xpos[b.mj.body("club_proximal").id]
    distal = b.mj.body("club_distal").id
    rc = d.xpos[distal] + d.xmat[distal].reshape(3, 3)[:, 2] * b.head_depth
    rise = wrist - rc
    assert rc[2] == pytest.approx(cfg.geometry.ball_height, abs=1e-7)
    assert at["lie_deg"] == pytest.approx(np.degrees(np.arctan2(rise[2], np.hypot(*rise[:2]))), abs=1.0)
    assert at["hub_height_m"] == pytest.approx(b.geom.hub[2])
    assert at["ball_out_m"] == pytest.approx(np.hypot(*b.ball[:2]))


def _rows(times, head_height=None) -> np.ndarray:
    """Rows as simulate.COLUMNS with only the times and the clubhead point's height set."""
    rows = np.zeros((len(times), len(COLUMNS)))
    rows[:, COL["t"]] = times
    if head_height is not None:
        rows[:, COL["rc_z"]] = head_height
    return rows


def test_impact_pose_is_interpolated(cfg):
    """Two states, the address and the same pose 10 cm higher (the hub's height is not a joint, so
    the butt is lifted by moving the model): the impact halfway reads the butt 5 cm up."""
    b = model.build(cfg)
    q = model.paper_q_to_qpos(b.address_q, b.mj.nq)
    low = posture.impact(b, _rows([0.0, 1.0]), np.stack([q, q]), 0.5)
    m = b.mj
    body = m.body("torso").id
    m.body_pos[body, 2] += 0.1
    try:
        both = posture.impact(b, _rows([0.0, 1.0]), np.stack([q, q]), 0.0)
    finally:
        m.body_pos[body, 2] -= 0.1
    assert both["butt_height_m"] == pytest.approx(low["butt_height_m"] + 0.1, abs=1e-9)
    assert both["shaft_below_horizontal_deg"] == pytest.approx(low["shaft_below_horizontal_deg"], abs=1e-9)
    assert low["head_rise_m"] == pytest.approx(0.0, abs=1e-12)  # the same pose twice: no rise


def _head_height(b, state) -> float:
    d = mujoco.MjData(b.mj)
    d.qpos[:] = state
    mujoco.mj_kinematics(b.mj, d)
    distal = b.mj.body("club_distal").id
    return float((d.xpos[distal] + d.xmat[distal].reshape(3, 3)[:, 2] * b.head_depth)[2])


def test_head_rise_by_hand(cfg):
    """The address, then the same pose with the wrist cocked 90 deg more about its hinge (the club
    swung up, as from a hip-high top): the rise is the clubhead point's climb between them, up to
    the step before impact."""
    b = model.build(cfg)
    q = model.paper_q_to_qpos(b.address_q, b.mj.nq)
    up = q.copy()
    up[3] -= np.radians(90.0)
    low, high = _head_height(b, q), _head_height(b, up)
    assert high - low > 0.3  # the club swung up
    times = [0.0, 1.0, 2.0]
    rising = posture.impact(b, _rows(times, [low, high, low]), np.stack([q, up, q]), 1.5)
    assert rising["head_rise_m"] == pytest.approx(high - low, abs=1e-12)
    falling = posture.impact(b, _rows(times, [high, low, low]), np.stack([up, q, q]), 1.5)
    assert falling["head_rise_m"] == pytest.approx(0.0, abs=1e-12)


def test_the_rows_clubhead_height_is_the_models(built, swing):
    """The rise is read from the rows' clubhead point: the same point the model puts at each state."""
    rows, qpos, _ = swing
    for k in (0, 300, 650):
        assert rows[k, COL["rc_z"]] == pytest.approx(_head_height(built, qpos[k]), abs=1e-9)


def test_cocked_for_lie_stands_the_club_at_its_lie(cfg):
    """The default's cock is the one this search finds for a 58 deg lie; another lie, another cock."""
    c, b = readings.cocked_for_lie(cfg, {}, 58.0)
    assert posture.address(b)["lie_deg"] == pytest.approx(58.0, abs=0.1)
    assert c.geometry.address_wrist_deg == pytest.approx(cfg.geometry.address_wrist_deg, abs=1e-9)
    c56, b56 = readings.cocked_for_lie(cfg, {}, 56.0)
    assert posture.address(b56)["lie_deg"] == pytest.approx(56.0, abs=0.1)
    assert abs(c56.geometry.address_wrist_deg - c.geometry.address_wrist_deg) > 1.0


def test_posture_report_flags_what_lies_outside(built):
    rep = posture.report(Trajectory(built, _rows([0.0, 1.0]), np.zeros((2, built.mj.nq)), None, None))[
        "posture"
    ]
    assert rep["impact"] is None
    assert set(rep["address"]["values"]) == set(posture.ADDRESS_RANGES)
    measured = checks.address_measures({"posture": rep})
    assert measured["hub_height_m"] == pytest.approx(built.geom.hub[2])
    assert np.isnan(measured["butt_height_m"])  # no impact
    assert checks.address_measures({"address": {"hub_height_m": 1.4}})["hub_height_m"] == 1.4
    lines = posture.format_posture(rep)
    assert len(lines) == 1 and "lie_deg" in lines[0]
    # an impact block as a report's JSON gives it back: the open end of head_rise_m's range is null
    rep["impact"] = {
        "values": {"butt_height_m": 0.9, "shaft_below_horizontal_deg": 55.0, "head_rise_m": 0.99},
        "ranges": {
            "butt_height_m": [0.75, 1.05],
            "shaft_below_horizontal_deg": [45, 65],
            "head_rise_m": [None, 0.2],
        },
        "pass": {"butt_height_m": True, "shaft_below_horizontal_deg": True, "head_rise_m": False},
    }
    lines = posture.format_posture(json.loads(report.to_json(rep)))
    assert "head_rise_m 0.99 (<= 0.2 OUTSIDE)" in lines[1]


@pytest.fixture(scope="module")
def swing(built, cfg):
    return native.trajectory(built, cfg, controls.from_config(controls.Timing, cfg.timing), 700)


def test_the_pull_is_the_clubs_momentum_rate(built, cfg):
    """Two ways to the same force: MuJoCo's inverse dynamics (cfrc_int) at each state against the
    difference of the club's momentum the paper's radial force is read from. The radial force of a
    row is the backward difference over the step before it, so the mean of two rows' is the central
    difference at the state between them. The wrist's stops are off here: a stop's damping switches
    on within a step, and no difference quotient follows a jump."""
    off = {
        k: 0.0
        for k in ("wrist_stop_stiffness", "wrist_stop_damping", "wrist_max_stiffness", "wrist_max_damping")
    }
    c = config.merge(cfg, {"passive": off})
    rows, qpos, qvel = native.trajectory(built, c, controls.from_config(controls.Timing, c.timing), 700)
    series = loads.grip_series(built, rows, qpos, qvel, c.passive)
    pull = series[1:-1, 0]
    central = 0.5 * (rows[1:-1, COL["radial"]] + rows[2:, COL["radial"]])
    assert np.max(np.abs(pull)) > 50.0
    assert np.max(np.abs(pull - central)) < 0.01 * np.max(np.abs(central)) + 1.0


def test_the_couple_about_the_hinge_is_the_wrists_torque(built, cfg, swing):
    """A hinge passes no couple about its own axis but its actuator's: the grip's couple along the
    wrist axis is the wrist's muscle torque plus its stops, whatever the swing does."""
    rows, qpos, qvel = swing
    stopped = dataclasses.replace(cfg.passive, wrist_min_deg=150.0, wrist_stop_stiffness=500.0)
    series = loads.grip_series(built, rows, qpos, qvel, stopped)
    ctrl = loads.controls_of(rows, qpos, qvel, stopped)
    m = built.mj
    hinge = m.jnt_axis[m.joint("wrist").id]  # in Club_Proximal's frame
    couple = np.stack([series[:, 4], series[:, 3], series[:, 5]], axis=1)  # about x, y, z
    assert np.max(np.abs(ctrl[:, 3])) > 10.0
    assert couple @ hinge == pytest.approx(ctrl[:, 3], abs=1e-6)
    assert series[:, 6] == pytest.approx(ctrl[:, 3], abs=1e-6)


def test_grip_report_and_line(built, cfg, swing):
    rows, qpos, qvel = swing
    t_imp = float(rows[600, COL["t"]])
    grip = loads.report(Trajectory(built, rows, qpos, qvel, t_imp), cfg.passive)["grip_load"]
    assert set(loads.COMPONENTS) <= set(grip)
    assert all(grip[c]["peak_time_s"] <= t_imp + 1e-9 for c in loads.COMPONENTS)
    assert "pull" in loads.format_grip(grip)
    assert loads.report(Trajectory(built, rows, qpos, qvel, None), cfg.passive) == {"grip_load": None}


def test_the_default_stands_at_a_drivers_address(built, cfg):
    """The default model's address is a driver's (hub, lie, ball), inside the wrist's own range."""
    at = posture.address(built)
    assert posture.within(at, posture.ADDRESS_RANGES) == dict.fromkeys(posture.ADDRESS_RANGES, True), at
    q_wrist = 180.0 - cfg.geometry.address_wrist_deg
    assert cfg.passive.wrist_min_deg <= q_wrist <= cfg.passive.wrist_max_deg
    assert cfg.passive.wrist_stop_stiffness > 0 and cfg.passive.wrist_max_stiffness > 0  # the stops are on
