"""The loads the club feels: the force and couple the lead arm applies to the hand and grip.

In the model the hands hold the club through one joint, the wrist: Club_Proximal is the hand and the
grip together (Table 2). What the arm applies to it there is everything the golfer does to the club,
so it is what inverse-dynamics and instrumented-grip studies of golfers report (docs/checks.md, "The
loads the club feels"). It is read on MuJoCo's C engine from a stored trajectory: at each state,
`mj_forward` with the step's controls (the muscle torques and the wrist's stops), then
`mj_rnePostConstraint`, whose `cfrc_int` of Club_Proximal is the wrench its parent, the arm, applies
to it and everything beyond it (weight included).

The wrench is moved to the wrist point and written in Club_Proximal's frame (x toward the toe, y
toward the back of the face, z along the shaft toward the head; the frame the shaft's deflections
are measured in):

* `pull_n`: the force toward the hands along the shaft (the paper's radial force at the wrist);
* `toe_n`: the force toward the toe; `lead_n`: the force toward the face (the lead side);
* `couple_toe_nm`: the couple about the club's y axis, positive in the sense that swings the head
  toward the toe; `couple_lead_nm`: about its x axis, positive swinging the head toward the face;
  `couple_twist_nm`: about the shaft (right-hand about +z, which turns the toe toward the back of
  the face);
* `couple_hinge_nm`: the couple about the wrist's hinge, which a hinge passes only through its
  actuator: the wrist's muscle torque plus its stops (uncocking +). The hinge the text fixes lies
  near the club's y axis (along the face normal at the address), so this is most of
  `couple_toe_nm`; the rest of the couple is what the joint's structure transmits.
"""

from __future__ import annotations

import mujoco
import numpy as np

from .. import config
from ..names import JOINTS, PAPER_OFFSET
from ..physics import model, muscles
from ..physics.simulate import COL
from .trajectory import Trajectory

COMPONENTS = (
    "pull_n",
    "toe_n",
    "lead_n",
    "couple_toe_nm",
    "couple_lead_nm",
    "couple_twist_nm",
    "couple_hinge_nm",
)
WRIST = JOINTS.index("wrist")


def controls_of(rows: np.ndarray, qpos: np.ndarray, qvel: np.ndarray, passive: config.Passive) -> np.ndarray:
    """(n, 4) the joint torques each step applied: the muscles' (rows) plus the wrist's stops."""
    ctrl = rows[:, COL["tau_torso"] : COL["tau_wrist"] + 1].copy()
    q_wrist = qpos[:, WRIST] + PAPER_OFFSET[WRIST]
    ctrl[:, WRIST] += muscles.wrist_stop(q_wrist, qvel[:, WRIST], *muscles.stop_params(passive), xp=np)
    return ctrl


def wrench_in_club(m: mujoco.MjModel, d: mujoco.MjData, body: int, hinge: np.ndarray) -> np.ndarray:
    """(7,) COMPONENTS of the wrench the parent of `body` applies to it, at its frame's origin, in
    its frame (after `mj_rnePostConstraint`); `hinge`: the wrist's axis in that frame."""
    couple_c, force = d.cfrc_int[body, :3], d.cfrc_int[body, 3:]
    origin = d.subtree_com[m.body_rootid[body]]  # where cfrc_int's couple is taken
    couple = couple_c + np.cross(origin - d.xpos[body], force)
    axes = d.xmat[body].reshape(3, 3)
    f, c = axes.T @ force, axes.T @ couple
    return np.array([-f[2], f[0], -f[1], c[1], c[0], c[2], c @ hinge])


def grip_series(
    built: model.Built, rows: np.ndarray, qpos: np.ndarray, qvel: np.ndarray, passive: config.Passive
) -> np.ndarray:
    """(n, 7) COMPONENTS at every stored state (NaN past a diverged state)."""
    m = built.mj
    d = mujoco.MjData(m)
    prox = m.body("club_proximal").id
    hinge = m.jnt_axis[m.joint("wrist").id]  # in Club_Proximal's frame
    ctrl = controls_of(rows, qpos, qvel, passive)
    out = np.full((len(rows), len(COMPONENTS)), np.nan)
    for k in range(len(rows)):
        if not (np.isfinite(qpos[k]).all() and np.isfinite(qvel[k]).all()):
            break
        d.qpos[:], d.qvel[:], d.ctrl[:] = qpos[k], qvel[k], ctrl[k]
        mujoco.mj_forward(m, d)
        mujoco.mj_rnePostConstraint(m, d)
        out[k] = wrench_in_club(m, d, prox, hinge)
    return out


def _summary(t: np.ndarray, series: np.ndarray, t_impact: float, toe: np.ndarray) -> dict:
    """Each component's largest magnitude (signed) and its time, its value at impact and at the
    largest toe-up, from the top to impact (the step after it is read only to interpolate)."""
    upto = t <= t_impact
    k_toe = int(np.nanargmax(np.where(upto, toe, -np.inf)))
    out = {}
    for j, name in enumerate(COMPONENTS):
        x = series[:, j]
        k = int(np.nanargmax(np.where(upto, np.abs(x), -np.inf)))
        out[name] = {
            "peak": float(x[k]),
            "peak_time_s": float(t[k]),
            "at_impact": float(np.interp(t_impact, t, x)),
            "at_toe_max": float(x[k_toe]),
        }
    out["toe_max_time_s"] = float(t[k_toe])
    return out


def report(traj: Trajectory, passive: config.Passive) -> dict:
    """`grip_load` for a swing report (module docstring): each component's peak, its time and its
    value at impact and at the largest toe-up, from the top to impact (null without an impact)."""
    rows, t_impact = traj.rows, traj.t_impact
    if t_impact is None:
        return {"grip_load": None}
    t = traj.times
    n = min(int(np.searchsorted(t, t_impact, side="right")) + 1, len(t))
    series = grip_series(traj.built, rows[:n], traj.qpos[:n], traj.qvel[:n], passive)
    return {"grip_load": _summary(t[:n], series, t_impact, rows[:n, COL["toe"]])}


def format_grip(grip: dict) -> str:
    """One text-report line: the peaks of the pull, the largest side force and the couples."""
    parts = [
        f"{name.rsplit('_', 1)[0]} {grip[name]['peak']:+.0f} at {grip[name]['peak_time_s']:.3f} s"
        for name in COMPONENTS
    ]
    return "grip load peaks   " + ", ".join(parts) + " (N, N m)"
