"""One compiled search for many sweep points: every point's population side by side.

A group of points (points.py) differs only in traced settings, so the strategy (`optimiser.strategy`,
strategies.py) runs for all of them at once. Its `ask` and `tell` are `vmap`ped over the points,
and the points' populations are flattened into one batch of R x P members, each with its own point's
`simulate.Params`, for one jit-compiled evaluation (`problem.evaluate_members`). That batch is sharded
over the host's devices and goes through the CPU lowering as a single population would
(`problem.population_sharding`, `problem.lowered`).

Every point draws the same random numbers (common random numbers): point i's search is the one it
would run alone with the same seed. The differences between points are then the settings' and not
the draws', and a point's result does not depend on which other points share its group.

The group stops when every point has met the plateau rule (`stopping.plateau`), or at the generation
ceiling. Its state and history are checkpointed every `optimiser.checkpoint_every` generations, so a
killed sweep resumes inside a group as well as between groups. SIGTERM or SIGINT ends the search
after the generation in hand, checkpointed (`runtime.Interrupted`), as for `optimise`.
"""

from __future__ import annotations

import dataclasses
import functools
import time
from collections.abc import Callable
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from ... import config, runtime
from ...physics import lowering, simulate
from ...search import checkpoints, jitter, problem, stopping, strategies


class SweepCheckpointError(checkpoints.CheckpointError):
    """A group checkpoint that does not belong to this sweep; the message is one line."""


def make_step(prob: problem.Problem, n_points: int) -> tuple[Callable, Callable, Callable]:
    """(init, evaluate_tell, ask) for `n_points` points of `prob`'s group; `evaluate_tell` is
    the one compiled evaluation (its cache size is the group's compile count)."""
    opt = prob.cfg.optimiser
    pop = int(opt.population)
    strat = strategies.get(opt.strategy)
    gp = strat.make_params(opt, prob.lo, prob.hi)
    members = n_points * pop
    copies = jitter.copies(prob)  # each member's simulated swings
    sh = problem.population_sharding(members * copies, opt.devices)
    rep = None if sh is None else jax.sharding.NamedSharding(sh.mesh, jax.sharding.PartitionSpec())

    def scored(x, base):
        if sh is not None:
            x = jax.lax.with_sharding_constraint(x, sh)
        return problem.evaluate_members(prob, x, base)

    lower = problem.lowered(prob.cfg.sim, members * copies, opt.devices)
    scored = jitter.wrap(prob, lowering.rewrite(scored) if lower else scored)

    @functools.partial(jax.jit, out_shardings=rep)
    def evaluate_tell(st, x, base):
        flat = x.reshape(members, x.shape[-1])
        per_member = jax.tree_util.tree_map(lambda a: jnp.repeat(a, pop * copies, axis=0), base)
        f, pen, gx = (a.reshape(n_points, pop) for a in scored(flat, per_member))
        return jax.vmap(strat.tell, in_axes=(0, 0, 0, None))(st, x, f, gp), f, pen, gx

    def init(key):
        st = strat.init(key, gp, pop)
        return jax.tree_util.tree_map(lambda a: jnp.broadcast_to(a, (n_points,) + a.shape), st)

    ask = jax.jit(
        lambda key, st: jax.vmap(strat.ask, in_axes=(None, 0, None))(key, st, gp), out_shardings=rep
    )
    return jax.jit(init, out_shardings=rep), evaluate_tell, ask


def _save(path: Path, state, hist: np.ndarray, cfg: config.Config, labels: list[str]) -> None:
    """The group's checkpoint, in the one format (checkpoints.py), with its points' labels."""
    checkpoints.save(path, state, hist, cfg, labels=np.asarray(labels))


def _load(path: Path, template, cfg: config.Config, labels: list[str]) -> tuple:
    """The state and history saved at `path`, checked against this group's config (the one resume
    rule, checkpoints.resume_differences) and points."""
    names = [f.name for f in dataclasses.fields(template)]
    a, saved = checkpoints.read(path, [*names, "labels"], SweepCheckpointError, "sweep checkpoint")
    differ = checkpoints.resume_differences(saved, cfg)
    if differ or list(a["labels"]) != labels:
        why = f"{', '.join(differ)} differ" if differ else "its points differ"
        raise SweepCheckpointError(f"sweep checkpoint '{path}': saved under another sweep ({why})")
    if any(a[k].shape != getattr(template, k).shape for k in names):
        raise SweepCheckpointError(f"sweep checkpoint '{path}': its state has other shapes than this group's")
    return type(template)(**{k: jnp.asarray(a[k]) for k in names}), a["hist"]


def _converged(hist: np.ndarray, opt: config.Optimiser) -> bool:
    """Every point meets the plateau rule (hist: generations x points of the best fitness)."""
    return all(
        stopping.plateau([[0.0, b] for b in hist[:, i]], opt) is not None for i in range(hist.shape[1])
    )


def optimise_group(
    prob: problem.Problem,
    bases: simulate.Params,
    labels: list[str],
    ckpt: Path | None = None,
    log: Callable[[str], None] = print,
    steps: tuple | None = None,
) -> dict:
    """Search every point of a group (`bases`: Params with a leading axis of R points) at once.
    Returns best_x (R, n), best_f (R,), history (generations x R best fitness), the generations
    run and whether the plateau rule stopped it."""
    opt = prob.cfg.optimiser
    gens, n_points = int(opt.generations), len(labels)
    init, evaluate_tell, ask = steps or make_step(prob, n_points)
    key = jax.random.PRNGKey(int(opt.seed))
    st, hist, g0 = None, np.zeros((0, n_points)), 0
    if ckpt is not None and ckpt.exists():
        st, hist = _load(ckpt, init(key), prob.cfg, labels)
        g0 = len(hist)
        log(f"  resuming the group's search at generation {g0}")
    t0 = time.time()
    stopped = g0 > 0 and _converged(hist, opt)
    with runtime.Signals(ckpt is not None) as sig:
        for g in range(g0, gens + 1):
            if stopped:
                break
            k = jax.random.fold_in(key, g)
            st0 = init(k) if g == 0 else st
            # the first generation of a call compiles (or reads the cache)
            with runtime.heartbeat(log, "compiling the group's evaluation", on=g == g0):
                st, _, _, _ = evaluate_tell(st0, st0.pop if g == 0 else ask(k, st), bases)
            best = np.asarray(st.best_f)
            hist = np.vstack([hist, best[None]])
            stopped = _converged(hist, opt) and g < gens
            log(
                f"  gen {g:3d}/{gens}: best over points {best.max():8.3f}, worst {best.min():8.3f}  "
                f"elapsed {time.time() - t0:6.1f}s"
                + ("  (converged: every point on its plateau)" if stopped else "")
            )
            halt = sig.got is not None and g < gens and not stopped
            if ckpt is not None and (g % int(opt.checkpoint_every) == 0 or g == gens or stopped or halt):
                _save(ckpt, st, hist, prob.cfg, labels)
            if halt:
                raise runtime.Interrupted(g, sig.got, ckpt)
    return {
        "best_x": np.asarray(st.best_x),
        "best_f": np.asarray(st.best_f),
        "history": hist,
        "generations_run": len(hist) - 1,
        "stopped": "plateau" if len(hist) - 1 < gens else "generations",
        "compiles": evaluate_tell._cache_size(),
    }
