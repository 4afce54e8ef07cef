"""Geometry and outcome measures on poses whose answers are known by hand."""

import dataclasses

import mujoco
import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.physics import geometry, model, outcomes, shaft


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


def test_axes_follow_the_config(built, cfg):
    g, gc = built.geom, cfg.geometry
    assert np.degrees(np.arccos(g.tz[2])) == pytest.approx(30.0)
    assert g.tz[1] < 0  # tilted toward the ball
    assert np.degrees(np.arccos(g.sz[2])) == pytest.approx(gc.shoulder_axis_tilt_deg, abs=1e-9)
    assert np.degrees(np.arctan2(g.sz[1], g.sz[0])) == pytest.approx(
        (gc.shoulder_axis_azimuth_deg + 180) % 360 - 180, abs=1e-9
    )
    assert np.linalg.norm(g.shoulder - g.hub) == pytest.approx(0.20)
    assert abs(g.wrist_axis @ g.arm_dir) < 1e-12  # the wrist hinge is perpendicular to the arm
    # the joints in the compiled model are the configured axes, not flipped
    m, d = built.mj, mujoco.MjData(built.mj)
    mujoco.mj_kinematics(m, d)
    for name, axis in (("shoulder", g.sz), ("wrist", g.wrist_axis), ("arm", g.arm_sign * g.arm_dir)):
        j = m.joint(name)
        world = d.xmat[j.bodyid[0]].reshape(3, 3) @ m.jnt_axis[j.id]
        assert np.allclose(world, axis, atol=1e-9), name


def test_top_of_backswing_is_the_configured_pose(built, cfg):
    g, gc = built.geom, cfg.geometry
    _, s, p = pose(built, cfg.initial.q_deg)
    trail, hub, lead, wrist, rc = p[0], p[1], p[2], p[3], p[7]
    assert lead[1] < hub[1] and trail[1] > hub[1]  # shoulders turned: lead toward the ball
    arm = (wrist - lead) / np.linalg.norm(wrist - lead)
    assert arm == pytest.approx(
        geometry.direction(gc.top_arm_elevation_deg, gc.top_arm_azimuth_deg), abs=1e-9
    )
    club = (rc - wrist) / np.linalg.norm(rc - wrist)
    assert np.degrees(np.arccos(-arm @ club)) == pytest.approx(cfg.initial.q_deg[3], abs=1e-6)
    # 1e-8: a hinge found by a root search (the cocked address), written to the MJCF
    assert club == pytest.approx(geometry.club_at_top(g, cfg.initial.q_deg), abs=1e-8)


def _top_straight(gc):
    """A hinge given at the top (the earlier default's 63.43 deg) and the wrist straight at the
    address: the reading these hand checks are written on."""
    return dataclasses.replace(gc, wrist_axis_pose="top", wrist_axis_deg=63.43, address_wrist_deg=0.0)


def test_wrist_axis_reading_by_hand():
    """wrist_axis_deg = 0 puts the wrist hinge along Sz's part perpendicular to the arm at the top;
    90 turns it a right angle about the arm; 180 is the same line the other way (no hidden flip)."""
    d = config.Config()
    seg, gc, q0 = d.segments, _top_straight(d.geometry), d.initial.q_deg
    r_top = geometry.rot
    ws = {}
    for a in (0.0, 90.0, 180.0):
        g = geometry.derive(dataclasses.replace(gc, wrist_axis_deg=a), seg, q0)
        r = r_top(g.sz, np.deg2rad(q0[1]))
        ws[a], arm = r @ g.wrist_axis, r @ g.arm_dir
    perp = g.sz - (g.sz @ arm) * arm
    assert ws[0.0] == pytest.approx(perp / np.linalg.norm(perp), abs=1e-9)
    assert ws[90.0] @ ws[0.0] == pytest.approx(0.0, abs=1e-9)
    assert np.cross(ws[0.0], ws[90.0]) == pytest.approx(arm, abs=1e-9)
    assert ws[180.0] == pytest.approx(-ws[0.0], abs=1e-9)


def test_wrist_hinge_given_at_the_address_by_hand():
    """`wrist_axis_pose = "address"`: 0 puts the hinge along the face normal's part perpendicular to
    the shaft at the address, 90 along the toe; the default top reading reports its own angle there,
    and given back at the address it is the same hinge."""
    d = config.Config()
    seg, gc, q0 = d.segments, _top_straight(d.geometry), d.initial.q_deg
    top = geometry.derive(gc, seg, q0)
    back = geometry.derive(
        dataclasses.replace(gc, wrist_axis_pose="address", wrist_axis_deg=top.hinge_to_face_deg), seg, q0
    )
    assert back.wrist_axis == pytest.approx(top.wrist_axis, abs=1e-12)
    loft = np.deg2rad(gc.club_loft_deg)
    for a in (0.0, 90.0, -62.0):
        g = geometry.derive(dataclasses.replace(gc, wrist_axis_pose="address", wrist_axis_deg=a), seg, q0)
        assert g.hinge_to_face_deg == pytest.approx(a, abs=1e-9)
        # the address: torso, shoulder and arm turned (wrist straight): the hinge in the world
        qa = np.deg2rad(g.address_q_deg)
        r = (
            geometry.rot(g.tz, qa[0])
            @ geometry.rot(g.sz, qa[1])
            @ geometry.rot(g.arm_dir, g.arm_sign * qa[2])
        )
        hinge, club = r @ g.wrist_axis, r @ g.club_rot
        fn = club @ g.face_normal
        assert fn == pytest.approx([np.cos(loft), 0.0, np.sin(loft)], abs=1e-9)  # square, lofted
        shaft = club[:, 2]
        fn_p = (fn - (fn @ shaft) * shaft) / np.linalg.norm(fn - (fn @ shaft) * shaft)
        assert hinge @ shaft == pytest.approx(0.0, abs=1e-9)
        assert hinge @ fn_p == pytest.approx(np.cos(np.deg2rad(a)), abs=1e-9)
        assert hinge @ np.cross(shaft, fn_p) == pytest.approx(np.sin(np.deg2rad(a)), abs=1e-9)
    toe = geometry.derive(dataclasses.replace(gc, wrist_axis_pose="address", wrist_axis_deg=90.0), seg, q0)
    assert (toe.club_rot @ [1.0, 0, 0]) @ toe.wrist_axis == pytest.approx(1.0, abs=0.02)  # ~ the toe line


def test_address_is_the_lowest_point_of_the_arc(built, cfg):
    q = np.rad2deg(built.address_q)
    z = [pose(built, q + [0, dq, 0, 0])[1]["rc_z"] for dq in (-2.0, 0.0, 2.0)]
    assert z[1] < z[0] and z[1] < z[2]
    assert z[1] == pytest.approx(cfg.geometry.ball_height, abs=1e-7)  # the MJCF holds 9 digits
    assert q[2] == pytest.approx(cfg.geometry.address_q_arm_deg)


@pytest.fixture(scope="module")
def square(cfg):
    """The default reading with the torso square at the address, the wrist straight there and the
    ball not moved."""
    geo = {"address_torso_deg": 90.0, "ball_offset": [0.0, 0.0, 0.0], "address_wrist_deg": 0.0}
    return model.build(config.merge(cfg, {"geometry": geo}))


def test_ball_offset_moves_the_ball_from_the_address_point(built, square, cfg):
    q = np.rad2deg(built.address_q)
    _, s, _ = pose(built, q)
    rc = np.array([s["rc_x"], s["rc_y"], s["rc_z"]])
    assert built.ball - rc == pytest.approx(cfg.geometry.ball_offset, abs=1e-7)


def test_address_pose_puts_the_head_at_the_ball_square(square):
    built = square
    q = np.rad2deg(built.address_q)
    d, s, p = pose(built, q)
    assert np.allclose([s["rc_x"], s["rc_y"], s["rc_z"]], built.ball, atol=1e-9)
    assert s["face"] == pytest.approx(0.0, abs=1.0)
    assert s["loft"] == pytest.approx(10.5, abs=1.0)
    assert s["toe"] == pytest.approx(0.0, abs=1e-9) and s["lead"] == pytest.approx(0.0, abs=1e-9)
    # torso square: 2D torso line horizontal in the image, arm and club hanging in one line
    assert s["ang_torso"] == pytest.approx(0.0, abs=1e-6)
    assert s["ang_arm"] == pytest.approx(s["ang_club"], abs=1e-6)


def test_swing_plane_by_hand(square):
    """At a square address the plane holds the shoulder line (+x) and the arm: its y-z trace is
    180 deg minus the arm's angle below horizontal in the y-z plane, from -y."""
    d, s, p = pose(square, np.rad2deg(square.address_q))
    arm = p[3] - p[2]
    drop = np.degrees(np.arctan2(-arm[2], -arm[1]))
    assert s["plane"] == pytest.approx(180.0 - drop, abs=1e-4)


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
    right, up = geometry.camera_axes(np.array([0.0, -5.1, 5.5]), np.array([0.0, 0.0, 0.0]))
    assert np.allclose(right, [1, 0, 0])
    assert up[2] > 0 and abs(up @ right) < 1e-12


def test_clamped_calibration_numbers(cfg):
    k, c, f = shaft.calibrate(cfg.shaft, cfg.segments)
    assert f == pytest.approx(250.0 * shaft.clamp_factor(cfg.shaft, cfg.segments), rel=1e-9)
    assert k[0] / k[-1] == pytest.approx(cfg.shaft.butt_tip_ratio)
    assert np.all(c > 0)


@pytest.mark.parametrize(
    "pose_, hinge_deg", [("top", 63.43), ("address", 0.0), ("address", 30.0)], ids=["top", "text", "30"]
)
def test_a_cocked_address_is_square_at_the_ball_and_lowest(cfg, pose_, hinge_deg):
    """The wrist cocked 25 deg at the address (Q_Wrist 155): the clubhead at the ball, the face
    square with the static loft and no lie change, the lowest point of its arc with the wrist held,
    the club 25 deg off the arm's line, and a hinge given at the address that far from the cocked club's
    face normal (the fixed point geometry._cocked_address solves)."""
    geo = {"address_wrist_deg": 25.0, "wrist_axis_pose": pose_, "wrist_axis_deg": hinge_deg}
    b = model.build(config.merge(cfg, {"geometry": geo | {"ball_offset": [0.0, 0.0, 0.0]}}))
    q = np.rad2deg(b.address_q)
    assert q[3] == pytest.approx(155.0)
    _, s, p = pose(b, q)
    assert np.array([s["rc_x"], s["rc_y"], s["rc_z"]]) == pytest.approx(b.ball, abs=1e-7)
    assert s["face"] == pytest.approx(0.0, abs=1e-6) and s["loft"] == pytest.approx(10.5, abs=1e-6)
    assert s["lie"] == pytest.approx(0.0, abs=1e-6)
    z = [pose(b, q + [0, dq, 0, 0])[1]["rc_z"] for dq in (-2.0, 2.0)]
    assert min(z) > s["rc_z"]
    arm, club = p[3] - p[2], p[7] - p[3]
    bend = np.degrees(np.arccos(arm @ club / np.linalg.norm(arm) / np.linalg.norm(club)))
    assert bend == pytest.approx(25.0, abs=1e-6)  # the club 25 deg off the arm's line: 155 included
    if pose_ == "address":
        assert b.geom.hinge_to_face_deg == pytest.approx(hinge_deg, abs=1e-6)
    # and 0 is the straight wrist: Q_Wrist 180 at the address, the club on the arm's line
    flat = model.build(config.merge(cfg, {"geometry": geo | {"address_wrist_deg": 0.0}}))
    qf = np.rad2deg(flat.address_q)
    assert qf[3] == pytest.approx(180.0)
    _, _, pf = pose(flat, qf)
    arm, club = pf[3] - pf[2], pf[7] - pf[3]
    assert arm @ club / np.linalg.norm(arm) / np.linalg.norm(club) == pytest.approx(1.0, abs=1e-9)


def test_a_cocked_address_settles_where_the_lowest_point_grid_cycles(cfg):
    """This tilt, azimuth and top arm made the cocked address's fixed point alternate between two
    neighbours of the 0.25 deg grid on which the lowest point is found: it settles at the smaller,
    with the head at the ball, the face square and the arc's lowest point within the grid."""
    geo = {
        "shoulder_axis_tilt_deg": 45.0,
        "shoulder_axis_azimuth_deg": 195.0,
        "top_arm_elevation_deg": 30.0,
        "top_arm_azimuth_deg": 137.0,
        "ball_offset": [0.0, 0.0, 0.0],
        # the rest of the default of 2026-12-17 to 2026-12-22, under which it cycled
        "wrist_axis_deg": 0.0,
        "address_wrist_deg": 30.0,
        "address_torso_deg": 76.03,
        "address_q_arm_deg": 90.0,
    }
    b = model.build(config.merge(cfg, {"geometry": geo}))
    q = np.rad2deg(b.address_q)
    _, s, _ = pose(b, q)
    assert np.array([s["rc_x"], s["rc_y"], s["rc_z"]]) == pytest.approx(b.ball, abs=1e-7)
    assert s["face"] == pytest.approx(0.0, abs=1e-6) and s["lie"] == pytest.approx(0.0, abs=1e-6)
    assert b.geom.hinge_to_face_deg == pytest.approx(0.0, abs=1e-6)
    z = [pose(b, q + [0, dq, 0, 0])[1]["rc_z"] for dq in (-1.0, 1.0)]
    assert min(z) > s["rc_z"]
