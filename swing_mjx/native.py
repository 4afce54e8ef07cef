"""The same swings on MuJoCo's C engine: a reference for tests and the native peer for benchmarks.

`trajectory` steps one swing with `mujoco.mj_step` in a Python loop, with the same muscle law and
the same outcome measures as simulate.py (numpy instead of JAX). `population_rollout` runs a whole
population with `mujoco.rollout`, one step at a time for all members at once (the muscle law needs
each member's joint speeds every step), on all cores.
"""

from __future__ import annotations

import os

import mujoco
import numpy as np

from . import config, controls, model, muscles, outcomes
from .names import PAPER_OFFSET
from .simulate import NS


class _Law:
    """Muscle law and wrist stop in numpy, for one member or a batch (leading axes)."""

    def __init__(self, cfg: config.Config, c: controls.Controls):
        self.p = muscles.numpy_params(muscles.MuscleParams.from_config(cfg.muscles))
        pas = cfg.passive
        self.stop = (np.deg2rad(pas.wrist_min_deg), pas.wrist_stop_stiffness, pas.wrist_stop_damping)
        timing, over = controls.split(c)
        self.onset, self.duration = np.asarray(timing.onset), np.asarray(timing.duration)
        self.tm_scale = np.asarray(over.get("tm_scale", cfg.timing.tm_scale))[..., None]
        self.omega_scale = np.asarray(over.get("omega_scale", cfg.timing.omega_scale))[..., None]

    def __call__(self, t, q, qd):
        tau = muscles.torque(t, qd, self.onset, self.duration, self.p, self.tm_scale, self.omega_scale, xp=np)
        ctrl = tau.copy()
        ctrl[..., 3] += muscles.wrist_stop(q[..., 3], qd[..., 3], *self.stop, xp=np)
        return tau, ctrl


def trajectory(
    built: model.Built, cfg: config.Config, c: controls.Controls, n_steps: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rows as in simulate.COLUMNS, qpos and qvel (each row the state at t_k) of one swing with
    genes `c` (scales not among them from the config's [timing]) on the C engine."""
    m = built.mj
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = built.qpos_init, built.qvel_init
    oc = outcomes.consts_from(built)
    law = _Law(cfg, c)

    def momentum() -> np.ndarray:
        return outcomes.club_momentum(d.cvel, d.xipos, d.subtree_com, oc, xp=np)

    mujoco.mj_forward(m, d)
    mom_prev = momentum()
    rows = np.zeros((n_steps, NS))
    qpos, qvel = np.zeros((n_steps, m.nq)), np.zeros((n_steps, m.nv))
    for k in range(n_steps):
        qpos[k], qvel[k] = d.qpos, d.qvel
        t, q, qd = d.time, d.qpos[:4] + PAPER_OFFSET, d.qvel[:4].copy()
        tau, ctrl = law(t, q, qd)
        d.ctrl[:] = ctrl
        mujoco.mj_step(m, d)
        s = outcomes.sample(d.xpos, d.xmat, d.cvel, d.subtree_com, oc, xp=np)
        mom = momentum()
        radial = outcomes.radial_force(mom, mom_prev, m.opt.timestep, d.xmat, oc)
        mom_prev = mom
        rows[k] = np.concatenate([[t], np.rad2deg(q), qd, tau, s, [radial]])
    return rows, qpos, qvel


def population_rollout(
    built: model.Built, cfg: config.Config, c: controls.Controls, n_steps: int, threads: int | None = None
) -> np.ndarray:
    """Final states (P, nstate) of a population with genes `c` (leading axis P), stepped together
    with `mujoco.rollout`."""
    from mujoco import rollout

    m = built.mj
    law = _Law(cfg, c)
    p_size = law.onset.shape[0]
    threads = threads or os.cpu_count() or 1
    datas = [mujoco.MjData(m) for _ in range(threads)]
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = built.qpos_init, built.qvel_init
    state0 = np.zeros(mujoco.mj_stateSize(m, spec))
    mujoco.mj_getState(m, d, state0, spec)
    state = np.tile(state0, (p_size, 1))
    nq = m.nq
    models = [m] * p_size
    out = np.zeros((p_size, 1, state.shape[1]))
    sens = np.zeros((p_size, 1, 0))
    # full-physics state layout: time, qpos, qvel, act, ...
    with rollout.Rollout(nthread=threads) as r:
        for _ in range(n_steps):
            t = state[0, 0]
            q = state[:, 1 : 1 + 4] + PAPER_OFFSET
            qd = state[:, 1 + nq : 1 + nq + 4]
            _, ctrl = law(t, q, qd)
            r.rollout(
                models,
                datas,
                state,
                np.ascontiguousarray(ctrl[:, None, :]),
                nstep=1,
                skip_checks=True,
                state=out,
                sensordata=sens,
            )
            state = out[:, 0, :].copy()
    return state
