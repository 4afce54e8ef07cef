"""Polishes of the search's best member (beyond the paper), by `optimiser.polish_method`:

- `cmaes` (the default): a local CMA-ES centred on the best member, its step a fraction of each
  gene's range (`polish_sigma`), `polish_members` a generation for `polish_steps` generations, on
  MuJoCo's C engine (at a few dozen members a generation the C engine is the faster one: at
  P = 64 in docs/performance.md). It stops where it can gain no more, on Hansen's tests
  (`polish_tests`). A stall is no such sign: from one search end in the 18/24 basin it gains
  nothing for 90 generations, then 0.09 m/s (experiments/2026-12-25_stop_rule), so
  `polish_patience` (stop after that many generations without a gain above `cma_tol_fun`) is off
  by default.
  The search's end is often not a local optimum: from `make run`'s GA ends (seeds 0-2, 38.9-39.3 m/s)
  200 generations of 32 reached 42.03-42.07, for 13 % of the GA's evaluations (experiments/2026-12-17_strategies/README.md).
- `adam`: MJX is differentiable, so the fitness of one swing can be climbed with optax's Adam
  through the whole simulation. The impact time is found by interpolating the crossing of the
  ball's plane, so Gx at impact is a smooth function of the timing vector between crossings, but
  the penalties have kinks.

Either keeps the best point seen and reports whether it improved on the search's.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import jax
import jax.numpy as jnp
import numpy as np
import optax

from .. import config
from . import cmaes, native_search, problem, stopping
from .problem import Problem


def _outcome(best_x, best_f: float, start_f: float, history: list[float], **more) -> dict:
    return {
        "x": np.asarray(best_x),
        "fitness": best_f,
        "ga_fitness": start_f,
        "improved": best_f > start_f,
        "gain": best_f - start_f,
        "history": history,
        **more,
    }


def config_args(opt: config.Optimiser) -> dict:
    """`local_cmaes`'s settings from the config (`optimiser.polish_*`, the seed, and the stopping
    tests at `cma_tol_fun` and `cma_tol_x`), so every caller polishes as `optimise` does."""
    return dict(
        generations=int(opt.polish_steps),
        sigma=opt.polish_sigma,
        members=int(opt.polish_members),
        seed=int(opt.seed),
        tests=bool(opt.polish_tests),
        patience=int(opt.polish_patience),
        tol_fun=opt.cma_tol_fun,
        tol_x=opt.cma_tol_x,
    )


def _stopped_by(fired: np.ndarray | None, history: list[float], patience: int, tol: float) -> str | None:
    """What ends the polish after this generation: the first of Hansen's tests that holds (`fired`,
    None where they are not read), else a stall of `patience` generations (stopping.stalled)."""
    if fired is not None and fired.any():
        return cmaes.STOP_TESTS[int(np.argmax(fired))]
    if stopping.stalled(history, patience, tol) is not None:
        return f"no gain above {tol:g} in {patience} generations"
    return None


def local_cmaes(
    prob: Problem,
    x0: np.ndarray,
    generations: int,
    sigma: float,
    members: int,
    seed: int = 0,
    log: Callable[[str], None] = print,
    fitness: Callable[[np.ndarray], np.ndarray] | None = None,
    tests: bool = False,
    patience: int = 0,
    tol_fun: float = 1e-3,
    tol_x: float = 1e-5,
) -> dict:
    """A CMA-ES of `members` a generation centred on `x0` at step `sigma` (a fraction of each
    gene's range), for at most `generations` generations: it stops earlier where it can gain no
    more: with `tests`, once Hansen's stopping tests hold for it (cmaes.stops at `tol_fun` and
    `tol_x`, as for the search's own CMA-ES); once the best seen has risen by no more than
    `tol_fun` over the last `patience` generations (0: off; stopping.stalled, the run's plateau
    rule); or once its step has collapsed (a generation that is no longer finite, which a long
    polish of a sharp optimum reaches in float32). Returns the best
    member seen (`x0` where none is better), its fitness, the fitness of `x0`, each generation's
    best so far, and what stopped it (`stopped`: None at the budget). `fitness` maps a population
    (P, n) to its fitness (P,); by default the problem's on the C engine."""
    if fitness is None:

        def fitness(x):
            return native_search.evaluate(prob, x)[0]

    p = cmaes.params(prob.lo, prob.hi, sigma, members, tol_x, tol_fun)
    st = cmaes.init(jax.random.PRNGKey(seed), p, members)
    # centred on x0 and past the first generation, which would only re-centre the mean
    st = dataclasses.replace(st, mean=cmaes.to_box(jnp.asarray(x0), p), age=st.age + 1)
    ask, tell, held = jax.jit(cmaes.ask), jax.jit(cmaes.tell), jax.jit(cmaes.stops)
    key = jax.random.fold_in(jax.random.PRNGKey(seed), 1)
    start_f = float(np.asarray(fitness(np.asarray(x0, float)[None]), float)[0])
    best_x, best_f, history = np.asarray(x0, float), start_f, [start_f]
    stopped = None
    for g in range(generations):
        x = np.asarray(ask(jax.random.fold_in(key, g), st, p), float)
        if not np.all(np.isfinite(x)):  # the step has collapsed below float32: nothing more to draw
            stopped = "step collapsed"
            break
        f = np.asarray(fitness(x), float)
        st = tell(st, x, f, p)
        i = int(np.argmax(np.where(np.isfinite(f), f, -np.inf)))  # a NaN member is never the best
        if f[i] > best_f:
            best_x, best_f = x[i], float(f[i])
        history.append(best_f)
        if (g + 1) % 10 == 0 or g + 1 == generations:
            log(f"polish generation {g + 1}/{generations}: best {best_f:.3f} (the search's {start_f:.3f})")
        stopped = _stopped_by(np.asarray(held(st, p)) if tests else None, history, patience, tol_fun)
        if stopped:
            break
    if stopped:
        log(f"polish stopped after generation {len(history) - 1}/{generations}: {stopped} (converged)")
    return _outcome(best_x, best_f, start_f, history, stopped=stopped, generations_run=len(history) - 1)


def polish(prob: Problem, x0: np.ndarray, steps: int, lr: float, log: Callable[[str], None] = print) -> dict:
    base = prob.default_params
    # the gradient needs the fixed-length scan (a while loop has no reverse-mode derivative)
    prob = dataclasses.replace(prob, setup=dataclasses.replace(prob.setup, stop_at_impact=False))
    lo, hi = jnp.asarray(prob.lo), jnp.asarray(prob.hi)

    def fitness(x):
        f, _, _ = problem.evaluate(prob, x[None, :], base)
        return f[0]

    value_and_grad = jax.jit(jax.value_and_grad(fitness))
    opt = optax.adam(lr)
    x = jnp.asarray(x0)
    state = opt.init(x)
    f0 = None
    best_x, best_f = x, -np.inf
    history = []
    for i in range(steps + 1):
        f, g = value_and_grad(x)  # the value at x, and the way up from it
        f = float(f)
        f0 = f if f0 is None else f0
        history.append(f)
        if f > best_f:
            best_x, best_f = x, f
        if i:
            log(f"polish step {i}/{steps}: fitness {f:.3f} (best {best_f:.3f}, GA {f0:.3f})")
        if i == steps:
            break
        if not np.all(np.isfinite(np.asarray(g))):
            log(f"polish step {i + 1}: non-finite gradient, stopping")
            break
        upd, state = opt.update(-g, state, x)  # ascend
        x = jnp.clip(optax.apply_updates(x, upd), lo, hi)
    return _outcome(best_x, best_f, f0, history)
