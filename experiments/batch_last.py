"""An engine lever tried for issue 21 and not kept: `vmap` with the population as the minor (last)
axis. Measured slower than the CPU lowering (README "Performance", "The population on the minor
axis"), so the package does not use it; this script keeps the experiment and its measurement.
Usage: python experiments/batch_last.py [STEPS] [P ...]   (default 100 steps, P = 256 1024)

`jax.vmap` puts the population on the leading axis of every array. XLA's CPU backend vectorises a
loop over an array's minor axis, so under `vmap` the SIMD lanes run over the model's own small
dimensions (3 for a point, 4 for a quaternion, 10 for the joints): mostly scalar code. `vmap(f)`
here evaluates `f`'s jaxpr for one member with every batched value carrying the population as its
*last* axis instead, so that each elementwise operation of the model becomes one loop of length P
over contiguous memory.

Every primitive gets a batch-last rule:

* elementwise primitives broadcast their unbatched operands and apply as they are;
* shape primitives (reshape, broadcast, transpose, slice, squeeze, concatenate, pad, reductions,
  cumulative sums, sort, gathers and scatters with shared indices, dynamic slices at shared starts)
  keep their parameters with the population's axis appended;
* `dot_general` becomes a broadcast multiply and a sum over the contraction, `cholesky` the
  column-by-column algorithm unrolled, `triangular_solve` unrolled substitution (elementwise, so
  vectorised over the population; the model's matrices are 10 x 10);
* calls (`pjit`, custom derivatives) are inlined; `scan`, `while_loop` and `cond` are rebuilt with
  their bodies evaluated by the same rules. A `while_loop` whose condition differs between members
  runs until every member's is false, each member's carry frozen once its own is (`vmap`'s rule);
* anything else falls back to `jax.vmap` of the primitive on the last axis (correct, with
  transposes around it).

A value that depends on no member's input stays unbatched: the model's constants, and everything
computed from them alone, are computed once for the whole population, not once per member.
The result equals `jax.vmap(f)` to float rounding (checked by `main` on the model's steps).
"""

from __future__ import annotations

import contextlib
import sys
import time
from collections.abc import Callable, Sequence

import jax
import jax.extend.core as jex
import jax.numpy as jnp
import numpy as np
from jax import lax

ELEMENTWISE = frozenset(
    "abs acos acosh add add_any and asin asinh atan atan2 atanh cbrt ceil clamp convert_element_type "
    "copy copy_p cos cosh digamma div eq erf erf_inv erfc exp exp2 expm1 floor ge gt imag integer_pow "
    "is_finite le lgamma log log1p logistic lt max min mul ne neg nextafter not or pow "
    "reduce_precision real rem round rsqrt select_n shift_left shift_right_arithmetic "
    "shift_right_logical sign sin sinh sqrt square sub tan tanh xor".split()
)
SAME_PARAMS = frozenset(
    "reduce_sum reduce_max reduce_min reduce_prod reduce_and reduce_or argmax argmin cumsum cumprod "
    "cummax cummin cumlogsumexp squeeze rev split".split()
)
CALLS = {
    "pjit": "jaxpr",
    "closed_call": "call_jaxpr",
    "custom_jvp_call": "call_jaxpr",
    "custom_vjp_call": "call_jaxpr",
    "custom_vjp_call_jaxpr": "fun_jaxpr",
}


def _bcast(x, shape: tuple, batch: int):
    """An unbatched value as a batched one of unbatched shape `shape`."""
    x = jnp.asarray(x)
    lead = len(shape) - x.ndim
    return lax.broadcast_in_dim(x, (*shape, batch), tuple(range(lead, len(shape))))


def _full(ins, flags, batch: int) -> list:
    """Every operand batched, at the operands' broadcast unbatched shape (scalars and size-1 axes
    broadcast, as some elementwise equations allow)."""
    shapes = [x.shape[:-1] if f else jnp.shape(x) for x, f in zip(ins, flags)]
    shape = tuple(np.broadcast_shapes(*shapes))
    out = []
    for x, f, s in zip(ins, flags, shapes):
        if f and s == shape:
            out.append(x)
        elif f:
            dims = tuple(range(len(shape) - len(s), len(shape) + 1))
            out.append(lax.broadcast_in_dim(x, (*shape, batch), dims))
        else:
            out.append(_bcast(x, shape, batch))
    return out


def _dot_general(lhs, rhs, lf_, rf_, batch, *, dimension_numbers, preferred_element_type=None, **_):
    (lc, rc), (lb, rb) = dimension_numbers
    lhs = lhs if lf_ else jnp.asarray(lhs)[..., None]
    rhs = rhs if rf_ else jnp.asarray(rhs)[..., None]
    nl, nr = lhs.ndim - 1, rhs.ndim - 1
    lf = [i for i in range(nl) if i not in lc and i not in lb]
    rf = [i for i in range(nr) if i not in rc and i not in rb]
    bs = [lhs.shape[i] for i in lb]
    lfs, rfs = [lhs.shape[i] for i in lf], [rhs.shape[i] for i in rf]
    k = int(np.prod([lhs.shape[i] for i in lc]))
    a = lhs.transpose([*lb, *lf, *lc, nl]).reshape(*bs, int(np.prod(lfs)), k, lhs.shape[-1])
    b = rhs.transpose([*rb, *rf, *rc, nr]).reshape(*bs, int(np.prod(rfs)), k, rhs.shape[-1])
    out = jnp.sum(a[..., :, None, :, :] * b[..., None, :, :, :], axis=-2)
    out = jnp.broadcast_to(out, (*out.shape[:-1], batch)).reshape(*bs, *lfs, *rfs, batch)
    return out.astype(preferred_element_type) if preferred_element_type is not None else out


def _cholesky(a):
    """Lower Cholesky factor of the lower triangle of `a` (..., n, n, P), zeros above."""
    n = a.shape[-2]
    low = [[None] * n for _ in range(n)]
    for j in range(n):
        s = a[..., j, j, :]
        for k in range(j):
            s = s - low[j][k] * low[j][k]
        d = jnp.sqrt(s)
        low[j][j] = d
        for i in range(j + 1, n):
            s = a[..., i, j, :]
            for k in range(j):
                s = s - low[i][k] * low[j][k]
            low[i][j] = s / d
    zero = jnp.zeros_like(a[..., 0, 0, :])
    rows = [jnp.stack([low[i][j] if j <= i else zero for j in range(n)], axis=-2) for i in range(n)]
    return jnp.stack(rows, axis=-3)


def _triangular_solve(a, b, *, left_side, lower, transpose_a, unit_diagonal, **_):
    """Solve op(a) x = b (left_side) or x op(a) = b by substitution; a (..., n, n, P), b (..., n, m, P)
    (left) or (..., m, n, P), both batched (real matrices)."""
    if not left_side:  # x op(a) = b  <=>  op(a)^T x^T = b^T
        bt = jnp.swapaxes(b, -2, -3)
        x = _triangular_solve(
            a, bt, left_side=True, lower=lower, transpose_a=not transpose_a, unit_diagonal=unit_diagonal
        )
        return jnp.swapaxes(x, -2, -3)
    m = jnp.swapaxes(a, -2, -3) if transpose_a else a
    forward = lower != transpose_a
    n = m.shape[-2]
    x = [None] * n
    for i in range(n) if forward else range(n - 1, -1, -1):
        s = b[..., i, :, :]
        for k in range(i) if forward else range(i + 1, n):
            s = s - m[..., i, k, None, :] * x[k]
        x[i] = s if unit_diagonal else s / m[..., i, i, None, :]
    return jnp.stack(x, axis=-3)


FALLBACKS: dict = {}


def _fallback(eqn: jex.JaxprEqn, ins, flags):
    FALLBACKS[eqn.primitive.name] = FALLBACKS.get(eqn.primitive.name, 0) + 1

    def one(*a):
        return eqn.primitive.bind(*a, **eqn.params)

    axes = [-1 if f else None for f in flags]
    return jax.vmap(one, in_axes=axes, out_axes=-1)(*ins)


def _concrete(x) -> bool:
    """A value known at trace time (a constant of the jaxpr, or computed from constants only)."""
    return isinstance(x, (np.ndarray, np.generic, int, float, bool)) or (
        isinstance(x, jax.Array) and not isinstance(x, jax.core.Tracer)
    )


def _rows(x2, src: np.ndarray):
    """Rows `src` (any shape) of a (N, P) array, as (*src.shape, P), by slices: one slice for a
    contiguous or evenly strided run; where the leading axis strides evenly, one strided slice
    per inner element, stacked; else the contiguous runs, concatenated. (XLA's CPU gather on
    the population's axis runs element by element; slices and short concatenations vectorise.)"""
    flat = src.ravel()
    if flat.size == 0:
        return jnp.zeros((*src.shape, x2.shape[-1]), x2.dtype)
    step = np.diff(flat)
    if flat.size == 1 or (step == step[0]).all() and step[0] > 0:
        c = int(step[0]) if flat.size > 1 else 1
        out = lax.slice(x2, (int(flat[0]), 0), (int(flat[-1]) + 1, x2.shape[-1]), (c, 1))
        return out.reshape(*src.shape, x2.shape[-1])
    if src.ndim >= 2 and src.shape[0] > 1:
        d = np.diff(src, axis=0)
        if (d == d.flat[0]).all() and d.flat[0] > 0:
            inner = src[0].ravel()
            c, n = int(d.flat[0]), src.shape[0]
            parts = [
                lax.slice(x2, (int(j), 0), (int(j) + c * (n - 1) + 1, x2.shape[-1]), (c, 1)) for j in inner
            ]
            return jnp.stack(parts, axis=1).reshape(*src.shape, x2.shape[-1])
    cut = np.flatnonzero(step != 1) + 1
    parts = [lax.slice_in_dim(x2, int(r[0]), int(r[0]) + len(r), axis=0) for r in np.split(flat, cut)]
    out = parts[0] if len(parts) == 1 else lax.concatenate(parts, 0)
    return out.reshape(*src.shape, x2.shape[-1])


def _source_index(op_shape, idx, p, mode) -> np.ndarray:
    """For every element of a gather's output, the flat index of the operand element it reads
    (-1 where it reads none), by running the gather on the operand's positions."""
    pos = np.arange(int(np.prod(op_shape)), dtype=np.int32).reshape(op_shape)
    with jax.ensure_compile_time_eval():
        out = lax.gather_p.bind(jnp.asarray(pos), jnp.asarray(idx), **{**p, "mode": mode, "fill_value": -1})
    return np.asarray(out)


def _gather(eqn, ins, flags, batch):
    (op, idx), (_, fi) = ins, flags
    if fi:
        return _fallback(eqn, ins, flags)
    p = eqn.params
    if _concrete(idx):
        mode = p["mode"]
        src = _source_index(op.shape[:-1], idx, p, mode)
        if (src >= 0).all():
            return _rows(op.reshape(-1, batch), src)
    FALLBACKS["gather"] = FALLBACKS.get("gather", 0) + 1
    dn = p["dimension_numbers"]
    rank = len(eqn.outvars[0].aval.shape)
    dn = dn._replace(offset_dims=(*dn.offset_dims, rank))
    sizes = (*p["slice_sizes"], batch)
    return eqn.primitive.bind(op, idx, **{**p, "dimension_numbers": dn, "slice_sizes": sizes})


def _scatter_targets(eqn, op_shape, upd_shape, idx) -> np.ndarray:
    """For every update element of a scatter, the flat operand index it lands on (-1: dropped):
    the gather with the scatter's dimension numbers, run on the operand's positions."""
    dn = eqn.params["dimension_numbers"]
    window = iter(upd_shape[d] for d in dn.update_window_dims)
    skip = set(dn.inserted_window_dims) | set(dn.operand_batching_dims)
    sizes = tuple(1 if d in skip else next(window) for d in range(len(op_shape)))
    gdn = lax.GatherDimensionNumbers(
        offset_dims=dn.update_window_dims,
        collapsed_slice_dims=dn.inserted_window_dims,
        start_index_map=dn.scatter_dims_to_operand_dims,
        operand_batching_dims=dn.operand_batching_dims,
        start_indices_batching_dims=dn.scatter_indices_batching_dims,
    )
    mode = eqn.params["mode"]
    gmode = mode if mode == lax.GatherScatterMode.CLIP else lax.GatherScatterMode.FILL_OR_DROP
    p = {"dimension_numbers": gdn, "slice_sizes": sizes, "indices_are_sorted": False, "unique_indices": False}
    return _source_index(op_shape, idx, p, gmode).reshape(upd_shape)


def _scatter_concrete(eqn, op, idx, upd, batch):
    """A scatter (set or add) at indices known at trace time, as row copies and adds."""
    op_shape, upd_shape = op.shape[:-1], upd.shape[:-1]
    t = _scatter_targets(eqn, op_shape, upd_shape, idx).ravel()
    n, m = int(np.prod(op_shape)), t.size
    op2, upd2 = op.reshape(n, batch), upd.reshape(m, batch)
    hits = [np.flatnonzero(t == i) for i in range(n)]
    if eqn.primitive.name == "scatter":
        src = np.array([n + h[-1] if len(h) else i for i, h in enumerate(hits)])
        return _rows(lax.concatenate([op2, upd2], 0), src).reshape(op.shape)
    out = op2
    both = lax.concatenate([upd2, jnp.zeros((1, batch), upd.dtype)], 0)
    for k in range(max((len(h) for h in hits), default=0)):
        out = out + _rows(both, np.array([h[k] if len(h) > k else m for h in hits]))
    return out.reshape(op.shape)


def _scatter(eqn, ins, flags, batch):
    (op, idx, upd), (fo, fi, fu) = ins, flags
    if fi:
        return _fallback(eqn, ins, flags)
    op = op if fo else _bcast(op, jnp.shape(op), batch)
    upd = upd if fu else _bcast(upd, jnp.shape(upd), batch)
    if _concrete(idx) and eqn.primitive.name in ("scatter", "scatter-add"):
        return _scatter_concrete(eqn, op, idx, upd, batch)
    FALLBACKS["scatter"] = FALLBACKS.get("scatter", 0) + 1
    dn = eqn.params["dimension_numbers"]
    dn = dn._replace(update_window_dims=(*dn.update_window_dims, upd.ndim - 1))
    return eqn.primitive.bind(op, idx, upd, **{**eqn.params, "dimension_numbers": dn})


def _shape_rule(eqn, ins, flags, batch):
    """Shape primitives of one batched operand: their parameters with the population appended."""
    name, p = eqn.primitive.name, eqn.params
    x = ins[0]
    if name == "transpose":
        return lax.transpose(x, (*p["permutation"], x.ndim - 1))
    if name == "reshape" and p.get("dimensions") is None:
        return lax.reshape(x, (*p["new_sizes"], batch))
    if name == "broadcast_in_dim":
        shape = p["shape"]
        return lax.broadcast_in_dim(x, (*shape, batch), (*p["broadcast_dimensions"], len(shape)))
    if name == "slice":
        strides = None if p["strides"] is None else (*p["strides"], 1)
        return lax.slice(x, (*p["start_indices"], 0), (*p["limit_indices"], batch), strides)
    if name == "pad" and not flags[1]:
        return lax.pad(x, ins[1], (*p["padding_config"], (0, 0, 0)))
    if name == "dynamic_slice" and not any(flags[1:]):
        z = jnp.zeros((), ins[1].dtype) if len(ins) > 1 else 0
        return lax.dynamic_slice(x, (*ins[1:], z), (*p["slice_sizes"], batch))
    if name == "dynamic_update_slice" and not any(flags[2:]):
        op, upd = (v if f else _bcast(v, jnp.shape(v), batch) for v, f in zip(ins[:2], flags[:2]))
        z = jnp.zeros((), ins[2].dtype) if len(ins) > 2 else 0
        return lax.dynamic_update_slice(op, upd, (*ins[2:], z))
    return None


def _apply(eqn: jex.JaxprEqn, ins: list, flags: list, batch: int):
    """One equation with at least one batched operand; every output batched."""
    name, p = eqn.primitive.name, eqn.params
    if name in ELEMENTWISE:
        return eqn.primitive.bind(*_full(ins, flags, batch), **p)
    if name in SAME_PARAMS and all(flags):
        return eqn.primitive.bind(*ins, **p)
    if name in ("concatenate", "sort"):
        full = [x if f else _bcast(x, jnp.shape(x), batch) for x, f in zip(ins, flags)]
        return eqn.primitive.bind(*full, **p)
    if name == "dot_general":
        return _dot_general(*ins, *flags, batch, **p)
    if name == "cholesky":
        return _cholesky(ins[0])
    if name == "triangular_solve":
        a, b = (x if f else _bcast(x, jnp.shape(x), batch) for x, f in zip(ins, flags))
        return _triangular_solve(a, b, **p)
    if name == "gather":
        return _gather(eqn, ins, flags, batch)
    if name in ("scatter", "scatter-add", "scatter_add", "scatter-mul", "scatter-min", "scatter-max"):
        return _scatter(eqn, ins, flags, batch)
    if flags[0] and not any(flags[1:]) or name == "dynamic_update_slice":
        out = _shape_rule(eqn, ins, flags, batch)
        if out is not None:
            return out
    return _fallback(eqn, ins, flags)


# --- batchedness, without evaluating -------------------------------------------------------------


def flags_of(jaxpr: jex.Jaxpr, in_flags: Sequence[bool]) -> list[bool]:
    """Which outputs of `jaxpr` depend on a batched input (its constvars are unbatched)."""
    env = {v: False for v in jaxpr.constvars}
    env.update(zip(jaxpr.invars, in_flags))

    def read(v):
        return False if isinstance(v, jex.Literal) else env[v]

    for eqn in jaxpr.eqns:
        ins = [read(v) for v in eqn.invars]
        for v, f in zip(eqn.outvars, _eqn_flags(eqn, ins)):
            env[v] = f
    return [read(v) for v in jaxpr.outvars]


def _eqn_flags(eqn: jex.JaxprEqn, ins: list[bool]) -> list[bool]:
    name, p, n = eqn.primitive.name, eqn.params, len(eqn.outvars)
    if not any(ins):
        return [False] * n
    if name in CALLS:
        return flags_of(p[CALLS[name]].jaxpr, ins)
    if name == "device_put":
        return list(ins)
    if name == "scan":
        return _scan_flags(p, ins)[1]
    if name == "while":
        return _while_flags(p, ins)[0]
    if name == "cond":
        if ins[0]:
            return [True] * n
        outs = [flags_of(b.jaxpr, ins[1:]) for b in p["branches"]]
        return [any(fs) for fs in zip(*outs)]
    return [True] * n


def _scan_flags(p, ins) -> tuple[list[bool], list[bool]]:
    """(carry flags, output flags) of a scan: the carry's flags at their fixed point."""
    nc, nk = p["num_consts"], p["num_carry"]
    consts, carry, xs = ins[:nc], list(ins[nc : nc + nk]), ins[nc + nk :]
    while True:
        out = flags_of(p["jaxpr"].jaxpr, [*consts, *carry, *xs])
        new = [a or b for a, b in zip(carry, out[:nk])]
        if new == carry:
            return carry, carry + out[nk:]
        carry = new


def _while_flags(p, ins) -> tuple[list[bool], bool]:
    """(carry flags, whether the condition is batched) of a while loop, at their fixed point."""
    cn, bn = p["cond_nconsts"], p["body_nconsts"]
    cc, bc, carry = ins[:cn], ins[cn : cn + bn], list(ins[cn + bn :])
    while True:
        pred = flags_of(p["cond_jaxpr"].jaxpr, [*cc, *carry])[0]
        out = flags_of(p["body_jaxpr"].jaxpr, [*bc, *carry])
        new = [True] * len(carry) if pred else [a or b for a, b in zip(carry, out)]
        if new == carry:
            return carry, pred
        carry = new


# --- evaluation ----------------------------------------------------------------------------------


def _match(x, have: bool, want: bool, batch: int):
    if have == want:
        return x
    if want:
        return _bcast(x, jnp.shape(x), batch)
    raise AssertionError("lanes: a batched value where the flags said unbatched")


def _eval(jaxpr: jex.Jaxpr, consts, args, flags, batch: int) -> tuple[list, list[bool]]:
    env: dict = {}
    for v, x in zip(jaxpr.constvars, consts):
        env[v] = (x, False)
    for v, x, f in zip(jaxpr.invars, args, flags):
        env[v] = (x, f)

    def read(v):
        return (v.val, False) if isinstance(v, jex.Literal) else env[v]

    for eqn in jaxpr.eqns:
        ins, fl = zip(*[read(v) for v in eqn.invars]) if eqn.invars else ((), ())
        for v, x, f in zip(eqn.invars, ins, fl):
            want = (*v.aval.shape, batch) if f else v.aval.shape
            if jnp.shape(x) != want:
                raise AssertionError(
                    f"lanes in: {eqn.primitive.name} got {jnp.shape(x)}, not {want}: {v} {eqn}"
                )
        outs, ofl = _eval_eqn(eqn, list(ins), list(fl), batch)
        for v, x, f in zip(eqn.outvars, outs, ofl):
            want = (*v.aval.shape, batch) if f else v.aval.shape
            if jnp.shape(x) != want:
                raise AssertionError(f"lanes: {eqn.primitive.name} gave {jnp.shape(x)}, not {want}: {eqn}")
        for v, x, f in zip(eqn.outvars, outs, ofl):
            env[v] = (x, f)
    res = [read(v) for v in jaxpr.outvars]
    return [x for x, _ in res], [f for _, f in res]


def _eval_eqn(eqn: jex.JaxprEqn, ins: list, flags: list, batch: int) -> tuple[list, list[bool]]:
    name, p, n = eqn.primitive.name, eqn.params, len(eqn.outvars)
    if name == "device_put":  # inside a jit: the identity
        return list(ins), list(flags)
    if name in CALLS:  # inlined, also when unbatched, so that constants fold through them
        cj = p[CALLS[name]]
        return _eval(cj.jaxpr, cj.consts, ins, flags, batch)
    if not any(flags):
        if all(_concrete(x) for x in ins):
            with jax.ensure_compile_time_eval():  # constants folded now, so indices stay known
                out = eqn.primitive.bind(*ins, **p)
            return (list(out) if eqn.primitive.multiple_results else [out]), [False] * n
        out = eqn.primitive.bind(*ins, **p)
        return (list(out) if eqn.primitive.multiple_results else [out]), [False] * n
    if name == "scan":
        return _scan(p, ins, flags, batch)
    if name == "while":
        return _while(p, ins, flags, batch)
    if name == "cond":
        return _cond(p, ins, flags, batch)
    out = _apply(eqn, ins, flags, batch)
    return (list(out) if eqn.primitive.multiple_results else [out]), [True] * n


def _invariant(jaxpr: jex.Jaxpr, first: int, init: list) -> dict[int, object]:
    """Carry positions a loop body passes through unchanged and whose initial value is known at
    trace time: constants, so that indices computed from them stay known inside the loop."""
    return {i: x for i, x in enumerate(init) if jaxpr.outvars[i] is jaxpr.invars[first + i] and _concrete(x)}


def _merge(fixed: dict, loose: list, n: int) -> list:
    it = iter(loose)
    return [fixed[i] if i in fixed else next(it) for i in range(n)]


def _scan(p, ins, flags, batch):
    nc, nk = p["num_consts"], p["num_carry"]
    kf, out_flags = _scan_flags(p, flags)
    consts, cflags = ins[:nc], flags[:nc]
    init = [_match(x, f, w, batch) for x, f, w in zip(ins[nc : nc + nk], flags[nc : nc + nk], kf)]
    xs, xflags = ins[nc + nk :], flags[nc + nk :]
    body = p["jaxpr"]
    fixed = _invariant(body.jaxpr, nc, [x if not f else None for x, f in zip(init, kf)])

    def step(loose, x):
        carry = _merge(fixed, loose, nk)
        outs, of = _eval(body.jaxpr, body.consts, [*consts, *carry, *x], [*cflags, *kf, *xflags], batch)
        new = [
            _match(o, f, w, batch)
            for i, (o, f, w) in enumerate(zip(outs[:nk], of[:nk], kf))
            if i not in fixed
        ]
        return new, [_match(o, f, w, batch) for o, f, w in zip(outs[nk:], of[nk:], out_flags[nk:])]

    loose = [x for i, x in enumerate(init) if i not in fixed]
    loose, ys = lax.scan(step, loose, xs, length=p["length"], reverse=p["reverse"], unroll=p["unroll"])
    return [*_merge(fixed, loose, nk), *ys], out_flags


def _while(p, ins, flags, batch):
    cn, bn = p["cond_nconsts"], p["body_nconsts"]
    kf, pred_batched = _while_flags(p, flags)
    cc, cf = ins[:cn], flags[:cn]
    bc, bf = ins[cn : cn + bn], flags[cn : cn + bn]
    init = [_match(x, f, w, batch) for x, f, w in zip(ins[cn + bn :], flags[cn + bn :], kf)]
    cj, bj = p["cond_jaxpr"], p["body_jaxpr"]
    nk = len(init)
    fixed = _invariant(bj.jaxpr, bn, [x if not f else None for x, f in zip(init, kf)])

    def pred(carry):
        return _eval(cj.jaxpr, cj.consts, [*cc, *carry], [*cf, *kf], batch)[0][0]

    def cond(loose):
        go = pred(_merge(fixed, loose, nk))
        return jnp.any(go) if pred_batched else go

    def body(loose):
        carry = _merge(fixed, loose, nk)
        outs, of = _eval(bj.jaxpr, bj.consts, [*bc, *carry], [*bf, *kf], batch)
        new = [_match(o, f, w, batch) for o, f, w in zip(outs, of, kf)]
        if pred_batched:
            go = pred(carry)
            new = [
                jnp.where(lax.broadcast_in_dim(go, o.shape, (o.ndim - 1,)), o, c) for o, c in zip(new, carry)
            ]
        return [x for i, x in enumerate(new) if i not in fixed]

    loose = lax.while_loop(cond, body, [x for i, x in enumerate(init) if i not in fixed])
    return _merge(fixed, list(loose), nk), kf


def _cond(p, ins, flags, batch):
    branches = p["branches"]
    idx, ops, of = ins[0], ins[1:], flags[1:]
    outs = [flags_of(b.jaxpr, of) for b in branches]
    want = [True] * len(outs[0]) if flags[0] else [any(fs) for fs in zip(*outs)]

    def run(b):
        def f(*a):
            res, rf = _eval(b.jaxpr, b.consts, list(a), of, batch)
            return [_match(x, f, w, batch) for x, f, w in zip(res, rf, want)]

        return f

    if not flags[0]:
        return list(lax.switch(idx, [run(b) for b in branches], *ops)), want
    every = [run(b)(*ops) for b in branches]
    res = []
    for cases in zip(*every):
        i = lax.broadcast_in_dim(idx, cases[0].shape, (cases[0].ndim - 1,))
        res.append(lax.select_n(i, *cases))
    return res, want


def vmap(f: Callable, in_axes: int | None | Sequence[int | None] = 0) -> Callable:
    """`jax.vmap(f, in_axes)` evaluated batch-last (see the module docstring). `in_axes` is 0 or None
    per positional argument (0: every leaf of that argument has the population on axis 0); the
    outputs have the population on axis 0, as `jax.vmap`'s do."""

    def g(*args):
        axes = in_axes if isinstance(in_axes, (list, tuple)) else [in_axes] * len(args)
        leaves, flags = [], []
        for a, ax in zip(args, axes):
            lv = jax.tree_util.tree_leaves(a)
            leaves += lv
            flags += [ax is not None] * len(lv)
        sizes = {jnp.shape(x)[0] for x, fl in zip(leaves, flags) if fl}
        if len(sizes) != 1:
            raise ValueError(
                f"lanes.vmap: the batched arguments' leading sizes differ or are absent: {sizes}"
            )
        batch = sizes.pop()
        tree = jax.tree_util.tree_structure(args)
        member = [
            jax.ShapeDtypeStruct(jnp.shape(x)[1:], jnp.result_type(x)) if fl else x
            for x, fl in zip(leaves, flags)
        ]
        closed, shape = jax.make_jaxpr(
            lambda *lv: f(*jax.tree_util.tree_unflatten(tree, lv)), return_shape=True
        )(*member)
        vals = [jnp.moveaxis(x, 0, -1) if fl else x for x, fl in zip(leaves, flags)]
        outs, of = _eval(closed.jaxpr, closed.consts, vals, flags, batch)
        outs = [
            jnp.moveaxis(o, -1, 0) if fl else jnp.broadcast_to(o, (batch, *jnp.shape(o)))
            for o, fl in zip(outs, of)
        ]
        return jax.tree_util.tree_unflatten(jax.tree_util.tree_structure(shape), outs)

    return g


# --- the measurement ------------------------------------------------------------------------------


def main(steps: int = 100, pops: Sequence[int] = (256, 1024)) -> None:
    """`mjx.step` of the default model, `steps` steps in a scan, one host device, the model shared:
    plain `jax.vmap`, the package's CPU lowering, and this batch-last `vmap`; their times per
    member-step and their largest differences from plain `vmap`."""
    with contextlib.redirect_stdout(sys.stderr):
        from mujoco import mjx
    from swing_mjx import config, lowering, run, simulate

    prob = run.make_problem(config.load("configs/paper.toml", ["sim.stop_at_impact=false"]))
    su = prob.setup

    def one(t1, p1):
        mxp = simulate.model_for(su, p1)
        d0 = simulate.init(su, mxp)[0].replace(ctrl=jnp.ones(4) * t1.onset[0] * 100)
        d = lax.scan(lambda d, _: (mjx.step(mxp, d), None), d0, None, length=steps)[0]
        return d.qpos, d.qvel

    for pop in pops:
        x = prob.lo + jax.random.uniform(jax.random.PRNGKey(0), (pop, len(prob.lo))) * (prob.hi - prob.lo)
        timing, p = run.member(prob, x, prob.default_params)
        p1 = jax.tree.map(lambda a: a[0], p)
        plain = jax.vmap(one, in_axes=(0, None))
        ref = None
        for name, f in (
            ("plain", plain),
            ("lowered", lowering.rewrite(plain)),
            ("batch-last", vmap(one, (0, None))),
        ):
            f = jax.jit(f)
            out = jax.block_until_ready(f(timing, p1))
            ref = out if ref is None else ref
            best = np.inf
            for _ in range(3):
                t0 = time.perf_counter()
                jax.block_until_ready(f(timing, p1))
                best = min(best, time.perf_counter() - t0)
            err = max(float(jnp.abs(a - b).max()) for a, b in zip(out, ref))
            print(
                f"P = {pop:5d} {name:10s} {best / steps / pop * 1e6:6.2f} us per member-step, max |diff| {err:.1e}"
            )
    print(f"fallbacks to jax.vmap: {FALLBACKS or 'none'}")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 100, [int(a) for a in sys.argv[2:]] or (256, 1024))
