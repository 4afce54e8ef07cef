"""The engine a search evaluates its populations on, by name (`optimiser.engine`).

`mjx` is the package's own: one MJX model `vmap`ped over the population, sharded
over the host's devices, the whole evaluation and the strategy's `tell` in one compiled function
(kernel.py). `native` steps the same population on MuJoCo's C engine, every member by one
`mujoco.rollout` call over all cores (the default), the muscle law in numpy between steps, and scores it with the
same measures, summary and objective (native_search.py; the fitness agrees with MJX's to about
0.002 m/s, float64 against float32: tests/search/test_native_search.py).

Neither is in MacKenzie & Sprigings (2009), whose model was Autolev's equations; the choice is
one of speed only. On this project's 2-core CPU (docs/performance.md) the C engine ran CMA-ES's
64 members 1.3-1.6x faster than MJX, and `make run`'s GA at 512 members 1.08x slower (MJX
compiles once, then steps a generation faster); at the search's RK4 step MJX compiles for a minute or
more (55 s for `make run`'s evaluation), where the C engine compiles nothing. On an accelerator MJX
is the one that scales. Both run over several processes (distributed.py): MJX shards the
population over every process's devices, the C engine gives each process a block of the members
and gathers their fitness with JAX's collectives.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from .. import config
from . import native_search, problem


@dataclass(frozen=True)
class Engine:
    name: str
    describe: str
    traced: bool  # its evaluation runs inside the compiled step (MJX), or on the host between (C)
    # (prob, points) -> the population's scorer: traced, (x, base) -> (f, pen, gx); on the host,
    # (x, live) -> (f, pen, gx), `live` the group's mask of points still searching (None: one search)
    scorer: Callable


def _mjx(prob: problem.Problem, points) -> Callable:
    opt = prob.cfg.optimiser
    if points is None:
        return problem.batch_evaluate(prob, int(opt.population), opt.devices)
    return problem.group_evaluate(prob, len(points), int(opt.population), opt.devices)


def _native(prob: problem.Problem, points) -> Callable:
    if points is None:
        return lambda x, _live: native_search.evaluate(prob, x)
    if len(points.problems) != len(points):
        raise ValueError(
            f"a group on the C engine needs each point's problem: {len(points.problems)} for {len(points)}"
        )
    return lambda x, live: native_search.evaluate_points(points.problems, x, live)


ENGINES = {
    e.name: e
    for e in (
        Engine("mjx", "MJX, vmapped over the population and sharded over the host's devices", True, _mjx),
        Engine("native", "MuJoCo's C engine, the population by mujoco.rollout on all cores", False, _native),
    )
}


def get(name: str) -> Engine:
    """The engine named `name`; a one-line ConfigError for an unknown one."""
    if name not in ENGINES:
        raise config.ConfigError(f"optimiser.engine: '{name}' is not one of {', '.join(ENGINES)}")
    return ENGINES[name]
