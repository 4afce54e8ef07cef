"""The golfer-club model as MJCF, generated from the config (MacKenzie & Sprigings 2009, sec. 2.2).

Six segments: Torso (hinge about `Tz`), Arm (hinges about `Sz` then its own long axis), and a
four-segment club: Club_Proximal (hand + grip, wrist hinge), Club_Mid1, Club_Mid2, Club_Distal,
joined by two-axis rotational spring-dampers (lead/lag about the segment's x, toe-up/down about its
y; no twist). No contacts. Masses, lengths, CMs and inertias: Table 2 (config `segments.*`).

Body frames of the club: x toward the toe, y toward the back of the face, z along the shaft toward
the head. Table 2 puts the head's CM 4.7 cm behind the face, i.e. at `y = +4.7 cm` here.
Joint values are the paper's angles in radians, except the wrist, whose MuJoCo value is
`Q_Wrist - 180 deg` (0 = arm and club in line).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from .. import config
from ..names import JOINTS, PAPER_OFFSET, SHAFT_JOINTS
from . import club, geometry, shaft
from .club import vec as _v


def _quat(r: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.asarray(r, float).ravel())
    return q


# `sim.integrator` as MJCF's <option integrator> names it (MuJoCo's enum: mjINT_ and its upper case)
MJCF_INTEGRATORS = {"euler": "Euler", "rk4": "RK4", "implicitfast": "implicitfast"}


@dataclass(frozen=True)
class Built:
    """A compiled model plus what the outcome measures need (all SI, body frames)."""

    mj: mujoco.MjModel
    geom: geometry.Geometry
    rigid: bool
    ball: np.ndarray  # the ball: the clubhead point at the address, plus the offset
    head_depth: float  # distance along Club_Distal's z from its joint to the clubhead point
    face_normal: np.ndarray  # outward face normal in Club_Distal's frame
    qpos_init: np.ndarray
    qvel_init: np.ndarray
    address_q: np.ndarray  # paper angles (rad) of the address pose
    hosel_depth: float
    cam_right: np.ndarray
    cam_up: np.ndarray
    k: np.ndarray  # shaft joint stiffness (N m/rad) per shaft joint (zeros if rigid)
    c: np.ndarray  # shaft joint damping (N m s/rad)


def mjcf(cfg: config.Config, geo: geometry.Geometry, rigid: bool) -> str:
    seg = cfg.segments
    torso_rot = np.column_stack([[1.0, 0.0, 0.0], np.cross(geo.tz, [1.0, 0.0, 0.0]), geo.tz])  # z along Tz
    x_arm = geo.sz - np.dot(geo.sz, geo.arm_dir) * geo.arm_dir
    x_arm /= np.linalg.norm(x_arm)
    arm_rot = np.column_stack([x_arm, np.cross(geo.arm_dir, x_arm), geo.arm_dir])
    club_rot = geo.club_rot

    def rel(parent_rot, parent_pos, child_rot, child_pos):
        return (
            parent_rot.T @ (np.asarray(child_pos) - np.asarray(parent_pos)),
            _quat(parent_rot.T @ child_rot),
        )

    tp, tq = geo.hub, _quat(torso_rot)
    ap, aq = rel(torso_rot, geo.hub, arm_rot, geo.shoulder)
    cp, cq = rel(arm_rot, geo.shoulder, club_rot, geo.wrist)
    sz_local = arm_rot.T @ geo.sz
    sim = cfg.sim
    integ = MJCF_INTEGRATORS[sim.integrator]

    return f"""<mujoco model="swing_mjx">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{sim.dt:.9g}" gravity="0 0 {-sim.gravity:.9g}"
          integrator="{integ}">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="torso" pos="{_v(tp)}" quat="{_v(tq)}">
      <joint name="torso" type="hinge" axis="0 0 1"/>
      {club.inertial(seg.torso, pos=[0, 0, 0])}
      <body name="arm" pos="{_v(ap)}" quat="{_v(aq)}">
        <joint name="shoulder" type="hinge" axis="{_v(sz_local)}"/>
        <joint name="arm" type="hinge" axis="0 0 {geo.arm_sign}"/>
        {club.inertial(seg.arm)}
        <body name="club_proximal" pos="{_v(cp)}" quat="{_v(cq)}">
          <joint name="wrist" type="hinge" axis="{_v(club_rot.T @ geo.wrist_axis)}"/>
          {club.inertial(seg.club_proximal)}
          {club.shaft_bodies(seg, rigid)}
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    {"".join(f'<motor name="{j}" joint="{j}"/>' for j in JOINTS)}
  </actuator>
</mujoco>
"""


def paper_q_to_qpos(q: np.ndarray, nq: int) -> np.ndarray:
    """The paper's four angles `q` (rad: torso, shoulder, arm, wrist) as the model's `qpos` (`nq`)."""
    qpos = np.zeros(nq)
    qpos[:4] = q
    qpos[:4] -= PAPER_OFFSET
    return qpos


# the last configs' compiled models, by their TOML: a Built is read and never changed after `build`,
# so the pre-flight check, the problem and the report of one run share one compile
_BUILT: dict[str, Built] = {}
_KEEP = 8


def build(cfg: config.Config) -> Built:
    """The compiled model of a config (compiled once for the last few configs: `compile_model`)."""
    key = config.to_toml(cfg)
    if key not in _BUILT:
        if len(_BUILT) >= _KEEP:
            _BUILT.pop(next(iter(_BUILT)))
        _BUILT[key] = compile_model(cfg)
    return _BUILT[key]


def compile_model(cfg: config.Config) -> Built:
    """Compile the model for a config; shaft stiffness calibrated from its flex (see shaft.py)."""
    rigid = cfg.shaft.flex == "rigid"
    g = geometry.derive(cfg.geometry, cfg.segments, cfg.initial.q_deg)
    m = mujoco.MjModel.from_xml_string(mjcf(cfg, g, rigid))
    k = np.zeros(len(SHAFT_JOINTS))
    c = np.zeros(len(SHAFT_JOINTS))
    if not rigid:
        k, c, _ = shaft.calibrate(cfg.shaft, cfg.segments)
        for i, name in enumerate(SHAFT_JOINTS):
            j = m.joint(name).id
            m.jnt_stiffness[j] = k[i]
            m.dof_damping[m.jnt_dofadr[j]] = c[i]
    seg = cfg.segments
    cam = cfg.camera
    target = np.asarray(cam.target)
    cam_pos = np.array([target[0], target[1] - cam.distance, cam.height])
    cam_right, cam_up = geometry.camera_axes(cam_pos, target)
    q0 = np.deg2rad(cfg.initial.q_deg)
    qvel = np.zeros(m.nv)
    qvel[0] = cfg.initial.torso_speed
    return Built(
        mj=m,
        geom=g,
        rigid=rigid,
        ball=g.ball,
        head_depth=seg.club_distal.cm[2],
        face_normal=g.face_normal,
        qpos_init=paper_q_to_qpos(q0, m.nq),
        qvel_init=qvel,
        address_q=np.deg2rad(g.address_q_deg),
        hosel_depth=seg.club_distal.length,
        cam_right=cam_right,
        cam_up=cam_up,
        k=k,
        c=c,
    )


# Where the hub (the top of the spine) sits at a driver address for the paper's 1.83 m golfer: not
# one of the paper's figures, but a posture a reader can check (a hub far below it is a crouch).
HUB_HEIGHT_M = (1.35, 1.50)


def driver_address(hub_height_m: float) -> bool:
    """Whether an address's hub height lies in `HUB_HEIGHT_M`."""
    lo, hi = HUB_HEIGHT_M
    return lo <= hub_height_m <= hi


def address_summary(built: Built) -> dict:
    """The address pose the geometry implies, for reports: hub height, ball, paper angles, and the
    wrist hinge's angle from the face normal toward the toe (0: the hinge the paper's text fixes)."""
    g = built.geom
    return {
        "hub_height_m": float(g.hub[2]),
        "wrist_hinge_to_face_deg": float(g.hinge_to_face_deg),
        "ball_m": [float(x) for x in built.ball],
        "q_deg": dict(zip(JOINTS, map(float, g.address_q_deg))),
    }
