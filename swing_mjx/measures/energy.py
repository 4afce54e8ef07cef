"""The swing's energy budget: what each generator put in, where it is at impact, and what the shaft
stored and gave back.

From a stored trajectory (qpos, qvel at each step) on MuJoCo's C engine:

* each body's kinetic energy `0.5 m |v|^2 + 0.5 w^T I w` (its centre of mass's speed, its angular
  velocity in its principal frame), its potential energy `m g z`, and the shaft's strain energy
  `0.5 k q^2` summed over its bending joints;
* the work of each joint torque, `W = sum_k tau_k (q_{k+1} - q_k)`: exact for a torque held over a
  step, as the C engine holds `ctrl`; the wrist's stops apart from its generator; the shaft's
  damping loss `sum c qdot^2 dt` (trapezoid).

Their balance, `E(impact) - E(0) - (work - loss)`, is `closure_j`: near zero when the budget is
complete, so a reader can trust the split. Values at impact are interpolated between the two steps
that bracket it, as every impact value is read (contributions.bracket).
"""

from __future__ import annotations

import mujoco
import numpy as np

from .. import config
from ..names import JOINTS
from ..physics.simulate import COL
from . import contributions, loads
from .trajectory import Trajectory

PARTS = {  # where the kinetic energy sits, by the paper's segments
    "torso": ("torso",),
    "arm": ("arm",),
    "hand_and_grip": ("club_proximal",),
    "shaft": ("club_mid1", "club_mid2"),
    "head": ("club_distal",),
}


def _body_energies(m: mujoco.MjModel, d: mujoco.MjData) -> tuple[np.ndarray, np.ndarray]:
    """(nbody,) kinetic and (nbody,) potential energy (J) of each body at `d`'s state."""
    kinetic, potential = np.zeros(m.nbody), np.zeros(m.nbody)
    res = np.zeros(6)
    for b in range(1, m.nbody):
        mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, b, res, 1)
        kinetic[b] = 0.5 * (m.body_mass[b] * res[3:] @ res[3:] + m.body_inertia[b] @ res[:3] ** 2)
        potential[b] = -m.body_mass[b] * (m.opt.gravity @ d.xipos[b])
    return kinetic, potential


def states(m: mujoco.MjModel, qpos: np.ndarray, qvel: np.ndarray) -> dict[str, np.ndarray]:
    """Per step: `kinetic` (n, nbody), `potential` (n,) and `strain` (n,) in J."""
    d = mujoco.MjData(m)
    n = len(qpos)
    kinetic, potential = np.zeros((n, m.nbody)), np.zeros(n)
    for k in range(n):
        d.qpos[:], d.qvel[:] = qpos[k], qvel[k]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_comVel(m, d)
        kinetic[k], pot = _body_energies(m, d)
        potential[k] = pot.sum()
    stiff = m.jnt_stiffness[m.dof_jntid]  # hinges only: one dof per joint
    strain = 0.5 * ((qpos - m.qpos_spring[None, :]) ** 2 * stiff[None, :]).sum(axis=1)
    return {"kinetic": kinetic, "potential": potential, "strain": strain}


def works(m: mujoco.MjModel, rows, qpos, qvel, passive: config.Passive) -> dict[str, np.ndarray]:
    """Cumulative work (n,) from the top to each step (J): each generator's, the wrist's stops', and
    the shaft's damping loss."""
    ctrl = loads.controls_of(rows, qpos, qvel, passive)
    muscle = rows[:, COL["tau_torso"] : COL["tau_wrist"] + 1]
    stops = ctrl[:, loads.WRIST] - muscle[:, loads.WRIST]
    dq = np.diff(qpos[:, :4], axis=0)
    power_loss = (qvel**2 * m.dof_damping[None, :]).sum(axis=1)
    dt = float(m.opt.timestep)

    def cumulative(step_work: np.ndarray) -> np.ndarray:
        return np.concatenate([[0.0], np.cumsum(step_work)])

    out = {j: cumulative(muscle[:-1, i] * dq[:, i]) for i, j in enumerate(JOINTS)}
    out["wrist_stops"] = cumulative(stops[:-1] * dq[:, loads.WRIST])
    out["damping_loss"] = cumulative(0.5 * (power_loss[1:] + power_loss[:-1]) * dt)
    return out


def _at(series: np.ndarray, k: int, alpha: float) -> float:
    return float(series[k - 1] + alpha * (series[k] - series[k - 1]))


def budget(traj: Trajectory, passive: config.Passive) -> dict | None:
    """The energy budget from the top to impact (None without one): `start_j`, `work_j`,
    `kinetic_at_impact_j` by PARTS, the shaft's strain at impact and at its peak before it, and
    `closure_j`."""
    if traj.t_impact is None:
        return None
    m, rows, qpos, qvel, t_impact = traj.built.mj, traj.rows, traj.qpos, traj.qvel, traj.t_impact
    t = traj.times
    k, alpha = contributions.bracket(t, t_impact)
    e, w = (
        states(m, qpos[: k + 1], qvel[: k + 1]),
        works(m, rows[: k + 1], qpos[: k + 1], qvel[: k + 1], passive),
    )
    body = {m.body(b).name: b for b in range(1, m.nbody)}
    parts = {
        p: e["kinetic"][:, [body[b] for b in names if b in body]].sum(axis=1) for p, names in PARTS.items()
    }
    total = e["kinetic"].sum(axis=1) + e["potential"] + e["strain"]
    work = {j: _at(w[j], k, alpha) for j in (*JOINTS, "wrist_stops")}
    loss = _at(w["damping_loss"], k, alpha)
    peak = int(np.argmax(e["strain"][:k]))
    return {
        "start_j": {"kinetic": float(e["kinetic"][0].sum()), "strain": float(e["strain"][0])},
        "work_j": work,
        "damping_loss_j": loss,
        "potential_change_j": _at(e["potential"], k, alpha) - float(e["potential"][0]),
        "kinetic_at_impact_j": {p: _at(v, k, alpha) for p, v in parts.items()},
        "strain_at_impact_j": _at(e["strain"], k, alpha),
        "strain_peak_j": float(e["strain"][peak]),
        "strain_peak_time_s": float(t[peak]),
        "closure_j": _at(total, k, alpha) - float(total[0]) - (sum(work.values()) - loss),
    }


def format_energy(b: dict) -> str:
    """The budget in one line for the text report."""
    put_in = sum(b["work_j"].values())
    at_impact = b["kinetic_at_impact_j"]
    return (
        f"energy budget      work {put_in:.0f} J ("
        + ", ".join(f"{k} {w:.0f}" for k, w in b["work_j"].items())
        + f"); at impact the head {at_impact['head']:.0f} J of {sum(at_impact.values()):.0f} kinetic; "
        f"shaft strain peak {b['strain_peak_j']:.1f} J at {b['strain_peak_time_s']:.3f} s, "
        f"{b['strain_at_impact_j']:.1f} at impact, {b['damping_loss_j']:.1f} damped"
    )
