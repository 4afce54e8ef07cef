"""The search on the C engine (native_search.py) against the MJX search: the same fitness."""

import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.evaluation import analysis
from swing_mjx.measures import objectives
from swing_mjx.physics import simulate
from swing_mjx.search import kernel, native_search, problem, run


@pytest.fixture(scope="module")
def prob(cfg, su):
    return problem.make_problem(
        config.merge(cfg, {"optimiser": {"strategy": "ga", "population": 6, "generations": 2}}), su
    )


def test_the_c_engine_scores_a_population_as_mjx_does(prob, su, params):
    """The config's own swing (it hits the ball) and five others moved from it: fitness, penalty
    and Gx on the C engine (float64, mujoco.rollout, the measures from its sensors) as on MJX
    (float32, one compiled summary)."""
    x0 = analysis.config_member(prob)
    rng = np.random.default_rng(0)
    x = np.clip(x0 + rng.normal(0.0, 0.01, (6, x0.size)) * (np.arange(6) > 0)[:, None], prob.lo, prob.hi)
    fn, pn, gn = native_search.evaluate(prob, x)
    ball = simulate.ball_of(su, params)
    for i in range(6):
        timing, p = problem.member(prob, x[i], params)
        s = problem.summary_jit(su, timing, p, prob.ref)
        pens = objectives.penalties(s, ball, prob.cfg.penalty)
        # float64 against float32: 0.02 m/s, and 1 % of a penalty on top. A penalty is steep in
        # where and how the head meets the ball (a miss costs 100 m/s per m, and the face angle
        # is read at the crossing's instant), so float32's crossing moves it: on the default of
        # 2026-12-22 the config's own swing at this step (10.4 m/s of face, loft and miss penalty)
        # differs by 0.09 m/s, the five others by at most 0.04 on 28-231 m/s
        tol = 0.02 + 1e-2 * float(sum(pens.values()))
        assert fn[i] == pytest.approx(
            float(objectives.score(prob.objective, s, ball, prob.cfg.penalty)), abs=tol
        )
        assert pn[i] == pytest.approx(float(sum(pens.values())), abs=tol)
        assert gn[i] == pytest.approx(float(objectives.gx(s)), abs=0.01)
    assert gn[0] > 30  # the config's swing hits: the comparison covers an impact


def test_the_papers_ga_runs_on_the_c_engine(prob):
    res = run.optimise(prob, kern=kernel.build(prob, engine="native"), log=lambda s: None)
    hist = res.history
    assert hist.shape[0] == 3 and np.all(np.diff(hist[:, 1]) >= 0)
    again = native_search.evaluate(prob, res.best_x[None])[0][0]
    assert res.best_f == pytest.approx(float(again), abs=1e-4)


def test_rk4_rollout_scores_as_the_report_does(prob, params):
    """On RK4 (the reports' integrator) the rollout's sensors are the step's start, as the
    report's own C-engine trajectory samples it: the same fitness to float64 rounding."""
    import jax

    from swing_mjx.physics import controls, native

    rk = problem.make_problem(config.merge(prob.cfg, {"sim": {"integrator": "rk4", "dt": 0.0005}}))
    x0 = analysis.config_member(rk)
    f = native_search.evaluate(rk, x0[None])[0][0]
    c = controls.unravel(rk.objective.controls, x0)
    rows, _, _ = native.trajectory(rk.setup.built, rk.cfg, c, rk.setup.n_steps)
    g = simulate.geometry_of(rk.setup, params)
    s = jax.jit(simulate.summary_of_rows)(rows, g, rk.ref)
    ball = simulate.ball_of(rk.setup, params)
    assert f == pytest.approx(float(objectives.score(rk.objective, s, ball, rk.cfg.penalty)), abs=1e-4)


@pytest.mark.slow  # three whole searches timed: a benchmark, 39 s on 2 cores at 2 GHz
def test_bench_solve_times_three_searches_to_one_answer():
    from conftest import TINY

    from swing_mjx.studies import solve_bench

    cfg = config.load("configs/quick.toml", TINY + ["optimiser.generations=2"])
    res = solve_bench.solve(cfg, quick=False, log=lambda s: None, paper_budget=(8, 1))
    names = ("fast", "paper_native", "same_native")
    assert [res[k]["generations"] for k in names] == [3, 2, 3]  # the paper's GA at its own budget
    best = max(res[k]["answer"] for k in names)
    assert res["best_known"] == pytest.approx(best)
    winner = next(k for k in names if res[k]["answer"] == best)
    assert res[winner]["seconds_to_answer"] is not None  # the best-known's own search answered
    for k in names:
        assert (res[k]["seconds_to_answer"] is None) or 0 < res[k]["seconds_to_answer"] <= res[k]["wall_s"]
    t = {k: res[k]["seconds_to_answer"] for k in names}
    if t["fast"] and t["paper_native"]:
        assert res["ratio_time_to_solution"] == pytest.approx(t["paper_native"] / t["fast"])
    else:
        assert res["ratio_time_to_solution"] is None
    if t["fast"] and t["paper_native"] is None:
        assert res["ratio_time_to_solution_at_least"] == pytest.approx(
            res["paper_native"]["wall_s"] / t["fast"]
        )
    else:
        assert res["ratio_time_to_solution_at_least"] is None
    assert "ratio_time_to_solution" in solve_bench.format_solve(res)
    # the paper's search is the GA at its budget whatever the fast pipeline's strategy
    cma = config.merge(cfg, {"optimiser": {"strategy": "cmaes", "population": 16}})
    paper = solve_bench.paper_config(cma)
    assert (paper.optimiser.strategy, paper.optimiser.population, paper.optimiser.generations) == (
        "ga",
        512,
        100,
    )
    assert (paper.sim.dt, paper.sim.integrator, paper.optimiser.plateau_generations) == (0.0002, "euler", 0)


def test_bench_solve_on_the_c_engine_runs_fasts_search_once():
    """With `fast` on the C engine (the default), `same_native` is `fast`'s own search."""
    from conftest import TINY

    from swing_mjx.studies import solve_bench

    cfg = config.load("configs/quick.toml", TINY + ['optimiser.engine="native"', "optimiser.generations=1"])
    logged: list[str] = []
    res = solve_bench.solve(cfg, quick=False, log=logged.append, paper_budget=(8, 1))
    assert [s.split(":")[0] for s in logged if not s.startswith(" ")] == ["fast", "paper_native"]
    assert res["same_native"] == res["fast"] and res["fast"]["engine"] == "native"
    assert res["ratio_same_strategy"] in (None, 1.0)


def test_engine_registry_and_one_line_for_bad_engines(capsys):
    from conftest import TINY

    from swing_mjx import cli
    from swing_mjx.search import engines

    assert set(engines.ENGINES) == {"mjx", "native"}
    with pytest.raises(config.ConfigError, match="optimiser.engine: 'cuda' is not one of mjx, native"):
        engines.get("cuda")
    for cmd in ("optimise", "sweep"):
        # a sweep refuses the optimiser's budget keys it would not read: only the others
        tiny = [
            s
            for s in TINY
            if cmd == "optimise" or not s.startswith(("optimiser.population", "optimiser.generations"))
        ]
        sets = sum([["--set", s] for s in tiny], [])
        rc = cli.main([cmd, "configs/quick.toml"] + sets + ["--set", 'optimiser.engine="cuda"'])
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1 and "optimiser.engine: 'cuda' is not one of mjx, native" in err[0]
    assert [engines.get(name).traced for name in engines.ENGINES] == [True, False]


def test_optimise_on_the_c_engine_gives_the_mjx_search(tiny_cli_run, tmp_path, capsys):
    """`optimise` with optimiser.engine = "native" (the population on mujoco.rollout): the same
    generations, bests and reported optimum as the MJX run of the same config, to float32's
    rounding; its run directory as complete."""
    import json

    from conftest import TINY

    from swing_mjx import cli

    rc0, mjx_out, _, _ = tiny_cli_run
    out = tmp_path / "native"
    sets = sum([["--set", s] for s in TINY + ['optimiser.engine="native"']], [])
    rc = cli.main(["optimise", "configs/quick.toml", "--json", "--out", str(out)] + sets)
    capsys.readouterr()
    assert rc == rc0 == 0
    h_n = np.loadtxt(out / "history.csv", delimiter=",", skiprows=1)
    h_m = np.loadtxt(mjx_out / "history.csv", delimiter=",", skiprows=1)
    assert h_n.shape == h_m.shape
    assert np.allclose(h_n[:, 1:6], h_m[:, 1:6], atol=0.02)  # best, mean, worst, penalty, Gx
    b_n, b_m = (json.loads((d / "best.json").read_text()) for d in (out, mjx_out))
    assert b_n["report"]["fitness"] == pytest.approx(b_m["report"]["fitness"], abs=0.02)
    assert config.load(out / "config.toml").optimiser.engine == "native"
    assert sorted(p.name for p in mjx_out.iterdir()) == sorted(p.name for p in out.iterdir())


def test_a_seed_that_never_answers_counts_as_its_whole_budget():
    from swing_mjx.studies import solve_bench

    def run(answers, seconds):
        return {"engine": "native", "answer": np.array(answers), "elapsed_s": np.array(seconds)}

    runs = [run([38.0, 40.0, 40.2], [1.0, 2.0, 3.0]), run([37.0, 38.0], [5.0, 9.0]), run([40.1], [4.0])]
    r = solve_bench.pipeline_summary(runs, target=40.2, tol=0.1)
    assert r["seconds_to_answer"] == [3.0, None, 4.0]  # the first generation within 0.1 of 40.2
    assert r["seeds_answered"] == 2
    assert r["median_s_to_answer"] == 4.0  # of 3.0, 9.0 (never: its wall time) and 4.0
    assert r["wall_s"] == [3.0, 9.0, 4.0] and r["answer"] == [40.2, 38.0, 40.1]


@pytest.mark.slow
def test_bench_solve_over_seeds():
    from conftest import TINY

    from swing_mjx.studies import solve_bench

    cfg = config.load("configs/quick.toml", TINY + ["optimiser.generations=2"])
    res = solve_bench.solve_seeds(cfg, [0, 1], log=lambda s: None, paper_budget=(8, 1))
    assert res["seeds"] == [0, 1]
    last = max(a for k in solve_bench.PIPELINES for a in res[k]["answer"])
    assert res["best_known"] >= last - 1e-9  # the best of every generation of every search
    assert sum(res[k]["seeds_answered"] for k in solve_bench.PIPELINES) >= 1  # its own search did
    for k in solve_bench.PIPELINES:
        assert len(res[k]["seconds_to_answer"]) == 2
        for s, wall in zip(res[k]["seconds_to_answer"], res[k]["wall_s"]):
            assert s is None or 0 < s <= wall
    assert res["ratio_of_medians"] == pytest.approx(
        res["paper_native"]["median_s_to_answer"] / res["fast"]["median_s_to_answer"]
    )
    assert "answered" in solve_bench.format_solve_seeds(res)
