"""The model's geometry at rest: joint axes and body frames, derived from a few readable choices.

MacKenzie & Sprigings (2009) fixed the geometry with figures 1-3, which are lost. What the text
keeps: the torso turns about `Tz`, 30 deg from vertical toward the ball; the lead arm abducts about
`Sz`, 50 deg from vertical, fixed on the torso; the arm turns about its own long axis; the wrist
cocks about an ulnar/radial deviation axis. We fix the rest from two poses a golfer would recognise
(see docs/geometry.md for the reasoning and the pictures):

* the top of the backswing, `Q = (0, 20, 0, 70) deg`: lead arm nearly horizontal, pointing away
  from the target across the chest;
* the address, torso square (`Q_Torso = 90 deg`), `Q_Arm = 90 deg`, wrist straight (`Q_Wrist =
  180 deg`), arm and club in one line hanging toward the ball, face square to the target.

`Sz` is the axis, 50 deg from vertical, about which one rotation carries the lead arm from its top
direction to its address direction; the arm is perpendicular to `Sz`. The wrist axis is the club's
face normal at the address, so cocking moves the head toward its toe (as a golfer's wrist hinge
does) and, at impact, wrist torque pushes the head at right angles to the target line, as the paper
says. The ball is where the clubhead point sits at the address.

All frames are returned in world coordinates at `qpos = 0`, i.e. `Q = (0, 0, 0, 180) deg` with
the shaft straight: the configuration the MJCF is written in.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def rot(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix about a unit `axis` by `angle` (rad), right-hand rule."""
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    k = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _dir(elev_deg: float, az_deg: float) -> np.ndarray:
    e, a = np.deg2rad(elev_deg), np.deg2rad(az_deg)
    return np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])


@dataclass(frozen=True)
class Geometry:
    """World-frame geometry at qpos = 0 (SI units, unit vectors)."""

    hub: np.ndarray  # top of the spine, on Tz
    tz: np.ndarray  # torso axis
    shoulder: np.ndarray  # lead shoulder position
    sz: np.ndarray  # shoulder (horizontal ab/adduction) axis
    arm_dir: np.ndarray  # lead arm long axis (shoulder -> wrist)
    wrist: np.ndarray  # wrist position
    club_rot: np.ndarray  # 3x3, columns: toe (x), back of face (y), shaft toward head (z)
    arm_sign: int  # sign of the arm joint axis along arm_dir
    top_arm_azimuth_deg: float
    address_q_shoulder_deg: float
    arm_length: float
    q_top_shoulder_deg: float


def _sz_for(a_top: np.ndarray, a_addr_top: np.ndarray) -> np.ndarray:
    return _unit(np.cross(a_top, a_addr_top))


def _root(f, lo: float = 100.0, hi: float = 260.0) -> float:
    """The root of f(azimuth) in [lo, hi] deg closest to 180 (the arm pointing straight back)."""
    grid = np.arange(lo, hi, 0.5)
    vals = np.array([f(a) for a in grid])
    idx = np.where(np.sign(vals[:-1]) != np.sign(vals[1:]))[0]
    if len(idx) == 0:
        raise ValueError("geometry: no top-of-backswing arm direction satisfies the shoulder-axis choice")
    i = idx[np.argmin(np.abs(grid[idx] - 180.0))]
    a, b = grid[i], grid[i + 1]
    for _ in range(60):
        m = 0.5 * (a + b)
        if np.sign(f(m)) == np.sign(f(a)):
            a = m
        else:
            b = m
    return 0.5 * (a + b)


def derive(g: dict, segments: dict, q_top_shoulder_deg: float) -> Geometry:
    """Solve the open geometry from the config's [geometry] choices (see module docstring)."""
    tilt = np.deg2rad(g["torso_tilt_deg"])
    tz = np.array([0.0, -np.sin(tilt), np.cos(tilt)])
    hub = np.array([0.0, 0.0, g["hub_height"]])
    half = segments["torso"]["length"] / 2
    arm_len = segments["arm"]["length"]
    # At Q_Torso = 0 the shoulder line (+x at square) is turned -90 deg about Tz.
    shoulder = hub + half * (rot(tz, -np.pi / 2) @ np.array([1.0, 0.0, 0.0]))

    drop, az = np.deg2rad(g["address_arm_drop_deg"]), np.deg2rad(g["address_arm_azimuth_deg"])
    a_addr = np.array([np.sin(az) * np.cos(drop), -np.cos(az) * np.cos(drop), -np.sin(drop)])
    r_addr = rot(tz, np.deg2rad(g["address_torso_deg"]))
    a_addr_top = r_addr.T @ a_addr  # address arm direction seen in the torso frame at Q_Torso = 0

    elev = g["top_arm_elevation_deg"]
    want = np.deg2rad(g["shoulder_axis_tilt_deg"])
    if g["shoulder_axis_mode"] == "perpendicular":
        # Sz perpendicular to the arm at the top and at the address: find the top-of-backswing arm
        # azimuth (at the given elevation) that puts Sz at the paper's tilt
        def err(az_deg: float) -> float:
            s = _sz_for(_dir(elev, az_deg), a_addr_top)
            return float(np.arccos(np.clip(s[2], -1, 1)) - want)

        az_top = _root(err)
        a_top = _dir(elev, az_top)
        sz = _sz_for(a_top, a_addr_top)
    else:
        # Sz given (tilt and azimuth at the top); the arm keeps the angle to Sz it has at the address
        sz = _dir(90.0 - g["shoulder_axis_tilt_deg"], g["shoulder_axis_azimuth_deg"])
        cone = float(np.arccos(np.clip(a_addr_top @ sz, -1, 1)))
        az_top = _root(lambda az: float(np.arccos(np.clip(_dir(elev, az) @ sz, -1, 1)) - cone))
        a_top = _dir(elev, az_top)
    # the shoulder's downswing rotation about Sz, from the top arm to the address arm
    p_top = a_top - (a_top @ sz) * sz
    p_addr = a_addr_top - (a_addr_top @ sz) * sz
    sweep = float(np.arctan2(np.cross(p_top, p_addr) @ sz, p_top @ p_addr))
    if sweep < 0:  # keep the downswing positive: the same axis line, the other direction
        sz, sweep = -sz, -sweep
    q_s_top = np.deg2rad(q_top_shoulder_deg)
    arm0 = rot(sz, -q_s_top) @ a_top  # arm direction at Q_Shoulder = 0
    q_s_addr = q_s_top + sweep

    # Club frame at the address: shaft toward the head, back of the face toward -x (face square).
    z_c = a_addr
    y_c = _unit(np.array([-1.0, 0.0, 0.0]) - np.dot([-1.0, 0.0, 0.0], z_c) * z_c)
    x_c = np.cross(y_c, z_c)
    club_addr = np.column_stack([x_c, y_c, z_c])
    # Carry it back to qpos = 0: undo torso, shoulder and the arm's 90 deg turn about its own axis.
    sign = int(g["arm_rotation_sign"])
    arm_at_addr_rot = r_addr @ rot(sz, q_s_addr)
    club0 = rot(arm0, -sign * np.pi / 2) @ arm_at_addr_rot.T @ club_addr
    return Geometry(
        hub=hub,
        tz=tz,
        shoulder=shoulder,
        sz=sz,
        arm_dir=arm0,
        wrist=shoulder + arm_len * arm0,
        club_rot=club0,
        arm_sign=sign,
        top_arm_azimuth_deg=float(az_top),
        address_q_shoulder_deg=float(np.rad2deg(q_s_addr)),
        arm_length=arm_len,
        q_top_shoulder_deg=q_top_shoulder_deg,
    )
