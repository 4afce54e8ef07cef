"""The search strategies a run can use, by name (`optimiser.strategy`).

MacKenzie & Sprigings (2009) used "an evolutionary algorithm approach, as generally expressed in
theory by Michalewicz": `ga` (ga.py), for replication. `cmaes` (cmaes.py) is
one CMA-ES; `restarts` (restarts.py) is CMA-ES restarted side by side, measured against both in
experiments/2026-12-17_strategies/README.md. Every strategy is `init(key, params, pop) ->
state`, `ask(key, state, params) -> x`, `tell(state, x, f, params) -> state`, with a state holding
at least the last generation (`pop`, `fit`), the best member seen (`best_x`, `best_f`) and the
generations told (`gen`), so the run loop, its history and its checkpoints (run.py) read every
strategy the same way. `stops(state, params)` is a bool per name of `tests`: the strategy's own
convergence tests, read by the run loop after every generation (the first that holds ends the run).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .. import config
from . import cmaes, ga, restarts


@dataclass(frozen=True)
class Strategy:
    name: str
    describe: str
    make_params: Callable[[config.Optimiser, Any, Any], Any]  # (opt, lo, hi) -> params pytree
    init: Callable
    ask: Callable
    tell: Callable  # (state, x, f, params) -> state
    state_type: type
    tests: tuple[str, ...]  # the names of `stops`'s tests
    stops: Callable  # (state, params) -> bool (len(tests),)

    def abstract_state(self, opt: config.Optimiser, n: int):
        """A fresh state's fields (shapes and dtypes) for `opt`'s population of `n` variables, read
        off the strategy's own `init` (traced, not run)."""
        gp = self.make_params(opt, np.zeros(n), np.ones(n))
        return jax.eval_shape(lambda key: self.init(key, gp, int(opt.population)), jax.random.PRNGKey(0))

    def shapes(self, opt: config.Optimiser, n: int) -> dict[str, tuple]:
        """Every state field's shape for `opt`'s population of `n` variables."""
        state = self.abstract_state(opt, n)
        return {f.name: tuple(getattr(state, f.name).shape) for f in dataclasses.fields(state)}


def _ga_params(opt: config.Optimiser, lo, hi) -> ga.GAParams:
    return ga.GAParams(
        lo=jnp.asarray(lo),
        hi=jnp.asarray(hi),
        crossover_rate=jnp.asarray(opt.crossover_rate),
        mutation_rate=jnp.asarray(opt.mutation_rate),
        mutation_decay=jnp.asarray(opt.mutation_decay),
        generations=jnp.asarray(float(opt.generations)),
        spread_tol=jnp.asarray(opt.ga_spread_tol),
        elite=int(opt.elite),
        tournament=int(opt.tournament),
    )


def _cma_params(opt: config.Optimiser, lo, hi) -> cmaes.CMAParams:
    return cmaes.params(lo, hi, opt.cma_sigma0, int(opt.population), opt.cma_tol_x, opt.cma_tol_fun)


def _restart_params(opt: config.Optimiser, lo, hi) -> restarts.RestartParams:
    return restarts.params(
        lo,
        hi,
        opt.cma_sigma0,
        int(opt.population),
        int(opt.restart_instances),
        int(opt.restart_agree),
        opt.restart_agree_tol,
        opt.cma_tol_x,
        opt.cma_tol_fun,
        opt.restart_near_best_sigma,
        int(opt.restart_stood),
        int(opt.restart_patience),
    )


STRATEGIES = {
    s.name: s
    for s in (
        Strategy(
            "ga",
            "the paper's real-coded GA (Michalewicz): elitism, tournaments, blend crossover, "
            "non-uniform mutation",
            _ga_params,
            ga.init,
            ga.ask,
            lambda st, x, f, _p: ga.tell(st, x, f),
            ga.GAState,
            ga.STOP_TESTS,
            ga.stops,
        ),
        Strategy(
            "cmaes",
            "CMA-ES (Hansen's tutorial defaults) in the unit box of the bounds, stopped by Hansen's tests",
            _cma_params,
            cmaes.init,
            cmaes.ask,
            cmaes.tell,
            cmaes.CMAState,
            cmaes.STOP_TESTS,
            cmaes.stops,
        ),
        Strategy(
            "restarts",
            "CMA-ES restarted side by side: optimiser.restart_instances searches in one population, "
            "each restarting on Hansen's tests, stopped when optimiser.restart_agree of them agree or the best "
            "has stood through optimiser.restart_stood fresh searches",
            _restart_params,
            restarts.init,
            restarts.ask,
            restarts.tell,
            restarts.RestartState,
            restarts.STOP_TESTS,
            restarts.stops,
        ),
    )
}


def get(name: str) -> Strategy:
    if name not in STRATEGIES:
        raise config.ConfigError(f"optimiser.strategy: '{name}' is not one of {', '.join(STRATEGIES)}")
    return STRATEGIES[name]
