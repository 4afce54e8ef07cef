"""Every registered strategy through the same cases: a sphere's optimum found, members inside the
bounds, NaN fitness never the best, the same key the same search, and a state whose fields have
the shapes the strategy says (`Strategy.shapes`)."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.search import strategies

N, POP, GENS = 4, 32, 60
LO, HI = np.zeros(N), np.ones(N)
TARGET = np.array([0.3, 0.7, 0.5, 0.2])


def _opt(name: str) -> config.Optimiser:
    return config.Optimiser(strategy=name, population=POP, generations=GENS, restart_instances=4)


def _search(name: str, fitness, seed: int = 0):
    strat = strategies.get(name)
    opt = _opt(name)
    gp = strat.make_params(opt, LO, HI)
    key = jax.random.PRNGKey(seed)
    state = strat.init(key, gp, POP)
    state = strat.tell(state, state.pop, fitness(state.pop), gp)
    for g in range(1, GENS):
        x = strat.ask(jax.random.fold_in(key, g), state, gp)
        assert bool(jnp.all((x >= LO - 1e-6) & (x <= HI + 1e-6))), f"{name}: a member outside the bounds"
        state = strat.tell(state, x, fitness(x), gp)
    return strat, opt, state


def _sphere(x):
    return -jnp.sum((x - TARGET) ** 2, axis=1)


@pytest.mark.parametrize("name", sorted(strategies.STRATEGIES))
def test_every_strategy_finds_a_spheres_optimum_inside_the_bounds(name):
    _, _, state = _search(name, _sphere)
    assert float(state.best_f) > -1e-3 and np.allclose(np.asarray(state.best_x), TARGET, atol=0.05)


@pytest.mark.parametrize("name", sorted(strategies.STRATEGIES))
def test_every_strategy_never_keeps_a_nan_as_its_best(name):
    def half_nan(x):
        f = _sphere(x)
        return jnp.where(jnp.arange(x.shape[0]) % 2 == 0, jnp.nan, f)

    _, _, state = _search(name, half_nan)
    assert np.isfinite(float(state.best_f)) and np.all(np.isfinite(np.asarray(state.best_x)))


@pytest.mark.parametrize("name", sorted(strategies.STRATEGIES))
def test_every_strategy_is_a_pure_function_of_its_key(name):
    _, _, a = _search(name, _sphere, seed=3)
    _, _, b = _search(name, _sphere, seed=3)
    assert all(
        np.array_equal(np.asarray(x), np.asarray(y)) for x, y in zip(jax.tree.leaves(a), jax.tree.leaves(b))
    )


@pytest.mark.parametrize("name", sorted(strategies.STRATEGIES))
def test_every_strategys_state_has_the_shapes_it_declares(name):
    strat, opt, state = _search(name, _sphere)
    shapes = strat.shapes(opt, N)
    assert {k: tuple(getattr(state, k).shape) for k in shapes} == shapes
