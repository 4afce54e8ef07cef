"""The GA on functions with known optima, determinism, and NaN handling."""

import jax
import jax.numpy as jnp
import numpy as np

from swing_mjx.search import ga


def params(n, gens, lo=-5.0, hi=5.0):
    return ga.GAParams(
        lo=jnp.full(n, lo),
        hi=jnp.full(n, hi),
        crossover_rate=jnp.asarray(0.9),
        mutation_rate=jnp.asarray(0.2),
        mutation_decay=jnp.asarray(2.0),
        generations=jnp.asarray(float(gens)),
        elite=2,
        tournament=3,
    )


def run(f, p, pop, gens, seed=0):
    key = jax.random.PRNGKey(seed)
    s = ga.init(key, p, pop)
    s = ga.tell(s, s.pop, f(s.pop))

    @jax.jit
    def step(k, s):
        x = ga.ask(k, s, p)
        return ga.tell(s, x, f(x))

    for g in range(gens):
        s = step(jax.random.fold_in(key, g), s)
    return s


OPT = jnp.array([1.0, -2.0, 3.0, 0.5])


def sphere(x):
    return -jnp.sum((x - OPT) ** 2, axis=1)


def test_finds_sphere_optimum():
    s = run(sphere, params(4, 80), 64, 80)
    assert np.allclose(s.best_x, OPT, atol=1e-2)
    assert float(s.best_f) > -1e-3


def test_finds_rastrigin_global_optimum():
    def rastrigin(x):
        return -(10 * x.shape[1] + jnp.sum(x**2 - 10 * jnp.cos(2 * jnp.pi * x), axis=1))

    s = run(rastrigin, params(3, 150), 128, 150)
    assert np.allclose(s.best_x, 0.0, atol=0.05)


def test_bounds_respected_and_optimum_on_the_bound():
    s = run(lambda x: jnp.sum(x, axis=1), params(3, 60, 0.0, 1.0), 32, 60)
    assert np.all(np.asarray(s.pop) >= 0) and np.all(np.asarray(s.pop) <= 1)
    assert np.allclose(s.best_x, 1.0, atol=1e-3)


def test_same_seed_same_result_other_seed_differs():
    a = run(sphere, params(4, 20), 32, 20, seed=3)
    b = run(sphere, params(4, 20), 32, 20, seed=3)
    c = run(sphere, params(4, 20), 32, 20, seed=4)
    assert np.array_equal(a.pop, b.pop) and float(a.best_f) == float(b.best_f)
    assert not np.array_equal(a.pop, c.pop)


def test_nan_members_never_become_best():
    def poisoned(x):
        f = sphere(x)
        return jnp.where(x[:, 0] > 2.0, jnp.nan, f)

    s = run(poisoned, params(4, 30), 32, 30)
    assert np.isfinite(float(s.best_f)) and float(s.best_x[0]) <= 2.0


def test_best_never_decreases():
    p = params(4, 15)
    key = jax.random.PRNGKey(1)
    s = ga.init(key, p, 16)
    s = ga.tell(s, s.pop, sphere(s.pop))
    last = float(s.best_f)
    for g in range(15):
        x = ga.ask(jax.random.fold_in(key, g), s, p)
        s = ga.tell(s, x, sphere(x))
        assert float(s.best_f) >= last
        last = float(s.best_f)
