"""The CPU lowering (lowering.py) computes what the plain primitives compute."""

import itertools

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from jax import lax
from mujoco import mjx

from swing_mjx.physics import lowering
from swing_mjx.search import problem

RNG = np.random.default_rng(0)


def _spd(batch: int, n: int) -> np.ndarray:
    a = RNG.normal(size=(batch, n, n))
    return a @ np.swapaxes(a, -1, -2) + n * np.eye(n)


def test_cholesky_matches_lapack():
    a = jnp.asarray(_spd(6, 10), jnp.float32)
    ref = jnp.linalg.cholesky(a)
    got = lowering._cholesky(a)
    np.testing.assert_allclose(got, ref, rtol=2e-5, atol=2e-5)
    assert np.all(np.triu(np.asarray(got), 1) == 0)


@pytest.mark.parametrize("left, lower, trans, unit", list(itertools.product([True, False], repeat=4)))
def test_triangular_solve_every_variant(left, lower, trans, unit):
    low = np.linalg.cholesky(_spd(3, 10))
    a = jnp.asarray(low if lower else np.swapaxes(low, -1, -2), jnp.float32)
    b = jnp.asarray(RNG.normal(size=(3, 10, 4) if left else (3, 4, 10)), jnp.float32)
    kw = dict(left_side=left, lower=lower, transpose_a=trans, conjugate_a=False, unit_diagonal=unit)
    ref = lax.linalg.triangular_solve(a, b, **kw)
    np.testing.assert_allclose(lowering._triangular_solve(a, b, **kw), ref, rtol=1e-4, atol=1e-4)


@pytest.mark.parametrize(
    "ls, rs, dims",
    [
        ((5, 3, 4), (5, 4, 6), (((2,), (1,)), ((0,), (0,)))),  # batched matmul
        ((7, 3), (3,), (((1,), (0,)), ((), ()))),  # matrix-vector
        ((2, 4, 3), (3, 2, 5), (((2,), (0,)), ((), ()))),  # free dims on both sides
        ((6, 2, 3), (3, 6, 2), (((1, 2), (2, 0)), ((0,), (1,)))),  # two contracted, permuted batch
    ],
)
def test_dot_general_as_multiply_and_sum(ls, rs, dims):
    x = jnp.asarray(RNG.normal(size=ls), jnp.float32)
    y = jnp.asarray(RNG.normal(size=rs), jnp.float32)
    ref = lax.dot_general(x, y, dims)
    np.testing.assert_allclose(lowering._dot_general(x, y, dimension_numbers=dims), ref, rtol=1e-5, atol=1e-5)


def test_rewrite_reaches_into_jit_scan_and_while_bodies():
    a = jnp.asarray(_spd(4, 10), jnp.float32)
    b = jnp.asarray(RNG.normal(size=(4, 10)), jnp.float32)

    def f(a, b):
        def body(x, _):
            c, _ = jax.scipy.linalg.cho_factor(a)
            solve = jax.jit(lambda c, x: jax.scipy.linalg.cho_solve((c, False), x))
            return solve(c, x) + jnp.einsum("pij,pj->pi", a, x) * 1e-3, None

        x = jax.lax.scan(body, b, None, length=3)[0]
        return jax.lax.while_loop(lambda s: s[1] < 2, lambda s: (body(s[0], None)[0], s[1] + 1), (x, 0))[0]

    jaxpr = jax.make_jaxpr(lowering.rewrite(f))(a, b)
    names = str(jaxpr)
    assert "cholesky" not in names and "triangular_solve" not in names and "dot_general" not in names
    np.testing.assert_allclose(jax.jit(lowering.rewrite(f))(a, b), jax.jit(f)(a, b), rtol=1e-4, atol=1e-5)


def test_rewritten_batched_step_of_the_model_equals_the_plain_one(su):
    """The batched `mjx.step` of the generated model, 100 steps from the top, P = 4."""
    mx = su.mx
    d = mjx.make_data(mx).replace(qpos=jnp.asarray(su.built.qpos_init), qvel=jnp.asarray(su.built.qvel_init))
    d = jax.tree_util.tree_map(lambda x: jnp.broadcast_to(x, (4,) + x.shape), d)
    ctrl = jnp.asarray(RNG.uniform(0, 50, size=(4, 4)), jnp.float32)

    def run_steps(d):
        def body(d, _):
            return jax.vmap(lambda dd, c: mjx.step(mx, dd.replace(ctrl=c)))(d, ctrl), None

        return jax.lax.scan(body, d, None, length=100)[0]

    plain = jax.jit(run_steps)(d)
    low = jax.jit(lowering.rewrite(run_steps))(d)
    assert not np.allclose(plain.qpos, d.qpos)
    np.testing.assert_allclose(low.qpos, plain.qpos, rtol=0, atol=2e-5)
    np.testing.assert_allclose(low.qvel, plain.qvel, rtol=1e-4, atol=1e-3)


@pytest.mark.slow
def test_rewritten_evaluation_equals_the_plain_one():
    from swing_mjx import config

    cfg = config.load("configs/paper.toml", ["sim.horizon=0.3"])
    prob = problem.make_problem(cfg)
    x = prob.lo + jax.random.uniform(jax.random.PRNGKey(0), (8, 8)) * (prob.hi - prob.lo)

    def f(x):
        return problem.evaluate(prob, x, prob.default_params)

    a, b = jax.jit(f)(x), jax.jit(lowering.rewrite(f))(x)
    for u, v in zip(a, b):
        np.testing.assert_allclose(v, u, rtol=1e-4, atol=1e-3)
