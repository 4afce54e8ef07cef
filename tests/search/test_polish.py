"""The polish of the search's best (polish.py): a local CMA-ES on functions whose top is known by
hand, on the C engine, and through the CLI into best.json and the report."""

import json
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import TINY

from swing_mjx import cli, config
from swing_mjx.search import native_search, polish, problem

BOX = SimpleNamespace(lo=np.zeros(3), hi=np.ones(3))  # all local_cmaes reads of a problem


def _sphere(top):
    return lambda x: -np.sum((np.asarray(x) - top) ** 2, axis=1)


def test_local_cmaes_climbs_a_sphere_to_its_top():
    top = np.array([0.3, 0.62, 0.45])
    out = polish.local_cmaes(BOX, np.full(3, 0.5), 80, 0.1, 8, log=lambda s: None, fitness=_sphere(top))
    assert np.allclose(out["x"], top, atol=1e-3)
    assert out["ga_fitness"] == pytest.approx(-np.sum((0.5 - top) ** 2))
    assert out["improved"] and out["gain"] == pytest.approx(out["fitness"] - out["ga_fitness"])
    assert len(out["history"]) == 81 and np.all(np.diff(out["history"]) >= 0)


def test_local_cmaes_keeps_the_start_where_nothing_is_better():
    x0 = np.array([0.2, 0.9, 0.5])
    out = polish.local_cmaes(BOX, x0, 5, 0.1, 8, log=lambda s: None, fitness=_sphere(x0))
    assert np.array_equal(out["x"], x0) and out["fitness"] == out["ga_fitness"] == 0.0
    assert not out["improved"] and out["gain"] == 0.0


def test_local_cmaes_stays_in_the_bounds_and_repeats_with_its_seed():
    # the top lies outside the box: the best is on its face, never past it
    top = np.array([1.4, 0.5, -0.3])
    runs = [
        polish.local_cmaes(BOX, np.full(3, 0.5), 30, 0.2, 8, seed, log=lambda s: None, fitness=_sphere(top))
        for seed in (3, 3, 4)
    ]
    for r in runs:
        assert np.all(r["x"] >= 0.0) and np.all(r["x"] <= 1.0)
        assert r["x"][0] > 0.95 and r["x"][2] < 0.05
    assert np.array_equal(runs[0]["x"], runs[1]["x"]) and not np.array_equal(runs[0]["x"], runs[2]["x"])


def test_local_cmaes_on_the_c_engine_returns_what_the_engine_scores():
    cfg = config.load("configs/quick.toml", TINY + ['optimiser.engine="native"'])
    prob = problem.make_problem(cfg)
    x0 = (np.asarray(prob.lo) + np.asarray(prob.hi)) / 2
    logged: list[str] = []
    out = polish.local_cmaes(prob, x0, 2, 0.1, 4, log=logged.append)
    again = native_search.evaluate(prob, out["x"][None])[0][0]
    assert out["fitness"] == pytest.approx(float(again), abs=1e-9) and out["fitness"] >= out["ga_fitness"]
    assert logged == [
        f"polish generation 2/2: best {out['fitness']:.3f} (the search's {out['ga_fitness']:.3f})"
    ]


def test_optimise_polishes_its_best_into_best_json_and_the_report(tmp_path, capsys):
    out = tmp_path / "run"
    sets = TINY + ['optimiser.engine="native"', "optimiser.polish_steps=2", "optimiser.polish_members=4"]
    args = ["optimise", "configs/quick.toml", "--out", str(out)] + sum([["--set", s] for s in sets], [])
    assert cli.main(args) == 0
    text = capsys.readouterr()
    best = json.loads((out / "best.json").read_text())
    pol = best["polish"]
    assert pol["method"] == "cmaes" and len(pol["history"]) == 3
    assert pol["ga_fitness"] == pytest.approx(best["ga_fitness"], abs=1e-6)  # the same swing, the same engine
    assert best["fitness"] == pytest.approx(max(pol["fitness"], best["ga_fitness"]), abs=1e-6)
    assert "polishing the search's best: a local CMA-ES, 4 members x 2 generations" in text.err
    assert f"polish (cmaes)     {pol['ga_fitness']:.3f} -> {pol['fitness']:.3f}" in text.out
    # a finished run continued: the same search, the same polish, the same optimum
    assert cli.main(args + ["--continue"]) == 0
    capsys.readouterr()
    assert json.loads((out / "best.json").read_text())["variables"] == best["variables"]


def test_a_bad_polish_setting_is_one_line(capsys):
    sets = sum([["--set", s] for s in TINY], [])
    for bad, words in (
        ('optimiser.polish_method="newton"', "optimiser.polish_method"),
        ("optimiser.polish_sigma=0", "optimiser.polish_sigma"),
        ("optimiser.polish_members=2", "optimiser.polish_members"),
    ):
        rc = cli.main(["optimise", "configs/quick.toml"] + sets + ["--set", bad])
        err = capsys.readouterr().err.strip().splitlines()
        assert rc == 2 and len(err) == 1 and words in err[0], err


def test_a_nan_member_is_never_the_polished_best():
    """Members past x0 = 0.5 score NaN (a diverged swing); the top of the rest is at x0 = 0.5."""
    top = np.array([0.9, 0.4, 0.6])

    def fitness(x):
        f = _sphere(top)(x)
        return np.where(np.asarray(x)[:, 0] > 0.5, np.nan, f)

    out = polish.local_cmaes(BOX, np.array([0.3, 0.5, 0.5]), 40, 0.1, 8, log=lambda s: None, fitness=fitness)
    assert np.isfinite(out["fitness"]) and out["x"][0] <= 0.5 and out["improved"]
    assert np.all(np.isfinite(out["history"]))


def test_a_polish_whose_step_collapses_stops_with_its_best():
    """On a sphere the local CMA-ES converges until its step falls below float32 (generation 354 at
    these settings, in 10 dimensions); the polish then stops, says so, and never hands the fitness
    a member that is not finite."""
    box = SimpleNamespace(lo=np.zeros(10), hi=np.ones(10))
    handed, lines = [], []

    def fitness(x):
        handed.append(bool(np.all(np.isfinite(x))))
        return _sphere(np.full(10, 0.31))(x)

    out = polish.local_cmaes(box, np.full(10, 0.3), 1000, 0.01, 32, log=lines.append, fitness=fitness)
    assert all(handed) and len(handed) < 1 + 1000  # the start, then fewer generations than asked
    assert any("collapsed" in line for line in lines)
    assert np.allclose(out["x"], 0.31, atol=1e-4) and out["improved"]
    assert len(out["history"]) == len(handed)


def _bowl(top, scale=10.0):
    """A 10-D bowl whose top, 0 at `top`, is known by hand; a start 0.15 away in every gene scores
    -2.25, about what a polish gains at most on the swing."""
    return lambda x: -scale * np.sum((np.asarray(x) - top) ** 2, axis=1)


def test_hansens_tests_end_the_polish_only_once_it_has_the_top():
    """With the config's stopping (Hansen's tests at cma_tol_fun 1e-3), the polish ends before its
    budget and within the tolerance of the known top, from every seed; a rule that stops at the
    first generation gaining less than 0.5 ends short of it, so the check can fail."""
    box = SimpleNamespace(lo=np.zeros(10), hi=np.ones(10))
    top = np.linspace(0.3, 0.7, 10)
    for seed in range(3):
        out = polish.local_cmaes(
            box, top + 0.15, 300, 0.1, 32, seed, log=lambda s: None, fitness=_bowl(top), tests=True
        )
        assert out["stopped"] in ("TolFun", "TolHistFun") and out["generations_run"] < 300
        assert out["fitness"] >= -1e-3, out
    eager = polish.local_cmaes(
        box, top + 0.15, 300, 0.1, 32, 0, log=lambda s: None, fitness=_bowl(top), patience=1, tol_fun=0.5
    )
    assert eager["stopped"].startswith("no gain") and eager["fitness"] < -0.1


def test_a_polish_started_at_the_top_stops_after_its_patience_and_keeps_the_start():
    box = SimpleNamespace(lo=np.zeros(10), hi=np.ones(10))
    top = np.linspace(0.3, 0.7, 10)
    lines: list[str] = []
    out = polish.local_cmaes(box, top, 300, 0.1, 32, log=lines.append, fitness=_bowl(top), patience=25)
    assert out["generations_run"] == 25 and out["stopped"] == "no gain above 0.001 in 25 generations"
    assert np.array_equal(out["x"], top) and not out["improved"]
    assert (
        lines[-1]
        == "polish stopped after generation 25/300: no gain above 0.001 in 25 generations (converged)"
    )


def test_without_its_tests_the_polish_spends_its_budget():
    """polish_tests false and no patience (validate.toml): no test is read, the budget runs."""
    box = SimpleNamespace(lo=np.zeros(10), hi=np.ones(10))
    top = np.linspace(0.3, 0.7, 10)
    out = polish.local_cmaes(box, top, 40, 0.1, 32, log=lambda s: None, fitness=_bowl(top))
    assert out["generations_run"] == 40 and out["stopped"] is None
