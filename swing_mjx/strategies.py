"""The search strategies a run can use, by name (`optimiser.strategy`).

MacKenzie & Sprigings (2009) used "an evolutionary algorithm approach, as generally expressed in
theory by Michalewicz": `ga` (optimiser.py), the default, for replication. `cmaes` (cmaes.py) is
an alternative on the same interface, measured against it in docs/strategies.md. Every strategy is
`init(key, params, pop) -> state`, `ask(key, state, params) -> x`, `tell(state, x, f, params) ->
state`, with a state holding at least the last generation (`pop`, `fit`), the best member seen
(`best_x`, `best_f`) and the generations told (`gen`), so the run loop, its history and its
checkpoints (run.py) read every strategy the same way.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import jax.numpy as jnp

from . import cmaes, config, optimiser


@dataclass(frozen=True)
class Strategy:
    name: str
    describe: str
    make_params: Callable[[config.Optimiser, Any, Any], Any]  # (opt, lo, hi) -> params pytree
    init: Callable
    ask: Callable
    tell: Callable  # (state, x, f, params) -> state
    state_type: type
    shapes: Callable[[int, int], dict[str, tuple]]  # (pop, n) -> every state field's shape


def _ga_params(opt: config.Optimiser, lo, hi) -> optimiser.GAParams:
    return optimiser.GAParams(
        lo=jnp.asarray(lo),
        hi=jnp.asarray(hi),
        crossover_rate=jnp.asarray(opt.crossover_rate),
        mutation_rate=jnp.asarray(opt.mutation_rate),
        mutation_decay=jnp.asarray(opt.mutation_decay),
        generations=jnp.asarray(float(opt.generations)),
        elite=int(opt.elite),
        tournament=int(opt.tournament),
    )


def _common(p: int, n: int) -> dict[str, tuple]:
    return {"pop": (p, n), "fit": (p,), "best_x": (n,), "best_f": (), "gen": ()}


STRATEGIES = {
    s.name: s
    for s in (
        Strategy(
            "ga",
            "the paper's real-coded GA (Michalewicz): elitism, tournaments, blend crossover, "
            "non-uniform mutation",
            _ga_params,
            optimiser.init,
            optimiser.ask,
            lambda st, x, f, _p: optimiser.tell(st, x, f),
            optimiser.GAState,
            _common,
        ),
        Strategy(
            "cmaes",
            "CMA-ES (Hansen's tutorial defaults) in the unit box of the bounds",
            lambda opt, lo, hi: cmaes.params(lo, hi, opt.cma_sigma0, int(opt.population)),
            cmaes.init,
            cmaes.ask,
            cmaes.tell,
            cmaes.CMAState,
            lambda p, n: (
                _common(p, n) | {"mean": (n,), "sigma": (), "cov": (n, n), "p_sigma": (n,), "p_c": (n,)}
            ),
        ),
    )
}


def get(name: str) -> Strategy:
    if name not in STRATEGIES:
        raise config.ConfigError(f"optimiser.strategy: '{name}' is not one of {', '.join(STRATEGIES)}")
    return STRATEGIES[name]
