"""The run loop: a search strategy over a problem's batched evaluation, generation by generation.

`optimise` runs the strategy (`optimiser.strategy`, strategies.py) on a `problem.Problem`,
one compiled step a generation, prints one line per generation with the time left, stops on the
budget, the plateau rule or the strategy's own convergence test, checkpoints every N generations
(checkpoints.py) and resumes from a checkpoint to the same result as an uninterrupted run (each
generation's key is `fold_in(seed, generation)`).
"""

from __future__ import annotations

import functools
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jax
import numpy as np

from .. import distributed, runtime
from ..measures import objectives
from ..physics import simulate
from . import checkpoints, optimiser, problem, stopping, strategies


def ga_params(prob: problem.Problem) -> optimiser.GAParams:
    """The paper's GA's parameters for this problem (the geometry search and the bench use the GA)."""
    return strategies.STRATEGIES["ga"].make_params(prob.cfg.optimiser, prob.lo, prob.hi)


def make_steps(prob: problem.Problem, evaluate: Callable | None = None) -> tuple[Callable, Callable]:
    """The strategy's (`optimiser.strategy`) first evaluation and its generation step:
    `first(key, base)`, `step(key, state, base)`. On MJX (`evaluate` None) both end in the same
    jit-compiled evaluate-and-tell (the simulation compiles once); a host `evaluate(x) -> (fitness,
    penalty, Gx)` (native_search.py: the C engine) is called between the jitted strategy's steps
    instead, and `base` is not read. Drawing the first population and asking for the next are
    small functions of their own."""
    opt = prob.cfg.optimiser
    pop = int(opt.population)
    strat = strategies.get(opt.strategy)
    gp = strat.make_params(opt, prob.lo, prob.hi)
    sh = problem.population_sharding(pop, opt.devices)
    # results replicated to every device: every process (distributed.py) holds the whole GA state
    rep = None if sh is None else jax.sharding.NamedSharding(sh.mesh, jax.sharding.PartitionSpec())

    if evaluate is None:
        scored = problem.batch_evaluate(prob, pop, opt.devices)

        @functools.partial(jax.jit, out_shardings=rep)
        def evaluate_tell(st, x, base):
            f, pen, gx = scored(x, base)
            return strat.tell(st, x, f, gp), f, pen, gx

    else:
        tell = jax.jit(lambda st, x, f: strat.tell(st, x, f, gp), out_shardings=rep)

        def evaluate_tell(st, x, _base):
            f, pen, gx = evaluate(np.asarray(x))
            # numpy, not a device array: in a run over several processes it is the same on every
            # process, a replicated input of the global `tell`
            return tell(st, x, np.asarray(f, x.dtype)), f, pen, gx

    init = jax.jit(lambda key: strat.init(key, gp, pop), out_shardings=rep)
    ask = jax.jit(lambda key, st: strat.ask(key, st, gp), out_shardings=rep)

    def first(key, base):
        st = init(key)
        return evaluate_tell(st, st.pop, base)

    def step(key, st, base):
        return evaluate_tell(st, ask(key, st), base)

    return first, step


def _history_row(g: int, state, f, pen, gx, elapsed: float) -> list[float]:
    f = np.asarray(f)
    ok = f > objectives.WORST / 2
    i = int(np.argmax(f))
    return [
        g,
        float(state.best_f),
        float(f[ok].mean()) if ok.any() else np.nan,
        float(f[ok].min()) if ok.any() else np.nan,
        float(np.asarray(pen)[i]),
        float(np.asarray(gx)[i]),
        elapsed,
    ]


@dataclass
class _Loop:
    """What every generation of one `optimise` call shares."""

    prob: problem.Problem
    gens: int
    g0: int
    key: jax.Array
    base: simulate.Params
    first: Callable
    step: Callable
    cold: bool  # the functions compile in this call
    t0: float
    log: Callable[[str], None]
    hist: list
    timed: list  # durations of generations that compiled nothing (for time left)


def _start(prob: problem.Problem, ckpt: Path | None, log: Callable[[str], None], test: Callable) -> tuple:
    """The state, history and first generation to run: afresh, or from the checkpoint `ckpt`
    (past the last generation where it has run them all or has converged by `test`,
    `stop_test`'s)."""
    if ckpt is None or not ckpt.exists():
        return None, [], 0
    opt = prob.cfg.optimiser
    gens = int(opt.generations)
    state, hist = checkpoints.load(ckpt, prob.cfg)
    state = checkpoints.placed(prob, state)
    log(f"resuming from {ckpt} at generation {int(state.gen)}")
    g0 = int(state.gen)
    if g0 > gens:
        log(f"the checkpoint has run all {gens} generations: nothing left to run")
    elif (name := stopping.stopped_by(prob, test, state, hist)) is not None:
        log(stopping.stop_line(name, g0 - 1, gens, hist, opt) + ": nothing left to run")
        g0 = gens + 1
    return state, hist, g0


def _generation(lp: _Loop, g: int, state):
    """One generation: evaluate and tell (the first compiles), its history row and progress line."""
    key = jax.random.fold_in(lp.key, g)
    if g == lp.g0 and lp.cold:
        lp.log(f"gen {g:4d}/{lp.gens}  compiling the evaluation (once a run) ...")
    t_gen = time.time()
    with runtime.heartbeat(lp.log, "compiling", on=g == lp.g0 and lp.cold):
        state, f, pen, gx = lp.first(key, lp.base) if g == 0 else lp.step(key, state, lp.base)
    row = _history_row(g, state, f, pen, gx, time.time() - lp.t0)
    # the first generation of a (re)start compiles the evaluation, the second the GA's small steps
    # around it (a fresh run's first `step`): neither says how long the rest will take
    if not (lp.cold and g <= lp.g0 + 1):
        lp.timed.append(time.time() - t_gen)
    lp.hist.append(row)
    lp.log(_progress(g, lp.gens, row, lp.prob.objective.unit, lp.timed))
    return state


def _progress(g: int, gens: int, row: list[float], unit: str, timed: list[float]) -> str:
    """One generation's line; the time left from the generations that compiled nothing."""
    left = f"~{np.median(timed) * (gens - g):5.0f}s left" if timed else "time left after the next one"
    return (
        f"gen {g:4d}/{gens}  best {row[1]:8.3f} ({unit})  gen-best Gx {row[5]:6.2f}  "
        f"mean {row[2]:9.3f}  elapsed {row[-1]:6.1f}s  {left}"
    )


def _generations(
    lp: _Loop, state, ckpt: Path | None, write: bool, stop_after: int | None, test: Callable
) -> tuple[Any, str]:
    """Generations `lp.g0`.. until the budget, a convergence test (`test`, `stop_test`'s) or
    `stop_after`, checkpointed to `ckpt` where `write`; the last state and what ended the run."""
    prob, gens, hist, log = lp.prob, lp.gens, lp.hist, lp.log
    opt = prob.cfg.optimiser
    with runtime.Signals(ckpt is not None) as sig:
        for g in range(lp.g0, gens + 1):
            state = _generation(lp, g, state)
            stop = not distributed.agree(sig.got is None)  # any process signalled: all stop here
            # the same state and history in every process: the same decision
            converged = stopping.stopped_by(prob, test, state, hist)
            if converged is not None and g < gens:
                log(stopping.stop_line(converged, g, gens, hist, opt))
            last = g == gens or converged is not None
            if ckpt is not None and write and (g % int(opt.checkpoint_every) == 0 or last or stop):
                checkpoints.save(ckpt, state, hist, prob.cfg)
            if stop and not last:
                raise runtime.Interrupted(g, sig.got or "a signal to another process", ckpt)
            if converged is not None and g < gens:
                return state, converged
            if stop_after is not None and g >= stop_after:
                break
    if lp.g0 > gens and hist:  # resumed a finished run: what ended it then
        return state, stopping.stopped_by(prob, test, state, hist) or "generations"
    return state, "generations"


def optimise(
    prob: problem.Problem,
    out: Path | None = None,
    resume: bool = False,
    log: Callable[[str], None] | None = None,
    stop_after: int | None = None,
    base: simulate.Params | None = None,
    step_fns: tuple | None = None,
    write: bool = True,
    cold: bool | None = None,
) -> dict:
    """Run the search; returns {'best_x', 'best_f', 'history', 'names', 'state', 'stopped'}
    ('stopped': "generations", "plateau" or the name of the strategy's test that ended it).

    Checkpoints go under `out` (resume reads them; `write=False`: read, never written, as in every
    process of a distributed run but the first). `base` sets the shaft (traced: a new shaft does
    not recompile); `step_fns` reuses the compiled functions of an earlier call (`make_steps`), or
    gives another engine's (engines.py; `cold`: they compile in this call, as MJX's do without).
    With `out`, SIGTERM or SIGINT ends the run after the generation in hand, checkpointed, with
    `runtime.Interrupted`; in a distributed run every process stops after the same generation when any
    of them got the signal.
    """
    log = log or (lambda s: print(s, file=sys.stderr, flush=True))
    opt = prob.cfg.optimiser
    gens = int(opt.generations)
    base = prob.default_params if base is None else base
    first, step = step_fns or make_steps(prob)
    base_key = jax.random.PRNGKey(int(opt.seed))
    ckpt = out / checkpoints.CHECKPOINT if out is not None else None
    if out is not None and write:
        out.mkdir(parents=True, exist_ok=True)
    test = stopping.stop_test(prob)
    state, hist, g0 = _start(prob, ckpt if resume else None, log, test)
    t0 = time.time() - (hist[-1][-1] if hist else 0.0)
    cold = step_fns is None if cold is None else cold
    lp = _Loop(prob, gens, g0, base_key, base, first, step, cold, t0, log, hist, [])
    state, stopped = _generations(lp, state, ckpt, write, stop_after, test)
    return {
        "best_x": np.asarray(state.best_x),
        "best_f": float(state.best_f),
        "history": np.asarray(hist),
        "names": prob.names,
        "state": state,
        "stopped": stopped,
    }
