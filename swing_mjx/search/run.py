"""The run loop: a search kernel (kernel.py) over a problem's batched evaluation, generation by
generation, for one search (`optimise`) or a group side by side (`search`: a sweep's points, the
geometry readings), the one loop every caller shares.

Each generation is one compiled step; the loop prints a line per generation with the time left,
stops each search on the budget, the plateau rule or the strategy's own convergence tests
(stopping.py), checkpoints every N generations (checkpoints.py) and resumes from a checkpoint to
the same result as an uninterrupted run (each generation's key is `fold_in(seed, generation)`).
A group ends when every one of its searches has stopped; a stopped one is frozen meanwhile.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import jax
import numpy as np

from .. import distributed, rundir, runtime
from ..measures import objectives
from ..physics import simulate
from . import checkpoints, kernel, problem, stopping


@dataclass(frozen=True)
class SearchResult:
    """One search's end: its best member and fitness, its history (checkpoints.HIST_COLS, a row a
    generation it ran), the genes' names, its last state and what ended it ("generations",
    "plateau" or the name of the strategy's test)."""

    best_x: np.ndarray
    best_f: float
    history: np.ndarray
    names: tuple[str, ...]
    state: Any
    stopped: str

    @property
    def generations_run(self) -> int:
        return int(self.history[-1][0])


def _history_row(g: int, best_f, f, pen, gx, elapsed: float) -> list[float]:
    f = np.asarray(f)
    ok = f > objectives.WORST / 2
    i = int(np.argmax(f))
    return [
        g,
        float(best_f),
        float(f[ok].mean()) if ok.any() else np.nan,
        float(f[ok].min()) if ok.any() else np.nan,
        float(np.asarray(pen)[i]),
        float(np.asarray(gx)[i]),
        elapsed,
    ]


@dataclass
class _Loop:
    """What every generation of one call shares: the kernel, the budget, each search's history
    and what stopped it (None: still searching)."""

    kern: kernel.Kernel
    gens: int
    g0: int
    key: jax.Array
    base: simulate.Params
    t0: float
    log: Callable[[str], None]
    hists: list[list]
    done: list[str | None]
    timed: list = field(default_factory=list)  # durations of generations that compiled nothing

    def live(self) -> np.ndarray | None:
        """The group's mask of searches still going (None: one search)."""
        return None if self.kern.points is None else np.array([d is None for d in self.done])


def _start(kern: kernel.Kernel, ckpt: Path | None, log: Callable[[str], None]) -> tuple:
    """The state, the histories, what stopped each search and the first generation to run:
    afresh, or from the checkpoint `ckpt` (past the last generation where every search has run
    them all or has converged)."""
    n = 1 if kern.points is None else len(kern.points)
    if ckpt is None or not ckpt.exists():
        return None, [[] for _ in range(n)], [None] * n, 0
    gens = int(kern.prob.cfg.optimiser.generations)
    state, hists = checkpoints.resume(ckpt, kern)
    g0 = max(len(h) for h in hists)
    log(f"resuming from {ckpt} at generation {g0}")
    done = stopping.stopped_by(kern, state, hists)
    if g0 > gens:
        log(f"the checkpoint has run all {gens} generations: nothing left to run")
    elif all(d is not None for d in done):
        log(_stop_line(kern, 0, done[0], g0 - 1, gens, hists[0]) + ": nothing left to run")
        g0 = gens + 1
    return state, hists, done, g0


def _stop_line(kern: kernel.Kernel, i: int, name: str, g: int, gens: int, hist: list) -> str:
    line = stopping.stop_line(name, g, gens, hist, kern.prob.cfg.optimiser)
    return line if kern.points is None else f"  point {kern.points.labels[i]}: {line}"


def _generation(lp: _Loop, g: int, state):
    """One generation: evaluate and tell (the first compiles), the history rows of the searches
    still going and the progress line."""
    key, cold = jax.random.fold_in(lp.key, g), lp.kern.cold
    live = lp.live()
    if g == lp.g0 and cold:
        lp.log(f"gen {g:4d}/{lp.gens}  compiling the evaluation (once a run) ...")
    t_gen = time.time()
    with runtime.heartbeat(lp.log, "compiling", on=g == lp.g0 and cold):
        out = lp.kern.first(key, lp.base, live) if g == 0 else lp.kern.step(key, state, lp.base, live)
    state, f, pen, gx = out
    elapsed = time.time() - lp.t0
    if lp.kern.points is None:
        lp.hists[0].append(_history_row(g, state.best_f, f, pen, gx, elapsed))
    else:
        best = np.asarray(state.best_f)
        for r in np.flatnonzero(live):
            lp.hists[r].append(_history_row(g, best[r], f[r], pen[r], gx[r], elapsed))
    # the first generation of a (re)start compiles the evaluation, the second the strategy's small
    # steps around it (a fresh run's first `step`): neither says how long the rest will take
    if not (cold and g <= lp.g0 + 1):
        lp.timed.append(time.time() - t_gen)
    lp.log(_progress(lp, g, state, elapsed))
    return state


def _progress(lp: _Loop, g: int, state, elapsed: float) -> str:
    """One generation's line; the time left from the generations that compiled nothing."""
    left = (
        f"~{np.median(lp.timed) * (lp.gens - g):5.0f}s left" if lp.timed else "time left after the next one"
    )
    if lp.kern.points is None:
        row = lp.hists[0][-1]
        return (
            f"gen {g:4d}/{lp.gens}  best {row[1]:8.3f} ({lp.kern.prob.objective.unit})  gen-best Gx {row[5]:6.2f}  "
            f"mean {row[2]:9.3f}  elapsed {elapsed:6.1f}s  {left}"
        )
    best, going = np.asarray(state.best_f), sum(d is None for d in lp.done)
    return (
        f"  gen {g:4d}/{lp.gens}: best over points {best.max():8.3f}, worst {best.min():8.3f}, "
        f"{going} of {len(best)} searching  elapsed {elapsed:6.1f}s  {left}"
    )


def _converge(lp: _Loop, g: int, state) -> None:
    """Mark each search still going whose tests hold after generation `g` (none at the last: the
    budget ended it), with its stop line."""
    if g >= lp.gens:
        return
    for i, name in enumerate(stopping.stopped_by(lp.kern, state, lp.hists)):
        if name is not None and lp.done[i] is None:
            lp.done[i] = name
            lp.log(_stop_line(lp.kern, i, name, g, lp.gens, lp.hists[i]))


def _generations(lp: _Loop, state, ckpt: Path | None, write: bool, stop_after: int | None):
    """Generations `lp.g0`.. until the budget, every search's convergence or `stop_after`,
    checkpointed to `ckpt` where `write`; the last state."""
    cfg = lp.kern.prob.cfg
    with runtime.Signals(ckpt is not None) as sig:
        for g in range(lp.g0, lp.gens + 1):
            state = _generation(lp, g, state)
            stop = not distributed.agree(sig.got is None)  # any process signalled: all stop here
            # the same state and history in every process: the same decision
            _converge(lp, g, state)
            finished = all(d is not None for d in lp.done)
            last = g == lp.gens or finished
            if ckpt is not None and write and (g % int(cfg.optimiser.checkpoint_every) == 0 or last or stop):
                checkpoints.save_search(ckpt, lp.kern, state, lp.hists)
            if stop and not last:
                raise runtime.Interrupted(g, sig.got or "a signal to another process", ckpt)
            if finished or (stop_after is not None and g >= stop_after):
                break
    return state


def search(
    kern: kernel.Kernel,
    ckpt: Path | None = None,
    resume: bool = False,
    log: Callable[[str], None] | None = None,
    stop_after: int | None = None,
    base: simulate.Params | None = None,
    write: bool = True,
) -> list[SearchResult]:
    """Run the kernel's search (a group's side by side); one result per search.

    The checkpoint is `ckpt` (resume reads it; `write=False`: read, never written, as in every
    process of a distributed run but the first). `base` sets the shaft and geometry (traced: a new
    one does not recompile; a group's points' `bases` by default). With `ckpt`, SIGTERM or SIGINT
    ends the run after the generation in hand, checkpointed, with `runtime.Interrupted`; in a
    distributed run every process stops after the same generation when any of them got the signal.
    """
    log = log or runtime.say
    prob = kern.prob
    if base is None:
        base = prob.default_params if kern.points is None else kern.points.bases
    state, hists, done, g0 = _start(kern, ckpt if resume else None, log)
    t0 = time.time() - max((h[-1][-1] for h in hists if h), default=0.0)
    lp = _Loop(
        kern,
        int(prob.cfg.optimiser.generations),
        g0,
        jax.random.PRNGKey(int(prob.cfg.optimiser.seed)),
        base,
        t0,
        log,
        hists,
        done,
    )
    state = _generations(lp, state, ckpt, write, stop_after)
    return [_result(lp, state, i) for i in range(len(hists))]


def _result(lp: _Loop, state, i: int) -> SearchResult:
    one = lp.kern.state_of(state, i)
    return SearchResult(
        best_x=np.asarray(one.best_x),
        best_f=float(one.best_f),
        history=np.asarray(lp.hists[i]),
        names=lp.kern.prob.names,
        state=one,
        stopped=lp.done[i] or "generations",
    )


def optimise(
    prob: problem.Problem,
    out: rundir.RunDir | Path | None = None,
    resume: bool = False,
    log: Callable[[str], None] | None = None,
    stop_after: int | None = None,
    base: simulate.Params | None = None,
    kern: kernel.Kernel | None = None,
    write: bool = True,
) -> SearchResult:
    """One search of `prob` (`search` of its kernel, `kernel.build(prob)` unless `kern` is given:
    an earlier call's compiled functions, or another engine's, read with `prob`'s budget),
    checkpointed in the run directory `out` (its `RunDir`, or its path)."""
    rd = None if out is None else out if isinstance(out, rundir.RunDir) else rundir.RunDir(Path(out))
    ckpt = None if rd is None else rd.checkpoint
    if rd is not None and write:
        rd.root.mkdir(parents=True, exist_ok=True)
    kern = kernel.build(prob) if kern is None else dataclasses.replace(kern, prob=prob)
    return search(kern, ckpt, resume, log, stop_after, base, write)[0]
