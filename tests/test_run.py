"""Optimisation runs end to end on a tiny problem: determinism, resume, files; the simulate CLI."""

import csv
import json

import numpy as np
import pytest

from swing_mjx import cli, config, run

TINY = [
    "sim.horizon=0.3",
    "sim.dt=0.0005",
    "optimiser.population=8",
    "optimiser.generations=4",
    "optimiser.checkpoint_every=2",
]


@pytest.fixture(scope="module")
def tiny():
    cfg = config.load("configs/quick.toml", TINY)
    prob = run.make_problem(cfg)
    return cfg, prob, run.make_steps(prob)


def test_same_seed_same_result_and_resume_equals_uninterrupted(tiny, tmp_path):
    cfg, prob, steps = tiny
    a = run.optimise(prob, tmp_path / "a", step_fns=steps, log=lambda s: None)
    b = run.optimise(prob, tmp_path / "b", step_fns=steps, log=lambda s: None)
    assert np.array_equal(a["best_x"], b["best_x"]) and a["best_f"] == b["best_f"]
    # "kill" a run after generation 2 (its last checkpoint), then resume it
    run.optimise(prob, tmp_path / "c", step_fns=steps, log=lambda s: None, stop_after=2)
    c = run.optimise(prob, tmp_path / "c", resume=True, step_fns=steps, log=lambda s: None)
    assert np.array_equal(a["best_x"], c["best_x"]) and a["best_f"] == c["best_f"]
    assert np.array_equal(np.asarray(a["state"].pop), np.asarray(c["state"].pop))
    assert np.array_equal(a["history"][:, :6], c["history"][:, :6])
    best = a["history"][:, 1]
    assert np.all(np.diff(best) >= 0)


def test_optimise_cli_writes_run_directory(tmp_path, capsys):
    out = tmp_path / "run"
    args = ["optimise", "configs/quick.toml", "--out", str(out)] + sum([["--set", s] for s in TINY], [])
    assert cli.main(args) == 0
    for name in (
        "config.toml",
        "history.csv",
        "best.json",
        "trajectory.npz",
        "checkpoint.npz",
        "fig7_angles_velocity_torques.png",
        "fig8_swing_plane.png",
        "fig9_shaft_deflection.png",
        "strobe.png",
        "convergence.png",
        "speed_sources.png",
    ):
        assert (out / name).exists(), name
    rows = list(csv.DictReader(open(out / "history.csv")))
    assert [int(r["generation"]) for r in rows] == [0, 1, 2, 3, 4]
    best = [float(r["best"]) for r in rows]
    assert all(b2 >= b1 for b1, b2 in zip(best, best[1:]))
    assert config.load(out / "config.toml") == config.load("configs/quick.toml", TINY)
    res = json.loads((out / "best.json").read_text())
    assert set(res["variables"]) >= {"onset_torso", "duration_wrist"}
    rep = res["report"]
    if rep["impact"]:
        split = rep["velocity_contribution_mps"]
        assert set(split) == {"torso", "shoulder", "arm", "wrist", "shaft"}
        total = np.sum([split[k] for k in split], axis=0)
        assert total == pytest.approx(rep["clubhead_velocity_mps"], abs=0.02)  # C (float64) vs MJX
    assert set(rep["generator_work_j"]) == {"torso", "shoulder", "arm", "wrist"}
    assert str(out) in capsys.readouterr().out


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    """`simulate --json --out` on the default config, in this process: (report, out dir)."""
    import contextlib
    import io

    out = tmp_path_factory.mktemp("sim")
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert cli.main(["simulate", "configs/paper.toml", "--json", "--out", str(out)]) == 0
    return json.loads(buf.getvalue()), out


def test_simulate_cli_json_and_out(simulated):
    r, out = simulated
    for k in (
        "impact_time_s",
        "clubhead_velocity_mps",
        "peak_torque_nm",
        "shaft_deflection_cm",
        "swing_plane_deg",
        "face_angle_deg",
        "dynamic_loft_deg",
    ):
        assert k in r
    assert r["impact"] and 0.1 < r["impact_time_s"] < 0.4
    vx, vy, vz = r["clubhead_velocity_mps"]
    assert 20 < vx < 60  # tens of m/s, toward the target
    assert set(r["peak_torque_nm"]) == {"torso", "shoulder", "arm", "wrist"}
    assert set(r["shaft_deflection_cm"]) == {"toe_max", "toe_at_impact", "lead_lag_min", "lead_at_impact"}
    split = np.array(list(r["velocity_contribution_mps"].values()))
    assert split.shape == (5, 3) and split.sum(axis=0) == pytest.approx([vx, vy, vz], abs=0.02)
    assert r["address"]["hub_height_m"] > 1.0 and len(r["address"]["ball_m"]) == 3
    for name in (
        "config.toml",
        "summary.json",
        "trajectory.npz",
        "strobe.png",
        "fig9_shaft_deflection.png",
        "speed_sources.png",
    ):
        assert (out / name).exists(), name
    z = np.load(out / "trajectory.npz")
    assert z["samples"].shape[1] == len(z["columns"])


@pytest.mark.slow
def test_gradient_polish_never_returns_worse(tiny):
    from swing_mjx import polish

    cfg, prob, steps = tiny
    a = run.optimise(prob, None, step_fns=steps, log=lambda s: None)
    res = polish.polish(prob, a["best_x"], 2, 0.001, log=lambda s: None)
    assert res["fitness"] >= res["ga_fitness"] == pytest.approx(a["best_f"], abs=1e-4)
    assert np.all(res["x"] >= prob.lo) and np.all(res["x"] <= prob.hi)


def test_simulate_json_stdout_is_one_json_object(simulated):
    """In a fresh process (MJX's import notices must not reach stdout), the same report."""
    import subprocess
    import sys

    out = subprocess.run(
        [
            sys.executable,
            "-m",
            "swing_mjx",
            "simulate",
            "configs/paper.toml",
            "--json",
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    r = json.loads(out.stdout)
    assert r == simulated[0]
