"""CMA-ES (cmaes.py) on functions with known optima; the strategy registry."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.search import cmaes, strategies


def run(f, n, pop, gens, seed=0, lo=-5.0, hi=5.0, sigma0=0.3):
    p = cmaes.params(jnp.full(n, lo), jnp.full(n, hi), sigma0, pop)
    key = jax.random.PRNGKey(seed)
    s = cmaes.init(key, p, pop)
    s = cmaes.tell(s, s.pop, f(s.pop), p)

    @jax.jit
    def step(k, s):
        x = cmaes.ask(k, s, p)
        return cmaes.tell(s, x, f(x), p)

    best = []
    for g in range(gens):
        s = step(jax.random.fold_in(key, g), s)
        best.append(float(s.best_f))
    return s, np.asarray(best)


OPT = jnp.array([1.0, -2.0, 3.0, 0.5, -4.0, 2.5])


def test_sphere_to_machine_precision():
    s, best = run(lambda x: -jnp.sum((x - OPT) ** 2, axis=1), 6, 24, 200)
    assert np.allclose(s.best_x, OPT, atol=1e-5)
    assert np.all(np.diff(best) >= 0)


def test_rotated_ill_conditioned_ellipsoid():
    """Axis ratio 1000 in a rotated frame: a covariance that does not learn the frame stalls."""
    q, _ = np.linalg.qr(np.random.default_rng(1).normal(size=(6, 6)))
    scale = jnp.asarray(1000.0 ** (np.arange(6) / 5))
    rot = jnp.asarray(q)

    def ellipsoid(x):
        return -jnp.sum(((x - OPT) @ rot * scale) ** 2, axis=1)

    s, _ = run(ellipsoid, 6, 24, 300)
    assert float(s.best_f) > -1e-8
    d2 = np.linalg.eigvalsh(np.asarray(s.cov))
    assert d2.max() / d2.min() > 1e4  # it learned the conditioning (1000^2 in variance)


def test_bounds_respected_and_optimum_on_the_bound():
    s, _ = run(lambda x: jnp.sum(x, axis=1), 4, 16, 60)
    assert np.allclose(s.best_x, 5.0)
    assert float(jnp.min(s.pop)) >= -5.0 and float(jnp.max(s.pop)) <= 5.0


def test_nan_members_never_become_best():
    def f(x):
        v = -jnp.sum((x - OPT[:4]) ** 2, axis=1)
        return jnp.where(x[:, 0] > 2.0, jnp.nan, v)

    s, _ = run(f, 4, 16, 80)
    assert np.isfinite(float(s.best_f)) and float(s.best_x[0]) <= 2.0
    assert np.allclose(s.best_x, OPT[:4], atol=1e-3)


def test_registry_names_and_one_line_for_an_unknown_strategy():
    assert set(strategies.STRATEGIES) == {"ga", "cmaes", "restarts"}
    with pytest.raises(
        config.ConfigError, match="optimiser.strategy: 'pso' is not one of ga, cmaes, restarts"
    ):
        strategies.get("pso")
    opt = config.Optimiser(population=8, restart_instances=2)
    for s in strategies.STRATEGIES.values():
        fields = {f for f in s.state_type.__dataclass_fields__}
        assert fields == set(s.shapes(opt, 3))
        gp = s.make_params(opt, np.zeros(3), np.ones(3))
        st = s.init(jax.random.PRNGKey(0), gp, 8)
        assert {k: tuple(np.shape(getattr(st, k))) for k in fields} == s.shapes(opt, 3)
        assert s.stops(st, gp).shape == (len(s.tests),)


def test_fixed_onsets_are_held_by_both_strategies():
    """optimiser.onset_fixed collapses the onsets' bounds: the GA and CMA-ES never move them."""
    from swing_mjx.measures import objectives
    from swing_mjx.physics import controls

    cfg = config.load(overrides=["optimiser.onset_fixed=[0.0, 0.07, 0.17, 0.16]", "optimiser.population=16"])
    obj = objectives.get("speed")
    lo, hi = controls.bounds(obj.controls, cfg.optimiser)
    on = controls.unravel(obj.controls, np.stack([lo, hi])).onset
    assert np.allclose(on, [[0.0, 0.07, 0.17, 0.16]] * 2)
    free = hi > lo
    for name in ("ga", "cmaes"):
        st = strategies.get(name)
        p = st.make_params(cfg.optimiser, jnp.asarray(lo), jnp.asarray(hi))
        s = st.init(jax.random.PRNGKey(0), p, 16)
        f = lambda x: -jnp.sum((x - jnp.asarray(hi)) ** 2, axis=1)  # noqa: E731
        s = st.tell(s, s.pop, f(s.pop), p)
        for g in range(5):
            x = st.ask(jax.random.PRNGKey(g + 1), s, p)
            assert np.allclose(np.asarray(x)[:, ~free], lo[~free]) and np.all(np.isfinite(x))
            s = st.tell(s, x, f(x), p)
    with pytest.raises(config.ConfigError, match="onset_fixed"):
        config.load(overrides=["optimiser.onset_fixed=[0.0, 0.07]"])


def test_one_gene_held_the_others_searched():
    """-1 in onset_fixed / duration_fixed leaves that gene on its bounds; any other negative is
    one clear line."""
    from swing_mjx.measures import objectives
    from swing_mjx.physics import controls

    cfg = config.load(
        overrides=["optimiser.onset_fixed=[0, -1, -1, -1]", "optimiser.duration_fixed=[-1, -1, -1, 0]"]
    )
    lo, hi = controls.bounds(objectives.get("speed").controls, cfg.optimiser)
    assert np.allclose(lo, 0.0)
    assert np.allclose(hi, [0.0, 0.25, 0.25, 0.25, 0.4, 0.4, 0.4, 0.0])
    with pytest.raises(config.ConfigError, match="duration_fixed"):
        config.load(overrides=["optimiser.duration_fixed=[0.1, -2, -1, -1]"])
