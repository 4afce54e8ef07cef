"""The same swings on MuJoCo's C engine: a reference for tests and the native peer for benchmarks.

`trajectory` steps one swing with `mujoco.mj_step` in a Python loop, with the same muscle law and
the same outcome measures as simulate.py (numpy instead of JAX). `population_rollout` runs a whole
population with `mujoco.rollout`, one step at a time for all members at once (the muscle law needs
each member's joint speeds every step), on all cores.

MuJoCo's own warnings (e.g. "Nan, Inf or huge value in QACC" when a step is unstable) go to stderr
through `mujoco.set_mju_user_warning`, each kind once a swing or population (an unstable swing
warns at every step), never to stdout (where a `--json` command prints) nor to a
`MUJOCO_LOG.TXT` in the working directory; the instability itself is read from `MjData.warning`.
"""

from __future__ import annotations

import copy
import dataclasses
import os
import sys

import mujoco
import numpy as np

from .. import config
from ..names import PAPER_OFFSET
from . import controls, model, muscles, outcomes, simulate

_quiet = [False]  # `diverges` reads the instability itself; its caller says it in one line
_said: set[str] = set()  # the kinds of warning this swing said already: an unstable one warns every step


def _warn(msg: str) -> None:
    """MuJoCo's warning on stderr, once of each kind a swing (its text up to the DOF and time)."""
    kind = msg.split(" at DOF")[0].split(" Time =")[0]
    if _quiet[0] or kind in _said:
        return
    _said.add(kind)
    print(
        f"MuJoCo warning: {msg} (said once: later warnings like it are not shown)",
        file=sys.stderr,
        flush=True,
    )


mujoco.set_mju_user_warning(_warn)


class Law:
    """Muscle law and wrist stop in numpy, for one member or a batch (leading axes)."""

    def __init__(self, cfg: config.Config, genes: controls.Controls):
        self.p = muscles.numpy_params(muscles.MuscleParams.from_config(cfg.muscles))
        pas = cfg.passive
        self.stop = muscles.stop_params(pas)
        timing, over = controls.split(genes)
        self.onset, self.duration = np.asarray(timing.onset), np.asarray(timing.duration)
        self.tm_scale = np.asarray(over.get("tm_scale", cfg.timing.tm_scale))[..., None]
        self.omega_scale = np.asarray(over.get("omega_scale", cfg.timing.omega_scale))[..., None]

    def __call__(self, t, q, qd):
        tau = muscles.torque(t, qd, self.onset, self.duration, self.p, self.tm_scale, self.omega_scale, xp=np)
        ctrl = tau.copy()
        ctrl[..., 3] += muscles.wrist_stop(q[..., 3], qd[..., 3], *self.stop, xp=np)
        return tau, ctrl


def trajectory(
    built: model.Built, cfg: config.Config, genes: controls.Controls, n_steps: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows as in simulate.COLUMNS, qpos and qvel (each row the state at t_k) of one swing with
    genes `genes` (scales not among them from the config's [timing]) on the C engine."""
    m = built.mj
    d = mujoco.MjData(m)
    _said.clear()  # a new swing: its warnings are said again
    d.qpos[:], d.qvel[:] = built.qpos_init, built.qvel_init
    oc = outcomes.consts_from(built)
    law = Law(cfg, genes)

    def momentum() -> np.ndarray:
        return outcomes.club_momentum(d.cvel, d.xipos, d.subtree_com, oc, xp=np)

    mujoco.mj_forward(m, d)
    mom_prev = momentum()
    rows = np.zeros((n_steps, simulate.NS))
    qpos, qvel = np.zeros((n_steps, m.nq)), np.zeros((n_steps, m.nv))
    for k in range(n_steps):
        qpos[k], qvel[k] = d.qpos, d.qvel
        t, q, qd = d.time, d.qpos[:4] + PAPER_OFFSET, d.qvel[:4].copy()
        tau, ctrl = law(t, q, qd)
        d.ctrl[:] = ctrl
        # the sample of t_k from the state at t_k: after an RK4 step the kinematics are the last
        # stage's, not the start's (after an Euler step they are the start's: the same numbers)
        mujoco.mj_forward(m, d)
        s = outcomes.sample(d.xpos, d.xmat, d.cvel, d.subtree_com, oc, xp=np)
        mom = momentum()
        radial = outcomes.radial_force(mom, mom_prev, m.opt.timestep, d.xmat, oc)
        mom_prev = mom
        mujoco.mj_step(m, d)
        rows[k] = np.concatenate([[t], np.rad2deg(q), qd, tau, s, [radial]])
        if any(d.warning[w].number for w in _UNSTABLE):
            # MuJoCo resets an unstable simulation to the model's reference pose and goes on: the
            # swing diverged here, so the rest is NaN (a report says "diverged")
            rows[k:], qpos[k:], qvel[k:] = np.nan, np.nan, np.nan
            break
    return rows, qpos, qvel


_UNSTABLE = (
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_BADQACC,
)


FRAME_BODIES = ("torso", "arm", "club_proximal", "club_distal")  # xpos rows of outcomes.sample
AXIS_BODIES = ("club_proximal", "club_distal")  # xmat of outcomes.sample


def sensed_model(built: model.Built, cfg: config.Config, frames: bool = False) -> mujoco.MjModel:
    """The model with the clubhead point as a site and its position and velocity as sensors (what
    the stop rule reads every step); with `frames`, also what the measures read (native_search.py):
    the positions of FRAME_BODIES, the x, y, z axes of AXIS_BODIES and the club's centre-of-mass
    velocity. The built model's shaft stiffness and damping copied."""
    spec = mujoco.MjSpec.from_string(model.mjcf(cfg, built.geom, built.rigid))
    spec.body("club_distal").add_site(name="clubhead", pos=[0.0, 0.0, built.head_depth])
    sens, obj = mujoco.mjtSensor, mujoco.mjtObj
    for kind in (sens.mjSENS_FRAMEPOS, sens.mjSENS_FRAMELINVEL):
        spec.add_sensor(type=kind, objtype=obj.mjOBJ_SITE, objname="clubhead")
    if frames:
        for b in FRAME_BODIES:
            spec.add_sensor(type=sens.mjSENS_FRAMEPOS, objtype=obj.mjOBJ_XBODY, objname=b)
        for b in AXIS_BODIES:
            for kind in (sens.mjSENS_FRAMEXAXIS, sens.mjSENS_FRAMEYAXIS, sens.mjSENS_FRAMEZAXIS):
                spec.add_sensor(type=kind, objtype=obj.mjOBJ_XBODY, objname=b)
        spec.add_sensor(type=sens.mjSENS_SUBTREELINVEL, objtype=obj.mjOBJ_BODY, objname="club_proximal")
    m = spec.compile()
    m.jnt_stiffness[:], m.dof_damping[:] = built.mj.jnt_stiffness, built.mj.dof_damping
    return m


class _Impact:
    """The stop rule of simulate.summary on the sensed clubhead point: first crossing of the ball's
    plane toward the target, in front of the golfer and below the hub; or a diverged state."""

    def __init__(self, built: model.Built, p_size: int):
        self.ball, self.hub_z = built.ball, float(built.geom.hub[2])
        self.x_prev = np.full(p_size, np.nan)
        self.done = np.zeros(p_size, bool)

    def update(self, sens: np.ndarray, state: np.ndarray) -> None:
        rc, v = sens[:, :3], sens[:, 3:6]
        cross = (self.x_prev < self.ball[0]) & (rc[:, 0] >= self.ball[0]) & (v[:, 0] > 0)
        cross &= (rc[:, 1] < 0) & (rc[:, 2] < self.hub_z)
        self.done |= cross | ~np.all(np.isfinite(state), axis=1)
        self.x_prev = rc[:, 0].copy()  # `sens` is the rollout buffer, overwritten every step


def steps(
    mj_model: mujoco.MjModel,
    built: model.Built,
    cfg: config.Config,
    genes: controls.Controls,
    n_steps: int,
    threads: int | None = None,
    stop_at_impact: bool = False,
):
    """Step a population with `genes` (leading axis P) together with `mujoco.rollout` on the
    sensed model `mj_model`; yields, for each step k, (t_k, q_k (P, 4, rad), qd_k, tau_k, sensors at t_k
    (P, nsensordata), the state after the step (P, nstate)). With `stop_at_impact` it ends at the
    first check (every `sim.chunk_steps`-ish steps, as simulate.summary) after every member's
    impact."""
    from mujoco import rollout

    law = Law(cfg, genes)
    _said.clear()  # a new population: its warnings are said again
    p_size = law.onset.shape[0]
    threads = threads or os.cpu_count() or 1
    datas = [mujoco.MjData(mj_model) for _ in range(threads)]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    d = mujoco.MjData(mj_model)
    d.qpos[:], d.qvel[:] = built.qpos_init, built.qvel_init
    state0 = np.zeros(mujoco.mj_stateSize(mj_model, spec))
    mujoco.mj_getState(mj_model, d, state0, spec)
    state = np.tile(state0, (p_size, 1))
    nq, chunk = mj_model.nq, simulate.chunk_length(n_steps, cfg.sim.chunk_steps)
    models = [mj_model] * p_size
    out = np.zeros((p_size, 1, state.shape[1]))
    sens = np.zeros((p_size, 1, mj_model.nsensordata))
    impact = _Impact(built, p_size)
    # full-physics state layout: time, qpos, qvel, act, ...
    with rollout.Rollout(nthread=threads) as r:
        for k in range(n_steps):
            t = state[0, 0]
            q = state[:, 1 : 1 + 4] + PAPER_OFFSET
            qd = state[:, 1 + nq : 1 + nq + 4]
            tau, ctrl = law(t, q, qd)
            ctrl = np.ascontiguousarray(ctrl[:, None, :])
            r.rollout(models, datas, state, ctrl, nstep=1, skip_checks=True, state=out, sensordata=sens)
            state = out[:, 0, :].copy()
            impact.update(sens[:, 0], state)  # the sensors hold the sample of t_k, like a row
            yield t, q, qd, tau, sens[:, 0], state
            if stop_at_impact and (k + 1) % chunk == 0 and impact.done.all():
                return


def population_rollout(
    built: model.Built,
    cfg: config.Config,
    genes: controls.Controls,
    n_steps: int,
    threads: int | None = None,
    stop_at_impact: bool = False,
) -> tuple[np.ndarray, int]:
    """Final states (P, nstate) of a population with `genes` (leading axis P), stepped together
    with `mujoco.rollout` (`steps`), and the steps run."""
    m = sensed_model(built, cfg)
    k, state = 0, None
    for step in steps(m, built, cfg, genes, n_steps, threads, stop_at_impact):
        k, state = k + 1, step[-1]
    return state, k


def diverges(cfg: config.Config, integrator: str, dt: float) -> bool:
    """Whether the config's own swing goes non-finite on the C engine at this step (MuJoCo's
    warning about it is held back: the caller says it in its own words). The config's own model
    (model.build's, shared with the run) with the step and integrator changed on a copy."""
    c = config.merge(cfg, {"sim": {"integrator": integrator, "dt": dt}})
    built = model.build(cfg)
    m = copy.copy(built.mj)
    m.opt.timestep = dt
    m.opt.integrator = getattr(mujoco.mjtIntegrator, "mjINT_" + model.MJCF_INTEGRATORS[integrator].upper())
    genes = controls.from_config(controls.Timing, c.timing)
    _quiet[0] = True
    try:
        rows, _, _ = trajectory(dataclasses.replace(built, mj=m), c, genes, c.sim.n_steps)
    finally:
        _quiet[0] = False
    return not np.isfinite(rows).all()


def check_steps(cfg: config.Config) -> None:
    """Before a long run: the config's own swing at the search's step (`sim.dt`,
    `sim.integrator`) and at the report's (`sim.report_dt`, `sim.report_integrator`); a step on
    which it goes non-finite is refused in one line naming its key (a step past the stability of
    the shaft's highest bending mode, about 1000 rad/s for the R shaft)."""
    sim = cfg.sim
    for key, integrator, dt in (
        ("sim.dt", sim.integrator, sim.dt),
        ("sim.report_dt", sim.report_integrator, sim.report_dt),
    ):
        if diverges(cfg, integrator, dt):
            raise config.ConfigError(
                f"config key '{key}': the config's own swing diverges at this step ({integrator}, "
                f"{1000 * dt:g} ms): the shaft's bending needs a smaller step"
            )
