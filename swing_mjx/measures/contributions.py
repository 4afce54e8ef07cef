"""Where the clubhead speed comes from: a segment-contribution (induced-velocity) analysis.

The clubhead point's velocity is linear in the joint speeds, `v = J(q) qdot`, so at impact it splits
exactly into one term per degree of freedom: each column of the point Jacobian times that joint's
speed. Grouped as the paper's joints (torso, shoulder, arm, wrist) plus the shaft's six bending
joints together ("shaft": the recoil of the flexible club), the five vectors sum to the clubhead
velocity. Beside it the shaft's "kick" as MacKenzie's thesis measures it: the rate at which the
lead/lag deflection (figure 5's, lead positive) changes at impact, in m/s (his fast golfer's
regular shaft: 10.51 m/s). And the work each muscle torque generator did up to impact,
`W_i = sum_k tau_i(t_k) qdot_i(t_k) dt`, which says which generator put the energy in (MacKenzie
& Sprigings 2009 discuss the proximal-to-distal sequencing this quantifies).

Both are computed on MuJoCo's C engine from a stored trajectory (qpos, qvel per step), the
velocity split interpolated between the two steps that bracket impact like every other impact value.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..names import JOINTS
from ..physics import model
from ..physics.simulate import COL
from .trajectory import Trajectory

SOURCES = ("torso", "shoulder", "arm", "wrist", "shaft")


def head_jacobian(built: model.Built, d: mujoco.MjData, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The clubhead point `r_c` (the shaft line extended to the head's CM depth) at `qpos`, and its
    (3, nv) point Jacobian: column `i` is where joint `i` alone moves it (m/s per rad/s)."""
    m = built.mj
    d.qpos[:] = qpos
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    distal = m.body("club_distal").id
    rc = d.xpos[distal] + d.xmat[distal].reshape(3, 3)[:, 2] * built.head_depth
    jacp = np.zeros((3, m.nv))
    mujoco.mj_jac(m, d, jacp, None, rc, distal)
    return rc, jacp


def _split_at(built: model.Built, d: mujoco.MjData, qpos: np.ndarray, qvel: np.ndarray) -> np.ndarray:
    """(5, 3): the clubhead point's velocity from each source at one state (m/s)."""
    _, jacp = head_jacobian(built, d, qpos)
    per_dof = jacp * qvel[None, :]  # (3, nv)
    out = np.zeros((len(SOURCES), 3))
    out[:4] = per_dof[:, :4].T
    out[4] = per_dof[:, 4:].sum(axis=1)
    return out


def bracket(times: np.ndarray, t_impact: float) -> tuple[int, float]:
    """The step `k` after impact and the fraction `alpha` of the step before it at which impact
    falls (`times[k-1] <= t_impact < times[k]`): a value at impact is `a + alpha (b - a)` of the
    two steps' values, as every impact value is read."""
    k = int(np.searchsorted(times, t_impact, side="right"))
    k = min(max(k, 1), len(times) - 1)
    return k, float(np.clip((t_impact - times[k - 1]) / (times[k] - times[k - 1]), 0.0, 1.0))


def velocity_split(
    built: model.Built, qpos: np.ndarray, qvel: np.ndarray, t: np.ndarray, t_impact: float
) -> np.ndarray:
    """(5, 3) contributions at impact, interpolated between the bracketing steps (rows at `t`)."""
    k, alpha = bracket(t, t_impact)
    d = mujoco.MjData(built.mj)
    a = _split_at(built, d, qpos[k - 1], qvel[k - 1])
    b = _split_at(built, d, qpos[k], qvel[k])
    return a + alpha * (b - a)


def kick(rows: np.ndarray, t_impact: float) -> float:
    """The lead/lag deflection's time derivative at impact (m/s, toward lead positive): central
    differences over the stored steps, interpolated between the two that bracket impact. Zero for
    a rigid club."""
    t = rows[:, COL["t"]]
    use = np.isfinite(t) & (t >= 0)
    t, lead = t[use], rows[use, COL["lead"]]
    rate = np.gradient(lead, t)
    k, alpha = bracket(t, t_impact)
    return float(rate[k - 1] + alpha * (rate[k] - rate[k - 1]))


def generator_work(rows: np.ndarray, t_impact: float | None, dt: float) -> np.ndarray:
    """(4,) work (J) of each muscle torque generator from the top to impact (or the horizon)."""
    t = rows[:, COL["t"]]
    use = t < t_impact if t_impact is not None else np.ones(len(t), bool)
    tau = rows[use, COL["tau_torso"] : COL["tau_wrist"] + 1]
    qd = rows[use, COL["qd_torso"] : COL["qd_wrist"] + 1]
    return (tau * qd).sum(axis=0) * dt


def generator_peaks(rows: np.ndarray, t_impact: float | None) -> tuple[np.ndarray, np.ndarray]:
    """(4,) the time (s) of each generator's largest torque before impact (or the horizon), and (4,)
    its joint's speed then (rad/s, positive in the downswing direction). A negative speed is a
    generator at its peak while its joint turns against it, lengthening: eq. 3's force-velocity
    factor is then above 1 (the eccentric branch, docs/model.md)."""
    t = rows[:, COL["t"]]
    use = t < t_impact if t_impact is not None else np.isfinite(t)
    tau = rows[use, COL["tau_torso"] : COL["tau_wrist"] + 1]
    qd = rows[use, COL["qd_torso"] : COL["qd_wrist"] + 1]
    k = np.argmax(tau, axis=0)
    return t[use][k], qd[k, np.arange(len(JOINTS))]


def report(traj: Trajectory) -> dict:
    """`velocity_contribution_mps` (per source `[x, y, z]`, null without impact), `kick_mps` (the
    lead/lag deflection's rate at impact, null without impact), `generator_work_j` and the time and joint speed of each generator's peak (per generator), and
    the `address` the geometry implies, for a swing report."""
    built, rows, t_impact = traj.built, traj.rows, traj.t_impact
    dt = float(built.mj.opt.timestep)
    work = generator_work(rows, t_impact, dt)
    when, speed = generator_peaks(rows, t_impact)
    out: dict = {
        "generator_work_j": {j: float(w) for j, w in zip(JOINTS, work)},
        "peak_torque_time_s": {j: float(x) for j, x in zip(JOINTS, when)},
        "peak_torque_joint_speed_radps": {j: float(x) for j, x in zip(JOINTS, speed)},
        "address": model.address_summary(built),
    }
    if t_impact is None:
        out["velocity_contribution_mps"] = out["kick_mps"] = None
        return out
    split = velocity_split(built, traj.qpos, traj.qvel, traj.times, t_impact)
    out["velocity_contribution_mps"] = {s: [float(x) for x in v] for s, v in zip(SOURCES, split)}
    out["kick_mps"] = kick(rows, t_impact)
    return out
