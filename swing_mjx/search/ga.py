"""A real-coded evolutionary algorithm in JAX, in the spirit of Michalewicz (1996).

MacKenzie & Sprigings (2009) optimised with "an evolutionary algorithm approach, as generally
expressed in theory by Michalewicz"; population size and generations are not given. Here:
bounded real variables, elitism, tournament selection, blend (arithmetical) crossover and
Michalewicz's non-uniform mutation, whose step shrinks as `(1 - g/G)^b` over the generations.

Explicit state in and out, PRNG key first (`init`, `ask`, `tell`), so a run is a pure function of
its seed; maximises. Non-finite fitness is replaced by `-inf` before it can be selected.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import jax
import jax.numpy as jnp


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class GAParams:
    lo: jax.Array  # (n,) lower bounds
    hi: jax.Array  # (n,) upper bounds
    crossover_rate: jax.Array
    mutation_rate: jax.Array  # per-gene probability
    mutation_decay: jax.Array  # b in (1 - g/G)^b
    generations: jax.Array  # G, for the decay
    spread_tol: jax.Array = 0.0  # Spread: converged below this spread (fraction of each range; 0 off)
    elite: int = field(default=2, metadata=dict(static=True))
    tournament: int = field(default=3, metadata=dict(static=True))


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class GAState:
    pop: jax.Array  # (P, n) members of the current generation
    fit: jax.Array  # (P,) their fitness (-inf before evaluation)
    best_x: jax.Array  # (n,) best member seen
    best_f: jax.Array  # its fitness
    gen: jax.Array  # generations told so far


def init(key: jax.Array, params: GAParams, pop_size: int) -> GAState:
    n = params.lo.shape[0]
    pop = params.lo + jax.random.uniform(key, (pop_size, n)) * (params.hi - params.lo)
    # strongly typed like the states `tell` returns, so a jitted step sees one signature
    return GAState(
        pop=pop,
        fit=jnp.full(pop_size, -jnp.inf, pop.dtype),
        best_x=pop[0],
        best_f=jnp.full((), -jnp.inf, pop.dtype),
        gen=jnp.zeros((), jnp.int32),
    )


def _tournament(key: jax.Array, fit: jax.Array, k: int, n: int) -> jax.Array:
    idx = jax.random.randint(key, (n, k), 0, fit.shape[0])
    return jnp.take_along_axis(idx, jnp.argmax(fit[idx], axis=1)[:, None], axis=1)[:, 0]


def ask(key: jax.Array, state: GAState, params: GAParams) -> jax.Array:
    """The next generation's members: elites, then children of tournament-selected parents."""
    p_size, n = state.pop.shape
    k_sel, k_cx, k_a, k_mut, k_dir, k_r = jax.random.split(key, 6)
    fit = jnp.where(jnp.isfinite(state.fit), state.fit, -jnp.inf)
    parents = _tournament(k_sel, fit, params.tournament, 2 * p_size).reshape(p_size, 2)
    p1, p2 = state.pop[parents[:, 0]], state.pop[parents[:, 1]]
    a = jax.random.uniform(k_a, (p_size, n), minval=-0.25, maxval=1.25)
    do_cx = jax.random.uniform(k_cx, (p_size, 1)) < params.crossover_rate
    child = jnp.where(do_cx, a * p1 + (1 - a) * p2, p1)
    child = jnp.clip(child, params.lo, params.hi)
    # non-uniform mutation: delta(y) = y (1 - r^((1 - g/G)^b)), toward either bound
    frac = jnp.clip(1.0 - state.gen / params.generations, 0.0, 1.0) ** params.mutation_decay
    r = jax.random.uniform(k_r, (p_size, n))
    shrink = 1.0 - r**frac
    up = jax.random.bernoulli(k_dir, 0.5, (p_size, n))
    mutated = jnp.where(up, child + (params.hi - child) * shrink, child - (child - params.lo) * shrink)
    do_mut = jax.random.uniform(k_mut, (p_size, n)) < params.mutation_rate
    child = jnp.where(do_mut, mutated, child)
    if params.elite:
        top = jnp.argsort(-fit)[: params.elite]
        child = child.at[: params.elite].set(state.pop[top])
    return child


STOP_TESTS = ("Spread",)


def stops(state: GAState, params: GAParams) -> jax.Array:
    """`Spread`: every variable's standard deviation over the generation below `spread_tol` of its
    range (variables held fixed, with no range, aside): the population has collapsed onto one
    point, and the mutation no longer moves it far enough to find another."""
    span = params.hi - params.lo
    spread = jnp.where(span > 0, jnp.std(state.pop, axis=0) / jnp.where(span > 0, span, 1.0), 0.0)
    return jnp.stack([(params.spread_tol > 0) & (jnp.max(spread) < params.spread_tol) & (state.gen > 1)])


def tell(state: GAState, x: jax.Array, f: jax.Array) -> GAState:
    """Record the evaluated generation `x` with fitness `f`; keep the best seen."""
    f = jnp.where(jnp.isfinite(f), f, -jnp.inf)
    i = jnp.argmax(f)
    better = f[i] > state.best_f
    return GAState(
        pop=x,
        fit=f,
        best_x=jnp.where(better, x[i], state.best_x),
        best_f=jnp.where(better, f[i], state.best_f),
        gen=state.gen + 1,
    )
