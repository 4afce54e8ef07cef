"""A CPU lowering of the batched simulation: three primitives rewritten so XLA vectorises them
across the population.

XLA's CPU backend runs a batched Cholesky factorisation and a batched triangular solve as one small
LAPACK call per member, and batched tiny matrix products poorly; elementwise code, by contrast,
fuses and vectorises across the population. `rewrite(f)` traces `f` to a jaxpr and evaluates it
with, for every equation (also inside `pjit`, `scan` and `while_loop` bodies):

* `dot_general` whose contraction is at most `MAX_CONTRACTION` long -> a broadcast multiply and a
  sum over the contracted axis;
* `cholesky` (the two 10 x 10 factorisations of each Euler step, `mjx.smooth.factor_m` and the
  implicit-damping solve) -> the column-by-column algorithm, unrolled;
* `triangular_solve` -> forward or back substitution, unrolled.

The rewritten function computes the same numbers up to float rounding (tests/physics/test_lowering.py).
It is meant for the forward evaluation (the GA's); `run.py` applies it on CPU only
(`lowering_enabled`). Gradients flow through the rewritten primitives too, but the gradient polish
uses the plain function.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import partial

import jax
import jax.extend.core as jex
import jax.numpy as jnp

MAX_CONTRACTION = 64


def _dot_general(lhs, rhs, *, dimension_numbers, preferred_element_type=None, **_):
    (lc, rc), (lb, rb) = dimension_numbers
    lf = [i for i in range(lhs.ndim) if i not in lc and i not in lb]
    rf = [i for i in range(rhs.ndim) if i not in rc and i not in rb]
    batch = [lhs.shape[i] for i in lb]
    lfs, rfs = [lhs.shape[i] for i in lf], [rhs.shape[i] for i in rf]
    k = math.prod([lhs.shape[i] for i in lc])
    a = lhs.transpose(list(lb) + lf + list(lc)).reshape(batch + [math.prod(lfs), k])
    b = rhs.transpose(list(rb) + rf + list(rc)).reshape(batch + [math.prod(rfs), k])
    out = jnp.sum(a[..., :, None, :] * b[..., None, :, :], axis=-1)
    out = out.reshape(batch + lfs + rfs)
    return out.astype(preferred_element_type) if preferred_element_type is not None else out


def _cholesky(a, **_):
    """Lower Cholesky factor of the lower triangle of `a` (..., n, n), zeros above."""
    n = a.shape[-1]
    low = [[None] * n for _ in range(n)]
    for j in range(n):
        s = a[..., j, j]
        for k in range(j):
            s = s - low[j][k] * low[j][k]
        d = jnp.sqrt(s)
        low[j][j] = d
        for i in range(j + 1, n):
            s = a[..., i, j]
            for k in range(j):
                s = s - low[i][k] * low[j][k]
            low[i][j] = s / d
    zero = jnp.zeros_like(a[..., 0, 0])
    rows = [jnp.stack([low[i][j] if j <= i else zero for j in range(n)], axis=-1) for i in range(n)]
    return jnp.stack(rows, axis=-2)


def _triangular_solve(a, b, *, left_side, lower, transpose_a, conjugate_a, unit_diagonal, **_):
    """Solve op(a) x = b (left_side) or x op(a) = b, by substitution (real matrices)."""
    if not left_side:  # x op(a) = b  <=>  op(a)^T x^T = b^T
        x = _triangular_solve(
            a,
            jnp.swapaxes(b, -1, -2),
            left_side=True,
            lower=lower,
            transpose_a=not transpose_a,
            conjugate_a=conjugate_a,
            unit_diagonal=unit_diagonal,
        )
        return jnp.swapaxes(x, -1, -2)
    m = jnp.swapaxes(a, -1, -2) if transpose_a else a
    forward = lower != transpose_a
    n = m.shape[-1]
    x = [None] * n
    order = range(n) if forward else range(n - 1, -1, -1)
    for i in order:
        s = b[..., i, :]
        for k in range(i) if forward else range(i + 1, n):
            s = s - m[..., i, k, None] * x[k]
        x[i] = s if unit_diagonal else s / m[..., i, i, None]
    return jnp.stack(x, axis=-2)


def _small_dot(eqn: jex.JaxprEqn) -> bool:
    (lc, _), _ = eqn.params["dimension_numbers"]
    shape = eqn.invars[0].aval.shape
    return math.prod([shape[i] for i in lc]) <= MAX_CONTRACTION


def _eval(jaxpr: jex.Jaxpr, consts, *args):
    env: dict = {}

    def read(v):
        return v.val if isinstance(v, jex.Literal) else env[v]

    for v, x in zip(jaxpr.constvars, consts):
        env[v] = x
    for v, x in zip(jaxpr.invars, args):
        env[v] = x
    for eqn in jaxpr.eqns:
        outs = _apply(eqn, [read(v) for v in eqn.invars])
        if not eqn.primitive.multiple_results:
            outs = [outs]
        for v, x in zip(eqn.outvars, outs):
            env[v] = x
    return [read(v) for v in jaxpr.outvars]


def _closed(cj: jex.ClosedJaxpr) -> Callable:
    return partial(_eval, cj.jaxpr, cj.consts)


def _apply(eqn: jex.JaxprEqn, ins: list):
    name, params = eqn.primitive.name, eqn.params
    if name == "dot_general" and _small_dot(eqn):
        return _dot_general(*ins, **params)
    if name == "cholesky":
        return _cholesky(*ins)
    if name == "triangular_solve":
        return _triangular_solve(*ins, **params)
    if name == "pjit":
        return _closed(params["jaxpr"])(*ins)
    if name in ("scan", "while"):  # loops: rewrite their bodies (and the while's condition)
        new = {k: _rewritten(v) for k, v in params.items() if isinstance(v, jex.ClosedJaxpr)}
        return eqn.primitive.bind(*ins, **{**params, **new})
    return eqn.primitive.bind(*ins, **params)


def _rewritten(cj: jex.ClosedJaxpr) -> jex.ClosedJaxpr:
    return jax.make_jaxpr(_closed(cj))(*(v.aval for v in cj.jaxpr.invars))


def rewrite(f: Callable) -> Callable:
    """`f` with its small dots, Cholesky factorisations and triangular solves rewritten; the same
    signature (pytrees in and out)."""

    def g(*args):
        closed, shape = jax.make_jaxpr(f, return_shape=True)(*args)
        outs = _eval(closed.jaxpr, closed.consts, *jax.tree_util.tree_leaves(args))
        return jax.tree_util.tree_unflatten(jax.tree_util.tree_structure(shape), outs)

    return g


def lowering_enabled() -> bool:
    """On by default on CPU, where it helps; off on accelerators (XLA's own kernels are better)."""
    return jax.default_backend() == "cpu"
