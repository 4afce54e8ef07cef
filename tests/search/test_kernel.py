"""The search kernel (search/kernel.py) and the one run loop (search/run.py) that `optimise`, a
sweep's groups and the readings share: a group's point is the search `optimise` runs on its
config, it stops on the strategy's own tests as `optimise` does, and a stopped point is frozen
while the others go on. On the C engine: nothing to compile but the strategy's small steps."""

import json
from pathlib import Path

import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.measures import objectives
from swing_mjx.search import engines, kernel, native_search, problem, run
from swing_mjx.studies.sweeps import points, search, study

PKG = Path(__file__).resolve().parents[2] / "swing_mjx"
SMALL = [
    "sim.horizon=0.3",
    "sim.dt=0.0005",
    'sim.integrator="euler"',
    'optimiser.engine="native"',
    "optimiser.population=8",
    "optimiser.polish_steps=0",
]
# CMA-ES with a TolFun so wide that Hansen's test holds after its first generations
HANSEN = [*SMALL, 'optimiser.strategy="cmaes"', "optimiser.generations=40", "optimiser.cma_tol_fun=1e6"]


def _group(cfg: config.Config, scales: tuple[float, ...]) -> kernel.Kernel:
    """A group of `cfg`'s points at these `timing.tm_scale`s, on the C engine (each its own problem)."""
    cfgs = [points.point_config(cfg, {"timing.tm_scale": s}) for s in scales]
    probs = tuple(problem.make_problem(c) for c in cfgs)
    bases = points.stack([points.params_of(c, p.setup.built, False) for c, p in zip(cfgs, probs)])
    return search.group_kernel(problem.make_problem(cfg), bases, [f"s{s}" for s in scales], probs)


def test_the_strategy_registry_is_read_in_one_place_and_no_private_jax():
    readers = sorted(
        p.relative_to(PKG).as_posix() for p in PKG.rglob("*.py") if "strategies.get(" in p.read_text()
    )
    assert readers == ["search/kernel.py"]
    assert not [p for p in PKG.rglob("*.py") if "_cache_size" in p.read_text()]


def test_a_cmaes_group_stops_on_hansens_tests_as_optimise_does():
    """The same config alone (`optimise`) and as the first point of a group: the same generation,
    the same test, the same best; the group's second point (another tm_scale) stops on its own."""
    cfg = config.load("configs/quick.toml", HANSEN)
    alone = run.optimise(problem.make_problem(cfg), log=lambda s: None)
    assert alone.stopped == "TolFun" and alone.generations_run < 40
    lines: list[str] = []
    first, second = search.optimise_group(_group(cfg, (1.0, 0.8)), log=lines.append)
    assert first.stopped == "TolFun" and first.generations_run == alone.generations_run
    assert first.best_f == alone.best_f and np.array_equal(first.best_x, alone.best_x)
    assert second.stopped == "TolFun" and any(line.startswith("  point s0.8: converged") for line in lines)


def test_a_stopped_point_is_frozen_while_the_others_go_on():
    """A point whose test holds keeps its state (its generation count stops); the other point's
    search, with no test that holds, runs the whole budget, its history a row a generation."""
    cfg = config.load("configs/quick.toml", HANSEN)
    kern = _group(cfg, (1.0, 0.8))
    wide, narrow = [config.merge(cfg, {"optimiser": {"cma_tol_fun": t}}) for t in (1e6, 1e-12)]
    # the tests read the kernel's own params: give the second point a TolFun it cannot meet
    res = run.search(_mixed(kern, wide, narrow), log=lambda s: None)
    assert res[0].stopped == "TolFun" and res[1].stopped == "generations"
    assert len(res[1].history) == 41 and int(res[1].state.gen) == 41
    assert int(res[0].state.gen) == res[0].generations_run + 1 < 41


def _mixed(kern: kernel.Kernel, wide: config.Config, narrow: config.Config) -> kernel.Kernel:
    """`kern` whose convergence tests read `wide`'s params for its first point, `narrow`'s for the
    second (the rest of the search unchanged)."""
    import dataclasses

    import jax
    import jax.numpy as jnp

    s, p = kern.strategy, kern.prob
    gp_w, gp_n = (s.make_params(c.optimiser, p.lo, p.hi) for c in (wide, narrow))

    def fired(st):
        one = lambda i, gp: s.stops(jax.tree_util.tree_map(lambda a: a[i], st), gp)  # noqa: E731
        return jnp.stack([one(0, gp_w), one(1, gp_n)])

    return dataclasses.replace(kern, fired=fired)


def test_a_sweep_of_one_point_ends_where_optimise_does(tmp_path):
    """`sweep` on the config's engine (the C engine here) with one point: the point's search
    fitness and genes are `optimise`'s at the same config, seed and budget."""
    sets = [*SMALL, "sweep.generations=3", "sweep.population=8", 'sweep.grid=["timing.tm_scale=1.0"]']
    cfg = config.load("configs/quick.toml", sets)
    lines: list[str] = []
    assert study.run_sweep(cfg, tmp_path / "s", quick=False, log=lines.append) == 0
    assert any("on optimiser.engine 'native'" in line for line in lines)
    point = json.loads((tmp_path / "s" / "points" / "000.json").read_text())
    same = config.merge(cfg, {"optimiser": {"generations": 3, "population": 8}})
    alone = run.optimise(problem.make_problem(same), log=lambda s: None)
    assert point["fitness"] == pytest.approx(alone.best_f, abs=0)
    assert np.array_equal(np.asarray(list(point["variables"].values()), np.float32), alone.best_x)


def test_a_group_on_mjx_and_one_on_the_c_engine_read_their_own_inputs():
    """MJX reads the points' stacked Params, the C engine each point's own problem: a kernel
    names the engine it was built for, and the C engine's group has a problem per point."""
    cfg = config.load("configs/quick.toml", SMALL)
    kern = _group(cfg, (1.0, 1.1))
    assert kern.engine.name == "native" and len(kern.points.problems) == 2
    mjx = kernel.build(kern.prob, kern.points, engine="mjx")
    assert mjx.engine.traced and float(mjx.points.bases.tm_scale[1]) == pytest.approx(1.1)


@pytest.mark.parametrize("engine", sorted(engines.ENGINES))
def test_every_engine_runs_the_same_search_loop(engine):
    """The engine registry's contract: each engine's kernel steps a tiny problem through the one
    loop to a finite best, its state told once a generation, and names itself."""
    cfg = config.load("configs/quick.toml", [*SMALL, "optimiser.generations=1"])
    kern = kernel.build(problem.make_problem(cfg), engine=engine)
    res = run.optimise(kern.prob, kern=kern, log=lambda s: None)
    assert kern.engine.name == engine and kern.engine.traced == (engine == "mjx")
    assert np.isfinite(res.best_f) and int(res.state.gen) == 2 and len(res.history) == 2
    assert res.best_f == pytest.approx(float(np.max(res.history[:, 1])))


@pytest.mark.parametrize("name", sorted(objectives.OBJECTIVES))
def test_every_objective_scores_the_configs_swing(name):
    """The objective registry's contract: each objective's problem scores the config's own swing
    on the C engine to a finite fitness, with one gene a control."""
    sets = [*SMALL, f'optimiser.objective="{name}"']
    if objectives.get(name).uses_golfer:
        sets.append('golfer.csv="configs/golfer_example.csv"')
    prob = problem.make_problem(config.load("configs/quick.toml", sets))
    x = (prob.lo + prob.hi) / 2
    f, pen, gx = native_search.evaluate(prob, x[None])
    assert np.isfinite(f[0]) and f[0] > objectives.WORST / 2 and len(prob.names) == len(x)
