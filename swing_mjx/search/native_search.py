"""The search on MuJoCo's C engine: a population's fitness from `mujoco.rollout`, the C engine's
scorer in the search's kernel (kernel.py, engines.py), for one search's population or a group's.

Each step, every member advances by one `mujoco.rollout` call (all cores), the muscle law in numpy
between steps (native.steps, as native.population_rollout). Sensors on the sensed model
(native.sensed_model with `frames`) give, at each step's start, what the measures read: the hub,
lead shoulder, wrist and Club_Distal positions, Club_Proximal's and Club_Distal's axes, the
clubhead point's velocity and the club's centre-of-mass velocity. After the swing (every member
past impact, or the horizon) the same measures (outcomes.sample, outcomes.radial_force) and the
same accumulation (simulate.summary_of_rows) as the MJX search turn them into Summaries, and the
objective scores them as problem.evaluate does. The two engines' fitness then differ only by their
arithmetic (float64 here, float32 in MJX): tests/search/test_native_search.py.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import jax
import jax.numpy as jnp
import numpy as np

from .. import distributed
from ..measures import objectives
from ..physics import controls, native, outcomes, simulate
from . import jitter, problem


@functools.lru_cache(maxsize=8)
def _scorer(prob: problem.Problem) -> Callable:
    """(t (T,), q_deg (P, T, 4), qd, tau, sensors (P, T, ns)) -> (fitness, penalty, Gx), jitted."""
    built, cfg = prob.setup.built, prob.cfg
    oc = outcomes.consts_from(built)
    nb, dt = built.mj.nbody, float(cfg.sim.dt)
    frames = jnp.asarray([built.mj.body(b).id for b in native.FRAME_BODIES])
    axes_of = jnp.asarray([built.mj.body(b).id for b in native.AXIS_BODIES])
    n_f, n_a = len(native.FRAME_BODIES), len(native.AXIS_BODIES)
    club_mass = float(np.sum(oc.club_mass))
    g = simulate.geometry_of(prob.setup, prob.default_params)
    ball = simulate.ball_of(prob.setup, prob.default_params)

    def frame(s):
        """The sample's inputs from one step's sensors: the bodies' positions and axes, and the
        clubhead point's velocity as Club_Distal's (with no spin, `sample` takes it as is)."""
        xpos = jnp.zeros((nb, 3)).at[frames].set(s[6 : 6 + 3 * n_f].reshape(n_f, 3))
        ax = s[6 + 3 * n_f : 6 + 3 * n_f + 9 * n_a].reshape(n_a, 3, 3)  # (body, axis, xyz)
        xmat = jnp.zeros((nb, 3, 3)).at[axes_of].set(jnp.swapaxes(ax, 1, 2))  # the axes as columns
        cvel = jnp.zeros((nb, 6)).at[oc.distal, 3:].set(s[3:6])
        return xpos, xmat, cvel

    def one(t, q_deg, qd, tau, sens):
        xpos, xmat, cvel = jax.vmap(frame)(sens)
        zero = jnp.zeros((nb, 3))
        smp = jax.vmap(lambda a, b, c: outcomes.sample(a, b, c, zero, oc))(xpos, xmat, cvel)
        mom = club_mass * sens[:, -3:]
        prev = jnp.concatenate([mom[:1], mom[:-1]])
        radial = jax.vmap(lambda a, b, xm: outcomes.radial_force(a, b, dt, xm, oc))(mom, prev, xmat)
        rows = jnp.concatenate([t[:, None], q_deg, qd, tau, smp, radial[:, None]], axis=1)
        return problem.scored_summary(prob, simulate.summary_of_rows(rows, g, prob.ref), ball)

    return jax.jit(jax.vmap(one, in_axes=(None, 0, 0, 0, 0)))


@functools.lru_cache(maxsize=8)
def _sensed(prob: problem.Problem):
    """The problem's model with the measures' sensors (native.sensed_model), compiled once."""
    return native.sensed_model(prob.setup.built, prob.cfg, frames=True)


def evaluate(prob: problem.Problem, x: np.ndarray, threads: int | None = None) -> tuple[np.ndarray, ...]:
    """Fitness, total penalty (m/s) and Gx (m/s) of a population `x` (P, n) on the C engine (the
    config's integrator and step, its stop rule), as problem.batch_evaluate gives them on MJX:
    each the mean over the timing perturbations where `optimiser.timing_jitter_ms` is on
    (jitter.py). In a run over several processes each process steps its own block of the members
    and every process gets the whole population's results (distributed.shared)."""
    once = functools.partial(evaluate_each, prob, threads=threads)
    return distributed.shared(jitter.wrap(prob, once))(np.asarray(x, float))


def evaluate_each(prob: problem.Problem, x: np.ndarray, threads: int | None = None) -> tuple[np.ndarray, ...]:
    """`evaluate` of each member as it is, unperturbed whatever `optimiser.timing_jitter_ms` says."""
    built, cfg = prob.setup.built, prob.cfg
    c = controls.unravel(prob.objective.controls, np.asarray(x, float))
    m = _sensed(prob)
    n_steps = prob.setup.n_steps
    # a golfer's downswing may run past the impact (it starts at the swing's own torso turn): the
    # validation streams the whole horizon, as simulate.summary streams past the impact to its end
    stop = cfg.sim.stop_at_impact and prob.golfer is None
    ts, cols = [], ([], [], [], [])  # q (deg), qd, tau, sensors
    for t, q, qd, tau, s, _ in native.steps(m, built, cfg, c, n_steps, threads, stop):
        ts.append(t)
        for col, v in zip(cols, (np.rad2deg(q), qd, tau, s.copy())):
            col.append(v)
    # stopped past every member's impact: the last sample repeated (the summary is settled), so
    # every population has the one shape the scorer compiled for
    pad = n_steps - len(ts)
    ts = np.asarray(ts + [ts[-1]] * pad)
    stack = [np.stack(col + [col[-1]] * pad, axis=1) for col in cols]
    f, pen, gx = _scorer(prob)(ts, *stack)
    return np.asarray(f), np.asarray(pen), np.asarray(gx)


def evaluate_points(
    problems: tuple[problem.Problem, ...], x: np.ndarray, live: np.ndarray | None = None
) -> tuple[np.ndarray, ...]:
    """`evaluate` of a group's populations, x (R, P, n), point r on its own problem's model: (f,
    pen, gx) each (R, P). A point not `live` is not stepped (its fitness the objective's worst)."""
    f, pen, gx = (np.full(x.shape[:2], v) for v in (objectives.WORST, np.nan, np.nan))
    for r, prob in enumerate(problems):
        if live is None or live[r]:
            f[r], pen[r], gx[r] = evaluate(prob, x[r])
    return f, pen, gx
