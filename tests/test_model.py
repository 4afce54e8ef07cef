"""Geometry and outcome measures on poses whose answers are known by hand."""

import mujoco
import numpy as np
import pytest

from swing_mjx import model, outcomes, shaft


def pose(built, q_deg, shaft_q=None):
    m = built.mj
    d = mujoco.MjData(m)
    d.qpos[:] = model.paper_q_to_qpos(np.deg2rad(q_deg), m.nq)
    if shaft_q is not None:
        d.qpos[4:] = shaft_q
    mujoco.mj_forward(m, d)
    c = outcomes.consts_from(built)
    s = outcomes.sample(d.xpos, d.xmat, d.cvel, d.subtree_com, c, xp=np)
    return d, dict(zip(outcomes.FIELDS, s)), outcomes.skeleton(d.xpos, d.xmat, c)


def test_axes_follow_the_paper(built):
    g = built.geom
    assert np.degrees(np.arccos(g.tz[2])) == pytest.approx(30.0)
    assert g.tz[1] < 0  # tilted toward the ball
    assert np.degrees(np.arccos(g.sz[2])) == pytest.approx(50.0, abs=1e-6)
    assert abs(g.sz @ g.arm_dir) < 1e-9  # arm perpendicular to Sz
    assert np.linalg.norm(g.shoulder - g.hub) == pytest.approx(0.20)
    assert 1.35 <= g.hub[2] <= 1.45


def test_top_of_backswing_is_recognisable(built, cfg):
    _, s, p = pose(built, cfg["initial"]["q_deg"])
    trail, hub, lead, wrist, rc = p[0], p[1], p[2], p[3], p[8]
    assert lead[1] < hub[1] and trail[1] > hub[1]  # shoulders turned: lead toward the ball
    assert wrist[0] < trail[0] - 0.3  # hands well behind the trailing shoulder (away from target)
    assert wrist[2] > lead[2]  # hands above the lead shoulder
    assert rc[2] > wrist[2] + 0.3  # club cocked up above the hands
    assert rc[0] > wrist[0]  # pointing back toward the target


def test_address_pose_puts_the_head_at_the_ball_square(built):
    q = np.rad2deg(built.address_q)
    d, s, p = pose(built, q)
    assert np.allclose([s["rc_x"], s["rc_y"], s["rc_z"]], built.ball, atol=1e-9)
    assert 0.0 < built.ball[2] < 0.06  # near the ground
    assert s["face"] == pytest.approx(0.0, abs=1.0)
    assert s["loft"] == pytest.approx(10.5, abs=1.0)
    assert s["toe"] == pytest.approx(0.0, abs=1e-9) and s["lead"] == pytest.approx(0.0, abs=1e-9)
    # torso square: 2D torso line horizontal in the image, arm and club hanging in one line
    assert s["ang_torso"] == pytest.approx(0.0, abs=1e-6)
    assert s["ang_arm"] == pytest.approx(s["ang_club"], abs=1e-6)


def test_swing_plane_by_hand(built):
    """At the address the plane holds the shoulder line (+x) and the arm, which drops 53 deg
    toward the ball: its y-z trace is 180 - 53 = 127 deg from -y."""
    _, s, _ = pose(built, np.rad2deg(built.address_q))
    assert s["plane"] == pytest.approx(180.0 - 53.0, abs=1e-4)


def test_shaft_deflection_by_hand(built):
    """Bend only the tip joint by a small angle: the head point moves by depth * sin(angle)."""
    q = np.rad2deg(built.address_q)
    a = 0.05
    depth = built.head_depth
    _, s, _ = pose(built, q, shaft_q=np.array([0, 0, 0, 0, 0, a]))  # tip joint about y: toe
    assert abs(s["toe"]) == pytest.approx(depth * np.sin(a), rel=1e-6)
    assert s["lead"] == pytest.approx(0.0, abs=1e-9)
    _, s2, _ = pose(built, q, shaft_q=np.array([0, 0, 0, 0, a, 0]))  # tip joint about x: lead/lag
    assert abs(s2["lead"]) == pytest.approx(depth * np.sin(a), rel=1e-6)
    # lead deflection closes the face and adds loft (paper sec. 2.2)
    lead_sign = np.sign(s2["lead"])
    _, s3, _ = pose(built, q, shaft_q=np.array([0, 0, 0, 0, lead_sign * 0.1, 0]))
    assert s3["lead"] > 0 and s3["loft"] > s["loft"] and s3["face"] < 0


def test_camera_axes():
    right, up = outcomes.camera_axes(np.array([0.0, -5.1, 5.5]), np.array([0.0, 0.0, 0.0]))
    assert np.allclose(right, [1, 0, 0])
    assert up[2] > 0 and abs(up @ right) < 1e-12


def test_clamped_calibration_numbers(cfg):
    k, c, f = shaft.calibrate(cfg)
    assert f == pytest.approx(250.0, rel=1e-9)
    assert k[0] / k[-1] == pytest.approx(cfg["shaft"]["butt_tip_ratio"])
    assert np.all(c > 0)
