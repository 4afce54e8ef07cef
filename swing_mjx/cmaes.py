"""CMA-ES (Hansen 2016, "The CMA Evolution Strategy: A Tutorial", arXiv:1604.00772), in JAX.

Not in MacKenzie & Sprigings (2009), who used a GA (optimiser.py, the default); an alternative
strategy for the same search (strategies.py). The variables are scaled to the unit box of their
bounds; members are drawn as `m + sigma B D z` with `z ~ N(0, I)` and clipped to the box (the
clipped member is the one evaluated and the one the update learns from). With `lambda` the
population and `mu = lambda // 2` the best, weighted `w_i ~ ln(mu + 1/2) - ln i`, the tutorial's
default rates (`c_sigma`, `d_sigma`, `c_c`, `c_1`, `c_mu`, its Table 1 with the positive weights
only) update the mean, the two evolution paths, the covariance and the step size (cumulative
step-size adaptation, with the `h_sigma` stall). Maximises; a non-finite fitness ranks last.

Explicit state in and out, PRNG key first, like optimiser.py: `init(key, params, pop)`,
`ask(key, state, params)`, `tell(state, x, f, params)`. The state also keeps the last
generation (`pop`, `fit`) and the best member seen, as the GA's does.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import jax
import jax.numpy as jnp


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class CMAParams:
    lo: jax.Array  # (n,) lower bounds
    hi: jax.Array  # (n,) upper bounds
    sigma0: jax.Array  # initial step, as a fraction of each variable's range
    mu: int = field(default=2, metadata=dict(static=True))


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


def params(lo, hi, sigma0: float, pop: int) -> CMAParams:
    return CMAParams(lo=jnp.asarray(lo), hi=jnp.asarray(hi), sigma0=jnp.asarray(sigma0), mu=max(1, pop // 2))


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


def _to_box(x, p: CMAParams):
    span = p.hi - p.lo  # 0 for a variable held fixed (optimiser.onset_fixed): the box's centre
    return jnp.where(span > 0, (x - p.lo) / jnp.where(span > 0, span, 1.0), 0.5)


def _from_box(u, p: CMAParams):
    return p.lo + jnp.clip(u, 0.0, 1.0) * (p.hi - p.lo)


def init(key: jax.Array, p: CMAParams, pop_size: int) -> CMAState:
    """The first generation: uniform over the bounds (as the GA's), the search centred on the box."""
    n = p.lo.shape[0]
    pop = p.lo + jax.random.uniform(key, (pop_size, n)) * (p.hi - p.lo)
    dt = pop.dtype
    return CMAState(
        pop=pop,
        fit=jnp.full(pop_size, -jnp.inf, dt),
        best_x=pop[0],
        best_f=jnp.full((), -jnp.inf, dt),
        gen=jnp.zeros((), jnp.int32),
        mean=jnp.full(n, 0.5, dt),
        sigma=jnp.asarray(p.sigma0, dt),
        cov=jnp.eye(n, dtype=dt),
        p_sigma=jnp.zeros(n, dt),
        p_c=jnp.zeros(n, dt),
    )


def ask(key: jax.Array, st: CMAState, p: CMAParams) -> jax.Array:
    pop_size, n = st.pop.shape
    d2, b = jnp.linalg.eigh(st.cov)
    z = jax.random.normal(key, (pop_size, n), st.pop.dtype)
    y = (z * jnp.sqrt(jnp.maximum(d2, 1e-20))) @ b.T
    return _from_box(st.mean + st.sigma * y, p)


def tell(st: CMAState, x: jax.Array, f: jax.Array, p: CMAParams) -> CMAState:
    """Record the evaluated generation `x` (fitness `f`) and adapt the distribution. The first
    call (generation 0, uniform draws) only keeps the best and centres the mean on the best `mu`."""
    n = x.shape[1]
    w, mu_eff, c_s, d_s, c_c, c_1, c_mu, chi_n = _constants(n, p.mu)
    f = jnp.where(jnp.isfinite(f), f, -jnp.inf)
    order = jnp.argsort(-f)[: p.mu]
    i = order[0]
    better = f[i] > st.best_f
    u = _to_box(x[order], p)
    first = st.gen == 0
    y = (u - st.mean) / st.sigma  # (mu, n)
    y_w = w @ y
    d2, b = jnp.linalg.eigh(st.cov)
    inv_sqrt = (b / jnp.sqrt(jnp.maximum(d2, 1e-20))) @ b.T
    p_s = (1.0 - c_s) * st.p_sigma + jnp.sqrt(c_s * (2.0 - c_s) * mu_eff) * (inv_sqrt @ y_w)
    norm_ps = jnp.linalg.norm(p_s)
    h_s = norm_ps / jnp.sqrt(1.0 - (1.0 - c_s) ** (2.0 * st.gen)) < (1.4 + 2.0 / (n + 1.0)) * chi_n
    h_s = h_s.astype(x.dtype)
    p_c = (1.0 - c_c) * st.p_c + h_s * jnp.sqrt(c_c * (2.0 - c_c) * mu_eff) * y_w
    rank_mu = (y * w[:, None]).T @ y
    cov = (
        (1.0 - c_1 - c_mu) * st.cov
        + c_1 * (jnp.outer(p_c, p_c) + (1.0 - h_s) * c_c * (2.0 - c_c) * st.cov)
        + c_mu * rank_mu
    )
    sigma = st.sigma * jnp.exp((c_s / d_s) * (norm_ps / chi_n - 1.0))
    adapted = CMAState(
        pop=x,
        fit=f,
        best_x=jnp.where(better, x[i], st.best_x),
        best_f=jnp.where(better, f[i], st.best_f),
        gen=st.gen + 1,
        mean=st.mean + st.sigma * y_w,
        sigma=sigma,
        cov=0.5 * (cov + cov.T),
        p_sigma=p_s,
        p_c=p_c,
    )
    centred = CMAState(
        pop=x,
        fit=f,
        best_x=adapted.best_x,
        best_f=adapted.best_f,
        gen=st.gen + 1,
        mean=w @ u,
        sigma=st.sigma,
        cov=st.cov,
        p_sigma=st.p_sigma,
        p_c=st.p_c,
    )
    return jax.tree_util.tree_map(lambda a, c: jnp.where(first, c, a), adapted, centred)
