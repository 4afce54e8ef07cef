"""The search of a problem, resolved once: its strategy, the strategy's params, the engine's step
functions and the strategy's convergence tests, for one search or for a group side by side.

`build(prob)` reads the two registries (`optimiser.strategy`, strategies.py; `optimiser.engine`,
engines.py) once; the run loop (run.py), its stopping (stopping.py) and its checkpoints
(checkpoints.py) are handed the `Kernel` and look nothing up again.

A group (`Points`: a sweep's points, the geometry readings) is R searches of one problem that
differ in traced settings (MJX: each point's `simulate.Params`) or in their model (the C engine:
each point's own problem). Its state has a leading axis of R; every point draws the same random
numbers (common random numbers), so point i's search is the one it would run alone with the same
seed: on the C engine exactly (each point is stepped by one search's own jitted functions in
turn), on MJX up to float32 rounding (the strategy vmapped over the points beside the group's one
compiled evaluation). A point whose tests hold is frozen (its state told no more) while the
others go on.

Every step is `first(key, base, live)` or `step(key, state, base, live)` -> (state, fitness,
penalty, Gx); `live` is the group's (R,) mask of points still searching (None for one search).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from ..physics import simulate
from . import engines, jitter, problem, strategies


@dataclass(frozen=True, eq=False)
class Points:
    """The searches of a group: their labels, each one's Params stacked on a leading axis (read by
    MJX) and each one's own problem (read by the C engine, which steps one model at a time)."""

    labels: tuple[str, ...]
    bases: simulate.Params
    problems: tuple[problem.Problem, ...] = ()

    def __len__(self) -> int:
        return len(self.labels)


@dataclass(frozen=True, eq=False)
class Kernel:
    """One problem's search, every lookup done: what the run loop steps, tests and checkpoints."""

    prob: problem.Problem
    strategy: strategies.Strategy
    params: Any
    engine: engines.Engine
    first: Callable  # (key, base, live) -> (state, f, pen, gx)
    step: Callable  # (key, state, base, live) -> (state, f, pen, gx)
    fired: Callable  # state -> bool (tests,), or (R, tests) for a group
    points: Points | None = None
    cold: bool = True  # its functions compile in their first call

    def stops(self, state) -> list[str | None]:
        """The first of the strategy's tests that holds for each search's state, else None."""
        hits = np.asarray(self.fired(state)).reshape(-1, len(self.strategy.tests))
        return [self.strategy.tests[int(np.argmax(h))] if h.any() else None for h in hits]

    def state_of(self, state, i: int):
        """Search `i`'s own state: the state itself for one search, its point's slice for a group."""
        return state if self.points is None else _row(state, i)

    def fresh(self):
        """A fresh state's fields (shapes and dtypes) for one search of this problem."""
        return self.strategy.abstract_state(self.prob.cfg.optimiser, len(self.prob.lo))

    def warm(self) -> Kernel:
        """The same kernel, its functions compiled already (a second run on them)."""
        return dataclasses.replace(self, cold=False)


def strategy_of(opt) -> strategies.Strategy:
    """The strategy `optimiser.strategy` names (a one-line ConfigError for an unknown one): the one
    place the registry is read."""
    return strategies.get(opt.strategy)


def build(prob: problem.Problem, points: Points | None = None, engine: str | None = None) -> Kernel:
    """The kernel of `prob` on `engine` (default `optimiser.engine`): one search, or the group
    `points` side by side."""
    opt = prob.cfg.optimiser
    strat = strategy_of(opt)
    gp = strat.make_params(opt, prob.lo, prob.hi)
    eng = engines.get(engine or opt.engine)
    pop = int(opt.population)
    n = 1 if points is None else len(points)
    sh = problem.population_sharding(n * pop * jitter.copies(prob), opt.devices)
    # results replicated to every device: every process (distributed.py) holds the whole state
    rep = None if sh is None else jax.sharding.NamedSharding(sh.mesh, jax.sharding.PartitionSpec())
    one = _One(strat, gp, pop, rep)
    if points is None:
        init, ask, fired = one.init, one.ask, one.fired
        tell = one.tell if eng.traced else (lambda st, x, f, _live: one.told(st, x, f))
    elif eng.traced:
        init, ask, tell, fired = _vmapped(one, pop, len(points), rep)
    else:
        init, ask, tell, fired = _looped(one, len(points))
    evaluate_tell = _evaluate_tell(eng, eng.scorer(prob, points), tell, rep)

    def first(key, base, live=None):
        st = init(key)
        return evaluate_tell(st, st.pop, base, live)

    def step(key, st, base, live=None):
        return evaluate_tell(st, ask(key, st), base, live)

    return Kernel(prob, strat, gp, eng, first, step, fired, points)


class _One:
    """One search's strategy steps, jitted (`tell`: the tell unjitted, for a compiled step that holds
    the evaluation too)."""

    def __init__(self, strat: strategies.Strategy, gp, pop: int, rep):
        self.strat, self.gp = strat, gp
        self.init = jax.jit(lambda key: strat.init(key, gp, pop), out_shardings=rep)
        self.ask = jax.jit(lambda key, st: strat.ask(key, st, gp), out_shardings=rep)
        self.fired = jax.jit(lambda st: strat.stops(st, gp))
        self.told = jax.jit(lambda st, x, f: strat.tell(st, x, f, gp), out_shardings=rep)

    def tell(self, st, x, f, _live=None):
        return self.strat.tell(st, x, f, self.gp)


def _row(tree, r: int):
    return jax.tree_util.tree_map(lambda a: a[r], tree)


def _stack(trees: list):
    return jax.tree_util.tree_map(lambda *a: jnp.stack(a), *trees)


def _broadcast(st, n: int):
    return jax.tree_util.tree_map(lambda a: jnp.broadcast_to(a, (n,) + a.shape), st)


def _vmapped(one: _One, pop: int, n: int, rep) -> tuple:
    """A group's steps on MJX: the strategy vmapped over the points inside the compiled step (the
    tell beside the group's one evaluation), a point not live keeping its state."""
    s, gp = one.strat, one.gp

    def tell(st, x, f, live):
        new = jax.vmap(s.tell, in_axes=(0, 0, 0, None))(st, x, f, gp)
        keep = lambda a, b: jnp.where(live.reshape((-1,) + (1,) * (a.ndim - 1)), a, b)  # noqa: E731
        return jax.tree_util.tree_map(keep, new, st)

    init = jax.jit(lambda key: _broadcast(s.init(key, gp, pop), n), out_shardings=rep)
    ask = jax.jit(lambda key, st: jax.vmap(s.ask, in_axes=(None, 0, None))(key, st, gp), out_shardings=rep)
    return init, ask, tell, jax.jit(lambda st: jax.vmap(s.stops, in_axes=(0, None))(st, gp))


def _looped(one: _One, n: int) -> tuple:
    """A group's steps on the C engine: each point stepped by one search's own jitted functions in
    turn (the same arithmetic as that search alone), a point not live keeping its state."""

    def tell(st, x, f, live):
        return _stack([one.told(_row(st, r), x[r], f[r]) if live[r] else _row(st, r) for r in range(n)])

    def ask(key, st):
        return jnp.stack([one.ask(key, _row(st, r)) for r in range(n)])

    def fired(st):
        return jnp.stack([one.fired(_row(st, r)) for r in range(n)])

    return (lambda key: _broadcast(one.init(key), n)), ask, tell, fired


def _evaluate_tell(eng: engines.Engine, scorer: Callable, tell: Callable, rep) -> Callable:
    """(state, x, base, live) -> (state, f, pen, gx): on MJX the evaluation and the tell in one
    compiled function (the simulation compiles once); on the C engine the host's evaluation
    between the strategy's jitted steps (`base` not read: the model is built)."""
    if eng.traced:

        def evaluate_tell(st, x, base, live):
            f, pen, gx = scorer(x, base)
            return tell(st, x, f, live), f, pen, gx

        return jax.jit(evaluate_tell, out_shardings=rep)

    def host(st, x, _base, live):
        f, pen, gx = scorer(np.asarray(x), None if live is None else np.asarray(live))
        # numpy, not a device array: in a run over several processes it is the same on every
        # process, a replicated input of the global `tell`
        return tell(st, x, np.asarray(f, x.dtype), live), f, pen, gx

    return host
