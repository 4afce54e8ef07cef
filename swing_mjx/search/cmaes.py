"""CMA-ES (Hansen 2016, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772), in JAX.

Not in MacKenzie & Sprigings (2009), who used a GA (ga.py); an alternative
strategy for the same search (strategies.py). The variables are scaled to the unit box of their
bounds; members are drawn as `m + sigma B D z` with `z ~ N(0, I)` and clipped to the box (the
clipped member is the one evaluated and the one the update learns from). With `lambda` the
population and `mu = lambda // 2` the best, weighted `w_i ~ ln(mu + 1/2) - ln i`, the tutorial's
default rates (`c_sigma`, `d_sigma`, `c_c`, `c_1`, `c_mu`, its Table 1 with the positive weights
only) update the mean, the two evolution paths, the covariance and the step size (cumulative
step-size adaptation, with the `h_sigma` stall). Maximises; a non-finite fitness ranks last.

Explicit state in and out, PRNG key first, like ga.py: `init(key, params, pop)`,
`ask(key, state, params)`, `tell(state, x, f, params)`. The state also keeps the last
generation (`pop`, `fit`) and the best member seen, as the GA's does, and each generation's best
and median fitness over the last `history` generations, which the stopping tests read.

`stops(state, params)` is Hansen's set of stopping tests (Hansen 2009, "Benchmarking a BI-population
CMA-ES on the BBOB-2009 function testbed", sec. 2; the tutorial's appendix B.3), in `STOP_TESTS`
order, each True where it holds: TolX (every coordinate's step and the path below `tol_x`, in the
unit box), TolFun (this generation's fitness and the last `flat` generations' bests within
`tol_fun`), TolHistFun (the last `flat` bests alone within `tol_fun`), NoEffectAxis (a tenth of a
step along the principal axis `age mod n` leaves the mean as it is), NoEffectCoord (a fifth of a
step along any coordinate does), ConditionCov (the covariance's condition number above what the
float type resolves: 1e14 in float64, 1/eps in float32), Stagnation (over the last `history`
generations the median of the newest 30 % of the bests and of the medians no better than the
oldest 30 %'s). `flat` = 10 + ceil(30 n / lambda) and `history` = 120 + ceil(30 n / lambda) are
Hansen's lengths. None fires before `flat` generations.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import jax
import jax.numpy as jnp


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class CMAParams:
    lo: jax.Array  # (n,) lower bounds
    hi: jax.Array  # (n,) upper bounds
    sigma0: jax.Array  # initial step, as a fraction of each variable's range
    tol_x: jax.Array  # TolX, in the unit box
    tol_fun: jax.Array  # TolFun and TolHistFun, in the fitness's unit
    mu: int = field(default=2, metadata=dict(static=True))
    flat: int = field(default=20, metadata=dict(static=True))  # generations TolFun looks back
    history: int = field(default=130, metadata=dict(static=True))  # generations Stagnation looks back


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class CMAState:
    pop: jax.Array  # (P, n) the last generation, in the variables' units
    fit: jax.Array  # (P,) its fitness
    best_x: jax.Array  # (n,)
    best_f: jax.Array
    gen: jax.Array
    mean: jax.Array  # (n,) in the unit box
    sigma: jax.Array
    cov: jax.Array  # (n, n)
    p_sigma: jax.Array  # (n,)
    p_c: jax.Array  # (n,)
    age: jax.Array  # generations told since this search began (a restart's own count)
    recent_best: jax.Array  # (history,) each generation's best fitness, at age mod history
    recent_median: jax.Array  # (history,) each generation's median fitness


STOP_TESTS = ("TolX", "TolFun", "TolHistFun", "NoEffectAxis", "NoEffectCoord", "ConditionCov", "Stagnation")


def lookback(n: int, pop: int) -> tuple[int, int]:
    """Hansen's (flat, history) generation counts for `n` variables and `pop` members."""
    extra = math.ceil(30 * n / pop)
    return 10 + extra, 120 + extra


def params(lo, hi, sigma0: float, pop: int, tol_x: float = 1e-6, tol_fun: float = 1e-4) -> CMAParams:
    flat, history = lookback(len(lo), pop)
    return CMAParams(
        lo=jnp.asarray(lo),
        hi=jnp.asarray(hi),
        sigma0=jnp.asarray(sigma0),
        tol_x=jnp.asarray(tol_x),
        tol_fun=jnp.asarray(tol_fun),
        mu=max(1, pop // 2),
        flat=flat,
        history=history,
    )


def _constants(n: int, mu: int):
    w = jnp.log(mu + 0.5) - jnp.log(jnp.arange(1, mu + 1, dtype=float))
    w = w / w.sum()
    mu_eff = 1.0 / jnp.sum(w**2)
    c_s = (mu_eff + 2.0) / (n + mu_eff + 5.0)
    d_s = 1.0 + 2.0 * jnp.maximum(0.0, jnp.sqrt((mu_eff - 1.0) / (n + 1.0)) - 1.0) + c_s
    c_c = (4.0 + mu_eff / n) / (n + 4.0 + 2.0 * mu_eff / n)
    c_1 = 2.0 / ((n + 1.3) ** 2 + mu_eff)
    c_mu = jnp.minimum(1.0 - c_1, 2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((n + 2.0) ** 2 + mu_eff))
    chi_n = jnp.sqrt(n) * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n**2))
    return w, mu_eff, c_s, d_s, c_c, c_1, c_mu, chi_n


def to_box(x, params: CMAParams):
    """Members `x` (..., n), in the variables' units, in the unit box of the bounds."""
    span = params.hi - params.lo  # 0 for a variable held fixed (optimiser.onset_fixed): the box's centre
    return jnp.where(span > 0, (x - params.lo) / jnp.where(span > 0, span, 1.0), 0.5)


def _from_box(u, p: CMAParams):
    return p.lo + jnp.clip(u, 0.0, 1.0) * (p.hi - p.lo)


def _fresh_search(mean: jax.Array, p: CMAParams) -> dict[str, jax.Array]:
    """A search's distribution and history before its first generation: centred on `mean` (in
    the unit box) at the initial step, the identity covariance, empty paths and history."""
    n, dt = mean.shape[0], mean.dtype
    return {
        "mean": mean,
        "sigma": jnp.asarray(p.sigma0, dt),
        "cov": jnp.eye(n, dtype=dt),
        "p_sigma": jnp.zeros(n, dt),
        "p_c": jnp.zeros(n, dt),
        "age": jnp.zeros((), jnp.int32),
        "recent_best": jnp.full(p.history, -jnp.inf, dt),
        "recent_median": jnp.full(p.history, -jnp.inf, dt),
    }


def init(key: jax.Array, params: CMAParams, pop_size: int) -> CMAState:
    """The first generation: uniform over the bounds (as the GA's), the search centred on the box."""
    n = params.lo.shape[0]
    pop = params.lo + jax.random.uniform(key, (pop_size, n)) * (params.hi - params.lo)
    dt = pop.dtype
    return CMAState(
        pop=pop,
        fit=jnp.full(pop_size, -jnp.inf, dt),
        best_x=pop[0],
        best_f=jnp.full((), -jnp.inf, dt),
        gen=jnp.zeros((), jnp.int32),
        **_fresh_search(jnp.full(n, 0.5, dt), params),
    )


def ask(key: jax.Array, state: CMAState, params: CMAParams) -> jax.Array:
    pop_size, n = state.pop.shape
    d2, b = jnp.linalg.eigh(state.cov)
    z = jax.random.normal(key, (pop_size, n), state.pop.dtype)
    y = (z * jnp.sqrt(jnp.maximum(d2, 1e-20))) @ b.T
    return _from_box(state.mean + state.sigma * y, params)


def _recorded(st: CMAState, f: jax.Array, p: CMAParams) -> tuple[jax.Array, jax.Array]:
    """The rings of generation bests and medians with this generation's (finite members) added."""
    ok = f > -jnp.inf
    best = jnp.max(f)
    median = jnp.nanmedian(jnp.where(ok, f, jnp.nan))
    median = jnp.where(jnp.any(ok), median, -jnp.inf)
    slot = st.age % p.history
    return st.recent_best.at[slot].set(best), st.recent_median.at[slot].set(median)


def tell(state: CMAState, x: jax.Array, f: jax.Array, params: CMAParams) -> CMAState:
    """Record the evaluated generation `x` (fitness `f`) and adapt the distribution. The first
    call of a search (`age` 0: uniform draws, or a restart's first draws) only keeps the best and
    centres the mean on the best `mu`."""
    n = x.shape[1]
    w, mu_eff, c_s, d_s, c_c, c_1, c_mu, chi_n = _constants(n, params.mu)
    f = jnp.where(jnp.isfinite(f), f, -jnp.inf)
    order = jnp.argsort(-f)[: params.mu]
    i = order[0]
    better = f[i] > state.best_f
    u = to_box(x[order], params)
    first = state.age == 0
    y = (u - state.mean) / state.sigma  # (mu, n)
    y_w = w @ y
    d2, b = jnp.linalg.eigh(state.cov)
    inv_sqrt = (b / jnp.sqrt(jnp.maximum(d2, 1e-20))) @ b.T
    p_s = (1.0 - c_s) * state.p_sigma + jnp.sqrt(c_s * (2.0 - c_s) * mu_eff) * (inv_sqrt @ y_w)
    norm_ps = jnp.linalg.norm(p_s)
    h_s = norm_ps / jnp.sqrt(1.0 - (1.0 - c_s) ** (2.0 * state.age)) < (1.4 + 2.0 / (n + 1.0)) * chi_n
    h_s = h_s.astype(x.dtype)
    p_c = (1.0 - c_c) * state.p_c + h_s * jnp.sqrt(c_c * (2.0 - c_c) * mu_eff) * y_w
    rank_mu = (y * w[:, None]).T @ y
    cov = (
        (1.0 - c_1 - c_mu) * state.cov
        + c_1 * (jnp.outer(p_c, p_c) + (1.0 - h_s) * c_c * (2.0 - c_c) * state.cov)
        + c_mu * rank_mu
    )
    sigma = state.sigma * jnp.exp((c_s / d_s) * (norm_ps / chi_n - 1.0))
    recent_best, recent_median = _recorded(state, f, params)
    common = dict(
        pop=x,
        fit=f,
        best_x=jnp.where(better, x[i], state.best_x),
        best_f=jnp.where(better, f[i], state.best_f),
        gen=state.gen + 1,
        age=state.age + 1,
        recent_best=recent_best,
        recent_median=recent_median,
    )
    adapted = CMAState(
        **common,
        mean=state.mean + state.sigma * y_w,
        sigma=sigma,
        cov=0.5 * (cov + cov.T),
        p_sigma=p_s,
        p_c=p_c,
    )
    centred = CMAState(
        **common, mean=w @ u, sigma=state.sigma, cov=state.cov, p_sigma=state.p_sigma, p_c=state.p_c
    )
    return jax.tree_util.tree_map(lambda a, c: jnp.where(first, c, a), adapted, centred)


def restarted(state: CMAState, key: jax.Array, params: CMAParams) -> CMAState:
    """A fresh search in place of `state`: the mean drawn uniformly in the box, the initial step, the
    identity covariance, empty paths and history, its own best forgotten (`gen` goes on)."""
    n, dt = state.mean.shape[0], state.mean.dtype
    return restarted_at(state, jax.random.uniform(key, (n,), dt), params.sigma0, params)


def restarted_at(state: CMAState, mean: jax.Array, sigma: jax.Array, params: CMAParams) -> CMAState:
    """`restarted`, centred on `mean` (in the unit box) at step `sigma` (a fraction of each range)."""
    dt = state.mean.dtype
    fresh = _fresh_search(mean.astype(dt), params)
    return CMAState(
        pop=state.pop,
        fit=state.fit,
        best_x=state.best_x,
        best_f=jnp.full((), -jnp.inf, dt),
        gen=state.gen,
        **{**fresh, "sigma": jnp.asarray(sigma, dt)},
    )


def _back(ring: jax.Array, age: jax.Array, back: jax.Array) -> jax.Array:
    """Entries of a ring written at `age mod len`, `back` generations before the newest."""
    return ring[(age - 1 - back) % ring.shape[0]]


def _stagnated(st: CMAState, p: CMAParams) -> jax.Array:
    """Hansen's Stagnation: the newest 30 % of the bests and of the medians no better (by their
    medians) than the oldest 30 % of the last `history` generations."""
    newest = jnp.arange(max(1, (3 * p.history) // 10))
    oldest = p.history - 1 - newest
    no_gain = [
        jnp.median(_back(r, st.age, newest)) <= jnp.median(_back(r, st.age, oldest))
        for r in (st.recent_best, st.recent_median)
    ]
    return (st.age >= p.history) & no_gain[0] & no_gain[1]


def stops(state: CMAState, params: CMAParams) -> jax.Array:
    """Hansen's stopping tests on `state` (module docstring), a bool per name of `STOP_TESTS`."""
    n = state.mean.shape[0]
    d2, b = jnp.linalg.eigh(state.cov)
    d2 = jnp.maximum(d2, 0.0)
    flat_bests = _back(state.recent_best, state.age, jnp.arange(params.flat))
    ok = state.fit > -jnp.inf
    fit_range = jnp.max(state.fit) - jnp.min(jnp.where(ok, state.fit, jnp.inf))
    hist_range = jnp.max(flat_bests) - jnp.min(flat_bests)
    tol_x = jnp.all(state.sigma * jnp.sqrt(jnp.diag(state.cov)) < params.tol_x) & jnp.all(
        state.sigma * jnp.abs(state.p_c) < params.tol_x
    )
    axis = state.age % n
    along_axis = state.mean + 0.1 * state.sigma * jnp.sqrt(d2[axis]) * b[:, axis]
    along_coord = state.mean + 0.2 * state.sigma * jnp.sqrt(jnp.diag(state.cov))
    limit = 1e14 if state.cov.dtype == jnp.float64 else 1.0 / float(jnp.finfo(state.cov.dtype).eps)
    tests = jnp.stack(
        [
            tol_x,
            (fit_range < params.tol_fun) & (hist_range < params.tol_fun),
            hist_range < params.tol_fun,
            jnp.all(along_axis == state.mean),
            jnp.any(along_coord == state.mean),
            jnp.max(d2) > limit * jnp.maximum(jnp.min(d2), 1e-30),
            _stagnated(state, params),
        ]
    )
    return tests & (state.age >= params.flat)
