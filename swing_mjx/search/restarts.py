"""CMA-ES restarted side by side: `instances` independent CMA-ES searches (cmaes.py) share one
batched population, each restarting where Hansen's stopping tests say it has converged.

Not in MacKenzie & Sprigings (2009), who used a GA (ga.py, kept for replication). The default's landscape has several optima (experiments/2026-12-17_strategies/README.md): one
CMA-ES settles on one of them, and which one depends on the seed. Restarts are the classic remedy
(Auger & Hansen 2005, IPOP; Hansen 2009, BIPOP). Those grow the population at each restart, which
would change the evaluation's shape and recompile it; here the population's shape never changes.
The `P` members are `instances` groups of `lambda = P / instances`, one CMA-ES each (`vmap`). After
every generation each group's stopping tests (`cmaes.stops`) are read, and with `patience` > 0
`NoGain`: the group's best has not risen by more than `agree_tol` over its last `patience`
generations (its search has settled on an optimum to the run's own resolution, where Hansen's
tests at `tol_fun` would go on refining it: experiments/2026-12-25_stop_rule). A group where one
holds records its best (`finals`, the highest `FINALS` kept), counts the test that fired
(`restarts`, in `RESTART_TESTS` order) and starts again from a uniform mean at the initial step
(`cmaes.restarted`), drawn from the state's own key, so a run is a pure function of its seed and
resumes to the same result.

With `near_best_sigma` > 0 (`optimiser.restart_near_best_sigma`), the odd groups restart at the
best member seen, at that step, instead: a hop to the optima near the best, while the even groups
go on exploring the whole box (measured on the default's swing in
experiments/2026-12-22_restart_settings; off by default).

The run has converged (`stops`) on either of two tests, each off at 0:
- `Agreement`: `agree` searches have ended within `agree_tol` of the best seen, the same optimum
  found from independent starts. On the default's swing two searches agree on a 37.4 m/s basin
  that a later search beats by 1 m/s (experiments/2026-12-24_restarts_on_row3), so it is off there.
- `Stood`: `stood` searches that began after the best last rose by more than `agree_tol` have
  ended without raising it again: the best has held against that many fresh, independent
  searches. A search that began before the rise, the one that found the best among them, does not
  count. Measured over seeds 0-9 of the default in experiments/2026-12-25_stop_rule.
Maximises.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import jax
import jax.numpy as jnp

from . import cmaes

FINALS = 32  # the best ends of converged searches kept (the highest)
STOP_TESTS = ("Agreement", "Stood")
RESTART_TESTS = (*cmaes.STOP_TESTS, "NoGain")  # what restarts a search


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class RestartParams:
    cma: cmaes.CMAParams  # one group's CMA-ES (its lambda)
    agree_tol: jax.Array  # fitness units
    near_best_sigma: (
        jax.Array
    )  # the odd groups' restarts: at the best seen, this step (0: uniform, as the even)
    instances: int = field(default=4, metadata=dict(static=True))
    agree: int = field(default=2, metadata=dict(static=True))
    stood: int = field(default=0, metadata=dict(static=True))
    patience: int = field(default=0, metadata=dict(static=True))


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class RestartState:
    pop: jax.Array  # (P, n) the last generation, group by group
    fit: jax.Array  # (P,)
    best_x: jax.Array  # (n,) the best member of every search
    best_f: jax.Array
    gen: jax.Array
    key: jax.Array  # (2,) uint32, draws the restarts' means
    mean: jax.Array  # (K, n): each group's cmaes.CMAState field, with a leading group axis
    sigma: jax.Array  # (K,)
    cov: jax.Array  # (K, n, n)
    p_sigma: jax.Array  # (K, n)
    p_c: jax.Array  # (K, n)
    age: jax.Array  # (K,)
    recent_best: jax.Array  # (K, history)
    recent_median: jax.Array  # (K, history)
    search_best_x: jax.Array  # (K, n) each group's best since its last restart
    search_best_f: jax.Array  # (K,)
    restarts: jax.Array  # (len(RESTART_TESTS),) restarts, by the test that fired
    finals: jax.Array  # (FINALS,) the highest bests of converged searches, ascending
    rise_f: jax.Array  # the best when it last rose by more than agree_tol (`Stood`)
    rise_gen: jax.Array  # the generations told by then
    stood: jax.Array  # searches begun after that rise and ended since, none raising it
    search_rise_f: jax.Array  # (K,) each group's best when it last rose by more than agree_tol (`NoGain`)
    search_rise_age: jax.Array  # (K,) the group's age then


_GROUP_FIELDS = ("mean", "sigma", "cov", "p_sigma", "p_c", "age", "recent_best", "recent_median")


def params(
    lo,
    hi,
    sigma0: float,
    pop: int,
    instances: int,
    agree: int,
    agree_tol: float,
    tol_x: float,
    tol_fun: float,
    near_best_sigma: float = 0.0,
    stood: int = 0,
    patience: int = 0,
) -> RestartParams:
    cma = cmaes.params(lo, hi, sigma0, pop // instances, tol_x, tol_fun)
    return RestartParams(
        cma=cma,
        agree_tol=jnp.asarray(agree_tol),
        near_best_sigma=jnp.asarray(near_best_sigma),
        instances=instances,
        agree=agree,
        stood=stood,
        patience=patience,
    )


def _groups(st: RestartState, instances: int) -> cmaes.CMAState:
    """The groups' CMA-ES states, batched along a leading axis."""
    n = st.pop.shape[1]
    return cmaes.CMAState(
        pop=st.pop.reshape(instances, -1, n),
        fit=st.fit.reshape(instances, -1),
        best_x=st.search_best_x,
        best_f=st.search_best_f,
        gen=jnp.broadcast_to(st.gen, (instances,)),
        **{k: getattr(st, k) for k in _GROUP_FIELDS},
    )


def _with_groups(st: RestartState, g: cmaes.CMAState, **changes) -> RestartState:
    fields = {k: getattr(g, k) for k in _GROUP_FIELDS}
    return RestartState(
        **{
            **{k: getattr(st, k) for k in RestartState.__dataclass_fields__},
            **fields,
            "search_best_x": g.best_x,
            "search_best_f": g.best_f,
            **changes,
        }
    )


def init(key: jax.Array, params: RestartParams, pop_size: int) -> RestartState:
    """The first generation: uniform over the bounds, every group's own draws (cmaes.init)."""
    k_init, k_state = jax.random.split(key)
    keys = jax.random.split(k_init, params.instances)
    g = jax.vmap(lambda k: cmaes.init(k, params.cma, pop_size // params.instances))(keys)
    n = g.pop.shape[-1]
    dt = g.pop.dtype
    return RestartState(
        pop=g.pop.reshape(pop_size, n),
        fit=g.fit.reshape(pop_size),
        best_x=g.pop[0, 0],
        best_f=jnp.full((), -jnp.inf, dt),
        gen=jnp.zeros((), jnp.int32),
        key=k_state,
        **{k: getattr(g, k) for k in _GROUP_FIELDS},
        search_best_x=g.best_x,
        search_best_f=g.best_f,
        restarts=jnp.zeros(len(RESTART_TESTS), jnp.int32),
        finals=jnp.full(FINALS, -jnp.inf, dt),
        rise_f=jnp.full((), -jnp.inf, dt),
        rise_gen=jnp.zeros((), jnp.int32),
        stood=jnp.zeros((), jnp.int32),
        search_rise_f=jnp.full((params.instances,), -jnp.inf, dt),
        search_rise_age=jnp.zeros((params.instances,), jnp.int32),
    )


def ask(key: jax.Array, state: RestartState, params: RestartParams) -> jax.Array:
    g = _groups(state, params.instances)
    x = jax.vmap(cmaes.ask, in_axes=(0, 0, None))(jax.random.split(key, params.instances), g, params.cma)
    return x.reshape(state.pop.shape)


def _where_groups(done: jax.Array, fresh: cmaes.CMAState, told: cmaes.CMAState) -> cmaes.CMAState:
    def pick(a, b):
        return jnp.where(done.reshape(done.shape + (1,) * (a.ndim - 1)), a, b)

    return jax.tree_util.tree_map(pick, fresh, told)


def _fresh_groups(told: cmaes.CMAState, keys: jax.Array, best_x: jax.Array, params: RestartParams):
    """Every group's fresh search, should it restart: from a uniform mean at the initial step, or
    for the odd groups where `near_best_sigma` > 0, at the best member seen at that step (a hop
    to the optima near the best, while the even groups keep exploring the whole box)."""
    uniform = jax.vmap(cmaes.restarted, in_axes=(0, 0, None))(told, keys, params.cma)
    near = jax.vmap(cmaes.restarted_at, in_axes=(0, None, None, None))(
        told, cmaes.to_box(best_x, params.cma), params.near_best_sigma, params.cma
    )
    odd = (jnp.arange(params.instances) % 2 == 1) & (params.near_best_sigma > 0)
    return _where_groups(odd, near, uniform)


def _rise(best: jax.Array, rise_f: jax.Array, rise_at: jax.Array, now: jax.Array, tol: jax.Array):
    """Where `best` has risen by more than `tol` above `rise_f` (the best at its last rise): that
    mask, and the rise's best and time (`now`) kept where it has, the old ones elsewhere."""
    rose = best > rise_f + tol
    return rose, jnp.where(rose, best, rise_f), jnp.where(rose, now, rise_at)


def _no_gain(state: RestartState, told: cmaes.CMAState, params: RestartParams):
    """`NoGain` for every group (K,), and each group's best and age at its last rise."""
    _, rise_f, rise_age = _rise(
        told.best_f, state.search_rise_f, state.search_rise_age, told.age, params.agree_tol
    )
    settled = (params.patience > 0) & (told.age - rise_age >= params.patience) & (told.age >= params.cma.flat)
    return settled, rise_f, rise_age


def _stood(
    state: RestartState, best_f: jax.Array, gen: jax.Array, done: jax.Array, age: jax.Array, tol
) -> dict:
    """`Stood`'s fields after a generation: the best's last rise, and the searches ended since that
    began after it (`age` generations before `gen`, their last)."""
    rose, rise_f, rise_gen = _rise(best_f, state.rise_f, state.rise_gen, gen, tol)
    fresh_ended = done & (gen - age + 1 > rise_gen)
    stood = jnp.where(rose, 0, state.stood) + jnp.sum(fresh_ended)
    return {"rise_f": rise_f, "rise_gen": rise_gen, "stood": stood.astype(state.stood.dtype)}


def tell(state: RestartState, x: jax.Array, f: jax.Array, params: RestartParams) -> RestartState:
    """Every group's CMA-ES told its share of `x`, `f`; groups whose stopping tests hold restart."""
    f = jnp.where(jnp.isfinite(f), f, -jnp.inf)
    g = _groups(state, params.instances)
    n = x.shape[1]
    told = jax.vmap(cmaes.tell, in_axes=(0, 0, 0, None))(
        g, x.reshape(params.instances, -1, n), f.reshape(params.instances, -1), params.cma
    )
    hansen = jax.vmap(cmaes.stops, in_axes=(0, None))(told, params.cma)  # (K, tests)
    no_gain, s_rise_f, s_rise_age = _no_gain(state, told, params)
    fired = jnp.concatenate([hansen, no_gain[:, None]], axis=1)  # RESTART_TESTS
    done = jnp.any(fired, axis=1)
    first = jax.nn.one_hot(jnp.argmax(fired, axis=1), fired.shape[1], dtype=jnp.int32)
    restarts = state.restarts + jnp.sum(first * done[:, None], axis=0)
    ended = jnp.where(done, told.best_f, -jnp.inf)
    finals = jnp.sort(jnp.concatenate([state.finals, ended]))[-FINALS:]
    key, *keys = jax.random.split(state.key, params.instances + 1)
    fresh = _fresh_groups(told, jnp.stack(keys), state.best_x, params)
    i = jnp.argmax(f)
    better = f[i] > state.best_f
    best_f = jnp.where(better, f[i], state.best_f)
    gen = state.gen + 1
    return _with_groups(
        state,
        _where_groups(done, fresh, told),
        pop=x,
        fit=f,
        best_x=jnp.where(better, x[i], state.best_x),
        best_f=best_f,
        gen=gen,
        key=key,
        restarts=restarts,
        finals=finals,
        **_stood(state, best_f, gen, done, told.age, params.agree_tol),
        search_rise_f=jnp.where(done, -jnp.inf, s_rise_f),
        search_rise_age=jnp.where(done, 0, s_rise_age),
    )


def stops(state: RestartState, params: RestartParams) -> jax.Array:
    """`Agreement`: `agree` searches ended within `agree_tol` of the best seen; `Stood`: `stood`
    searches begun after the best's last rise have ended below it (module docstring). A test whose
    count is 0 never holds; with both 0 the run spends its whole budget."""
    agreeing = jnp.sum(state.finals >= state.best_f - params.agree_tol)
    agreed = (params.agree > 0) & (agreeing >= params.agree)
    held = (params.stood > 0) & (state.stood >= params.stood)
    return jnp.stack([agreed, held]) & jnp.isfinite(state.best_f)
