"""The paper's mechanism checks (checks.py) on swings whose answers are known by hand."""

import math

import mujoco
import numpy as np
import pytest

from swing_mjx.measures import checks
from swing_mjx.names import JOINTS
from swing_mjx.outputs import report
from swing_mjx.physics import geometry, model, outcomes
from swing_mjx.studies import readings

T_IMP = 0.30


def _report(**over):
    rep = {
        "impact": True,
        "impact_time_s": T_IMP,
        "clubhead_velocity_mps": [42.0, -5.0, 4.0],
        "velocity_contribution_mps": {
            "torso": [10, 0, 0],
            "shoulder": [20, -3, 2],
            "arm": [5, 0, 0],
            "wrist": [4.2, -2, 2],
            "shaft": [2.8, 0, 0],
        },
        "shaft_deflection_cm": {
            "toe_max": 7.3,
            "toe_at_impact": -2.1,
            "lead_lag_min": -4.0,
            "lead_at_impact": 4.0,
        },
        "peak_torque_nm": {"torso": 136.0, "shoulder": 85.0, "arm": 40.0, "wrist": 30.0},
        "swing_plane_deg": {"max": 165.0, "at_impact": 130.0},
        "q_min_deg": {"torso": 0.0, "shoulder": 10.0, "arm": -20.0, "wrist": 60.0},
        "penalties": {"miss": 0.0, "face": 0.1},
        "address": {"hub_height_m": 1.42},
        "posture": {
            "address": {"values": {"hub_height_m": 1.42, "lie_deg": 58.0, "ball_out_m": 1.0}},
            "impact": {
                "values": {"butt_height_m": 0.9, "shaft_below_horizontal_deg": 55.0, "head_rise_m": 0.0}
            },
        },
    }
    rep.update(over)
    return rep


def _paper_like(**over) -> checks.Swing:
    """A swing drawn after the paper's fig. 9: toe-up to 7.3 cm at 0.06 s, a second bump after the
    wrist's onset at 0.16 s, toe-down -2.1 at impact; a small lead early, the lag's peak -4 cm 40 ms
    before impact, lead +4 at impact; joint speeds peaking torso, shoulder, arm/wrist in turn."""
    t = np.linspace(0.0, T_IMP, 301)
    toe = 7.3 * np.exp(-(((t - 0.06) / 0.04) ** 2)) - 2.1 * (t / T_IMP) ** 2
    toe += 1.0 * np.exp(-(((t - 0.18) / 0.01) ** 2))  # the wrist's bump
    lead = 1.5 * np.sin(np.pi * t / 0.15) * (t < 0.15)
    lag = np.where(t < 0.26, -4.0 * np.exp(-(((t - 0.26) / 0.015) ** 2)), 8.0 * (t - 0.26) / 0.04 - 4.0)
    lead += lag
    qd = np.stack([np.exp(-(((t - c) / 0.05) ** 2)) for c in (0.15, 0.2, 0.29, 0.28)], axis=1)
    sw = dict(
        t=t,
        toe=toe,
        lead=lead,
        q_arm=-5.0 * np.sin(np.pi * t / 0.3),
        qd=qd,
        t_impact=T_IMP,
        onset=np.array([0.0, 0.07, 0.17, 0.16]),
        roll_deg=88.0,
        report=_report(),
    )
    sw.update(over)
    return checks.Swing(**sw)


def test_the_papers_swing_passes_every_check():
    res = checks.evaluate(_paper_like())
    failing = [k for k, v in res.items() if not v["pass"]]
    assert failing == []
    assert checks.score(res) == 0.0


def test_measures_read_the_curves_as_drawn():
    sw = _paper_like()
    res = {k: v["value"] for k, v in checks.evaluate(sw).items()}
    assert res["wrist_share"] == pytest.approx(0.1)
    assert res["lag_max_before_impact_ms"] == pytest.approx(40.0, abs=1.5)
    assert res["toe_max_when"] == pytest.approx(0.2, abs=0.01)  # 0.06 of 0.30 s
    assert res["toe_max_before_lag_s"] == pytest.approx(0.2, abs=0.002)
    assert res["early_lead_cm"] == pytest.approx(1.5, abs=0.01)
    assert res["q_arm_dip_deg"] == pytest.approx(-5.0, abs=0.01)
    assert res["toe_bump_after_wrist_cm"] > 0.8  # the 1 cm bump at 0.18 s, 20 ms after the onset
    assert res["onset_sequence_s"] == 0.0 and res["peak_speed_sequence_s"] == 0.0


def test_a_bump_on_a_falling_toe_counts_and_a_fall_alone_does_not():
    """M_Wrist's 1 cm bump at 0.19 s on a toe-up still falling at 4 cm per 100 ms peaks no higher
    than the toe at the onset (0.16 s), so a rise above the onset's value reads 0; its rise from
    the dip before it, about 0.6 cm, is what the check reads."""
    t = np.linspace(0.0, T_IMP, 301)
    fall = 8.0 - 40.0 * t
    bumped = fall + 1.0 * np.exp(-(((t - 0.19) / 0.005) ** 2))
    rise = checks.toe_bump(_paper_like(toe=bumped))
    assert rise == pytest.approx(0.6, abs=0.05)
    assert bumped[(t > 0.16) & (t <= 0.2)].max() <= bumped[160] + 1e-9
    assert checks.evaluate(_paper_like(toe=bumped))["toe_bump_after_wrist_cm"]["pass"]
    assert checks.toe_bump(_paper_like(toe=fall)) == pytest.approx(0.0, abs=1e-9)


def test_each_departure_from_the_paper_fails_its_check():
    flat = _paper_like(toe=7.3 * np.exp(-(((np.linspace(0, T_IMP, 301) - 0.06) / 0.04) ** 2)))
    res = checks.evaluate(flat)
    assert not res["toe_bump_after_wrist_cm"]["pass"]  # no bump after the wrist's onset
    late = checks.evaluate(_paper_like(onset=np.array([0.1, 0.07, 0.17, 0.16])))
    assert late["onset_sequence_s"]["value"] == pytest.approx(0.03)
    assert not late["onset_sequence_s"]["pass"]
    wristy = _report(
        velocity_contribution_mps={"wrist": [30.9, 0, 0]}, clubhead_velocity_mps=[51.3, -4.3, -7.1]
    )
    res = checks.evaluate(_paper_like(report=wristy))
    assert res["wrist_share"]["value"] == pytest.approx(30.9 / 51.3)
    assert not res["wrist_share"]["pass"] and not res["gz_mps"]["pass"] and not res["gx_mps"]["pass"]
    assert not checks.evaluate(_paper_like(roll_deg=51.0))["club_roll_deg"]["pass"]


def test_no_impact_fails_every_check_and_scores_worst():
    res = checks.evaluate(None)
    assert all(not v["pass"] and math.isnan(v["value"]) for v in res.values())
    assert checks.score(res) == 100.0 * len(checks.CHECKS)


def test_readings_are_scored_by_the_checks():
    res = {"report": {**_report(), "checks": checks.evaluate(_paper_like())}}
    m = readings.measures(res)
    assert readings.score(m) == 0.0
    res["report"]["posture"]["address"]["values"]["hub_height_m"] = 1.60
    res["report"]["posture"]["impact"]["values"]["shaft_below_horizontal_deg"] = 27.0  # the old default's
    short = readings.shortfalls(readings.measures(res))
    assert short["hub_height_m"] == pytest.approx(5.0)
    assert short["shaft_below_horizontal_deg"] == pytest.approx(18.0)
    del res["report"]["posture"]  # a report written before the posture: the address line's hub
    res["report"]["address"] = {"hub_height_m": 1.60}
    short = readings.shortfalls(readings.measures(res))
    assert short["hub_height_m"] == pytest.approx(5.0) and short["lie_deg"] == checks.MISSING


def test_text_report_lists_every_check():
    lines = checks.format_checks(checks.evaluate(_paper_like(roll_deg=51.0)))
    assert (
        lines[0].startswith("paper checks") and f"{len(checks.CHECKS) - 1}/{len(checks.CHECKS)}" in lines[0]
    )
    assert len(lines) == 1 + len(checks.CHECKS)
    assert any(line.strip().startswith("FAIL  club_roll_deg") for line in lines)


def test_club_roll_of_a_pure_arm_rotation_is_its_angle(built):
    """Only Q_Arm turning (90 deg at a constant rate) and the wrist uncocking: the club rolls 90
    deg about the arm (the wrist hinge is perpendicular to it, so it adds nothing)."""
    n, t_imp = 101, 0.2
    t = np.linspace(0.0, 0.25, n)
    rate = np.deg2rad(90.0) / t_imp
    qpos = np.tile(built.qpos_init, (n, 1))
    qvel = np.zeros((n, built.mj.nv))
    ia, iw = JOINTS.index("arm"), JOINTS.index("wrist")
    qpos[:, ia] += rate * t
    qvel[:, ia] = rate
    qpos[:, iw] += 2.0 * t
    qvel[:, iw] = 2.0
    assert checks.club_roll_deg(built, qpos, qvel, t, t_imp) == pytest.approx(90.0, rel=1e-9)
    still = np.zeros_like(qvel)
    assert checks.club_roll_deg(built, qpos, still, t, t_imp) == 0.0


def test_address_pose_has_the_static_loft_and_no_lie_change(built):
    """At the address the geometry solved (wrist straight, shaft straight), the face is square with
    the club's static loft and the head's sole line is horizontal."""
    m = built.mj
    d = mujoco.MjData(m)
    d.qpos[:] = model.paper_q_to_qpos(built.address_q, m.nq)
    mujoco.mj_forward(m, d)
    c = outcomes.consts_from(built)

    def sample(xmat):
        return dict(zip(outcomes.FIELDS, outcomes.sample(d.xpos, xmat, d.cvel, d.subtree_com, c, xp=np)))

    s = sample(d.xmat)
    assert s["face"] == pytest.approx(0.0, abs=1e-6)
    assert s["loft"] == pytest.approx(built.geom.loft_deg, abs=1e-6)
    assert s["loft_change"] == pytest.approx(0.0, abs=1e-6)
    assert s["lie"] == pytest.approx(0.0, abs=1e-6)
    # the head turned 10 deg toe-up about its (lofted) face normal: the sole line rises by
    # asin(sin 10 cos loft), the loft and the face do not change
    xmat = d.xmat.reshape(-1, 3, 3).copy()
    fn = xmat[c.distal] @ c.face_normal
    turn = geometry.rot(fn, np.deg2rad(-10.0))
    toe_up = turn @ (xmat[c.distal] @ c.sole_line)
    assert toe_up[2] > 0  # this sense of the turn lifts the toe
    xmat[c.distal] = turn @ xmat[c.distal]
    s = sample(xmat)
    lift = np.degrees(np.arcsin(np.sin(np.deg2rad(10.0)) * np.cos(np.deg2rad(built.geom.loft_deg))))
    assert s["lie"] == pytest.approx(lift, abs=1e-6)
    assert s["loft_change"] == pytest.approx(0.0, abs=1e-6) and s["face"] == pytest.approx(0.0, abs=1e-6)


@pytest.mark.parametrize(("hub", "flagged"), [(1.05, True), (1.42, False), (1.55, True)])
def test_report_flags_an_address_no_golfer_stands_in(hub, flagged):
    """The report's address line: the hub's height against a driver address (model.HUB_HEIGHT_M),
    and the ball's horizontal distance from the hub (3-4-5: 0.5 m)."""
    a = {
        "hub_height_m": hub,
        "wrist_hinge_to_face_deg": 0.0,
        "ball_m": [0.3, -0.4, 0.03],
        "q_deg": {"torso": 76.0, "shoulder": 91.0, "arm": 90.0, "wrist": 150.0},
    }
    line = report.address_line(a)
    assert f"hub {hub:.2f} m up" in line and "ball 0.50 m out" in line
    assert ("NOT a driver address" in line) is flagged
