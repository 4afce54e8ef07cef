"""Optimisation runs end to end on a tiny problem: determinism, resume, files; the simulate CLI."""

import csv
import json
import time

import numpy as np
import pytest
from conftest import TINY

from swing_mjx import cli, config, rundir, runtime
from swing_mjx.evaluation import summary
from swing_mjx.search import checkpoints, kernel, problem, run, stopping


@pytest.fixture(scope="module")
def tiny():
    cfg = config.load("configs/quick.toml", TINY)
    prob = problem.make_problem(cfg)
    return cfg, prob, kernel.build(prob, engine="mjx").warm()  # shared: compiled by its first user


def test_same_seed_same_result_and_resume_equals_uninterrupted(tiny, tmp_path):
    cfg, prob, steps = tiny
    a = run.optimise(prob, tmp_path / "a", kern=steps, log=lambda s: None)
    # "kill" a run after generation 2 (its last checkpoint), then resume it: the same seed gives
    # the same result, and the resumed run the uninterrupted one's
    run.optimise(prob, tmp_path / "c", kern=steps, log=lambda s: None, stop_after=2)
    c = run.optimise(prob, tmp_path / "c", resume=True, kern=steps, log=lambda s: None)
    assert np.array_equal(a.best_x, c.best_x) and a.best_f == c.best_f
    assert np.array_equal(np.asarray(a.state.pop), np.asarray(c.state.pop))
    assert np.array_equal(a.history[:, :6], c.history[:, :6])
    best = a.history[:, 1]
    assert np.all(np.diff(best) >= 0)


def test_a_resume_compiles_the_evaluation_once_as_a_fresh_run_does(tiny, tmp_path, caplog):
    """The restored state has a fresh state's dtypes and placement (checkpoints.placed), so the resumed
    run compiles its evaluate-and-tell once, on its first generation, not again on its second."""
    import logging

    import jax

    cfg, prob, _ = tiny
    run.optimise(
        prob, tmp_path / "r", kern=kernel.build(prob, engine="mjx"), log=lambda s: None, stop_after=2
    )
    caplog.set_level(logging.WARNING, logger="jax")
    with jax.log_compiles(True):
        run.optimise(
            prob, tmp_path / "r", resume=True, kern=kernel.build(prob, engine="mjx"), log=lambda s: None
        )
    compiled = [
        r.getMessage() for r in caplog.records if r.getMessage().startswith("Compiling evaluate_tell")
    ]
    assert len(compiled) == 1, compiled


def test_optimise_cli_writes_run_directory(tiny_cli_run, capsys):
    rc, out, stdout, stderr = tiny_cli_run
    assert rc == 0
    res = json.loads(stdout)  # stdout is one strict JSON object and nothing else
    assert res["status"] == res["report"]["status"] in summary.STATUSES
    assert "compiling" in stderr and str(out) in stderr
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
        "provenance.json",
        "trajectory.csv",
        "trajectory.mot",
        "model.xml",
    ):
        assert (out / name).exists(), name
    prov = json.loads((out / "provenance.json").read_text())["runs"]
    assert len(prov) == 1 and prov[0]["command"][1] == "optimise" and prov[0]["packages"]["jax"]
    assert set(prov[0]["cpu"]) == {"model", "vector"}
    rows = list(csv.DictReader(open(out / "history.csv")))
    assert [int(r["generation"]) for r in rows] == [0, 1, 2, 3, 4]
    best = [float(r["best"]) for r in rows]
    assert all(b2 >= b1 for b1, b2 in zip(best, best[1:]))
    assert config.load(out / "config.toml") == config.load("configs/quick.toml", TINY)
    assert json.loads((out / "best.json").read_text()) == res
    assert set(res["variables"]) >= {"onset_torso", "duration_wrist"}
    rep = res["report"]
    if rep["impact"]:
        split = rep["velocity_contribution_mps"]
        assert set(split) == {"torso", "shoulder", "arm", "wrist", "shaft"}
        total = np.sum([split[k] for k in split], axis=0)
        assert total == pytest.approx(rep["clubhead_velocity_mps"], abs=0.02)  # C (float64) vs MJX
    assert set(rep["generator_work_j"]) == {"torso", "shoulder", "arm", "wrist"}
    # the finished run reports and redraws itself from its directory
    assert cli.main(["report", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == res
    (out / "convergence.png").unlink()
    assert cli.main(["plot", str(out)]) == 0 and (out / "convergence.png").exists()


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
    assert r["status"] == "impact" and r["miss_distance_m"] < 0.03


def test_exports_open_in_their_readers(simulated):
    """The trajectory CSV (units in the header), the OpenSim .mot and the MJCF of a run."""
    import mujoco

    from swing_mjx.outputs import export
    from swing_mjx.physics import model

    r, out = simulated
    z = np.load(out / "trajectory.npz")
    head = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert head[:3] == ["t (s)", "q_torso (deg)", "q_shoulder (deg)"] and "v_x (m/s)" in head
    table = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    assert np.allclose(table, z["samples"], rtol=1e-7, atol=1e-9)
    settings, names, data = export.read_motion_file(out / "trajectory.mot")
    assert settings == {
        "version": "1",
        "nRows": str(len(data)),
        "nColumns": str(len(names)),
        "inDegrees": "yes",
    }
    assert names[:5] == ["time", "torso", "shoulder", "arm", "wrist"]
    # the MJCF joints' own values, deg: the paper's angles, the wrist's less 180 (in line = 0)
    assert np.allclose(data[:, 1:5], z["samples"][:, 1:5] - [0.0, 0.0, 0.0, 180.0], atol=1e-6)
    # the exported model steps as the model the simulation runs (C engine, 200 steps)
    cfg = config.load(out / "config.toml")
    built = model.build(cfg)
    m = mujoco.MjModel.from_xml_path(str(out / "model.xml"))
    assert (m.nq, m.nv, m.nu) == (built.mj.nq, built.mj.nv, built.mj.nu)
    assert np.allclose(m.body_mass, built.mj.body_mass) and np.allclose(
        m.jnt_stiffness, built.mj.jnt_stiffness, rtol=1e-5
    )
    qs = []
    for mm in (m, built.mj):
        d = mujoco.MjData(mm)
        if mm is m:
            mujoco.mj_resetDataKeyframe(mm, d, m.key("top").id)  # the top of the backswing
            assert np.allclose(d.qpos, built.qpos_init, atol=1e-6)
        d.qpos[:], d.qvel[:] = built.qpos_init, built.qvel_init
        d.ctrl[:] = [50.0, 30.0, 10.0, 5.0]
        for _ in range(200):
            mujoco.mj_step(mm, d)
        qs.append(d.qpos.copy())
    assert np.allclose(qs[0], qs[1], atol=1e-4)


def test_report_and_config_list(simulated, capsys):
    r, out = simulated
    assert cli.main(["report", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == r
    assert cli.main(["report", str(out)]) == 0
    assert capsys.readouterr().out.startswith("impact at")
    assert cli.main(["config", "--list"]) == 0
    text = capsys.readouterr().out
    blocks = {b.split("]")[0]: b for b in text.split("\n[")}
    for name, sec in config.sections(config.Config()).items():
        block = blocks[name.lstrip("[")] if name in blocks else blocks["[" + name]
        for k, f in config.keys(sec).items():
            assert f"\n{k} = " in block and f"# {f.metadata['unit']}" in block, (name, k)
    assert "dt = 0.0002  # s" in text and "population = 64  # -" in text


@pytest.mark.slow
def test_gradient_polish_never_returns_worse(tiny):
    from swing_mjx.search import polish

    cfg, prob, steps = tiny
    a = run.optimise(prob, None, kern=steps, log=lambda s: None)
    res = polish.polish(prob, a.best_x, 2, 0.001, log=lambda s: None)
    assert res["fitness"] >= res["ga_fitness"] == pytest.approx(a.best_f, abs=1e-4)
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


@pytest.fixture(scope="module")
def finished(tiny, tmp_path_factory):
    """A finished tiny run's directory (its checkpoint after the last generation)."""
    cfg, prob, steps = tiny
    out = tmp_path_factory.mktemp("finished")
    res = run.optimise(prob, out, kern=steps, log=lambda s: None)
    return out / checkpoints.CHECKPOINT, res


def _damaged(src, dst, **changes):
    z = dict(np.load(src))
    z.update(changes)
    np.savez(dst, **z)
    return dst


@pytest.mark.parametrize(
    "change, words",
    [
        ({"best_f": np.asarray(np.inf, np.float32)}, "non-finite"),
        ({"gen": np.asarray(100, np.int32)}, "it has run 100 generations"),
        ({"pop": np.zeros((4, 8), np.float32)}, "'pop' has shape (4, 8)"),
        ({"hist": np.zeros((2, 7))}, "history has shape"),
        ({"config": np.asarray("[sim]\ndt = 0.0002\n")}, "sim.dt, sim.horizon"),
    ],
)
def test_checkpoint_that_does_not_belong_is_refused(tiny, finished, tmp_path, change, words):
    cfg, _, _ = tiny
    bad = _damaged(finished[0], tmp_path / "c.npz", **change)
    with pytest.raises(checkpoints.CheckpointError) as e:
        checkpoints.load(bad, cfg, kernel.strategy_of(cfg.optimiser))
    assert words in str(e.value) and "\n" not in str(e.value)


@pytest.mark.parametrize("damage", ["truncate", "empty", "random", "flip"])
def test_damaged_checkpoint_is_one_line(tiny, finished, tmp_path, damage):
    cfg, _, _ = tiny
    data = finished[0].read_bytes()
    rng = np.random.default_rng(0)
    if damage == "truncate":
        data = data[: len(data) // 2]
    elif damage == "empty":
        data = b""
    elif damage == "random":
        data = rng.bytes(len(data))
    else:
        b = bytearray(data)
        b[len(b) // 3] ^= 0x10
        data = bytes(b)
    p = tmp_path / "c.npz"
    p.write_bytes(data)
    with pytest.raises(checkpoints.CheckpointError, match="unreadable|shape|non-finite|config"):
        checkpoints.load(p, cfg, kernel.strategy_of(cfg.optimiser))


def test_a_population_of_another_size_names_the_key(tiny, finished):
    cfg, _, _ = tiny
    with pytest.raises(checkpoints.CheckpointError, match="optimiser.population differ"):
        c16 = config.merge(cfg, {"optimiser": {"population": 16}})
        checkpoints.load(finished[0], c16, kernel.strategy_of(c16.optimiser))


def test_resume_extends_a_finished_run(tiny, finished, tmp_path):
    """A finished 4-generation run resumed with 6 generations runs generations 5 and 6 only."""
    import shutil

    cfg, prob, steps = tiny
    out = tmp_path / "run"
    out.mkdir()
    shutil.copy(finished[0], out / checkpoints.CHECKPOINT)
    longer = problem.make_problem(config.merge(cfg, {"optimiser": {"generations": 6}}), prob.setup)
    lines = []
    res = run.optimise(longer, out, resume=True, kern=steps, log=lines.append)
    assert [int(g) for g in res.history[:, 0]] == list(range(7))
    assert np.array_equal(res.history[:5, :6], finished[1].history[:, :6])
    assert res.best_f >= finished[1].best_f
    assert sum(line.startswith("gen") for line in lines) == 2
    # and a checkpoint that has run every generation resumes to its own best at once
    again = run.optimise(longer, out, resume=True, kern=steps, log=lines.append)
    assert again.best_f == res.best_f and "nothing left to run" in lines[-1]


def _cli(args, capsys):
    rc = cli.main(args)
    cap = capsys.readouterr()
    return rc, cap.out, cap.err.strip().splitlines()


def test_run_directory_is_never_overwritten(tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    base = ["optimise", "configs/quick.toml", "--out", str(out)] + sum([["--set", s] for s in TINY], [])
    rc, _, err = _cli(base, capsys)
    assert rc == 2 and len(err) == 1 and "not empty" in err[0] and "--force" in err[0]
    assert (out / "notes.txt").read_text() == "mine" and sorted(p.name for p in out.iterdir()) == [
        "notes.txt"
    ]
    rc, _, err = _cli(base + ["--resume"], capsys)
    assert rc == 2 and len(err) == 1 and "no checkpoint.npz" in err[0]
    fresh = tmp_path / "fresh"
    rc, _, err = _cli(base[:3] + [str(fresh), "--resume"] + base[4:], capsys)
    assert rc == 2 and "does not exist" in err[0]


def test_a_locked_run_directory_is_refused(tmp_path, capsys):
    import fcntl

    from swing_mjx import rundir

    out = tmp_path / "run"
    lock = rundir.claim(out)
    try:
        with open(out / rundir.LOCK) as other:
            with pytest.raises(BlockingIOError):
                fcntl.flock(other, fcntl.LOCK_EX | fcntl.LOCK_NB)
        rc, _, err = _cli(["simulate", "configs/paper.toml", "--out", str(out), "--force"], capsys)
        assert rc == 2 and len(err) == 1 and "another run" in err[0]
    finally:
        lock.close()


def test_out_inside_a_file_or_unwritable(tmp_path, capsys):
    import os

    f = tmp_path / "file"
    f.write_text("x")
    rc, _, err = _cli(["simulate", "configs/paper.toml", "--out", str(f / "run")], capsys)
    assert rc == 2 and len(err) == 1 and "is a file" in err[0]
    if os.geteuid() != 0:  # root writes anywhere
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        rc, _, err = _cli(["simulate", "configs/paper.toml", "--out", str(ro / "run")], capsys)
        assert rc == 2 and len(err) == 1 and "cannot write" in err[0]


def test_population_too_large_for_memory_is_refused(capsys, tmp_path):
    with pytest.raises(runtime.ResourceError, match="GiB available"):
        runtime.check_memory(10**6, available=2**30)
    assert runtime.check_memory(100, available=2**30) == 100 * runtime.BYTES_PER_MEMBER
    out = tmp_path / "run"
    rc, _, err = _cli(
        ["optimise", "configs/paper.toml", "--set", "optimiser.population=10000000", "--out", str(out)],
        capsys,
    )
    assert rc == 2 and len(err) == 1 and "population 10000000" in err[0] and not out.exists()


def test_force_keeps_the_previous_run_and_continue_resumes_only_its_own(tiny, finished, tmp_path):
    import shutil

    from swing_mjx import rundir

    cfg, _, _ = tiny
    out = tmp_path / "run"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    rundir.claim(out, force=True).close()
    assert (out.with_name("run.1") / "notes.txt").read_text() == "mine" and not (out / "notes.txt").exists()
    shutil.copy(finished[0], out / checkpoints.CHECKPOINT)
    assert cli._resumable(out / checkpoints.CHECKPOINT, cfg)  # what --continue (make run) resumes
    assert not cli._resumable(out / checkpoints.CHECKPOINT, config.merge(cfg, {"sim": {"dt": 0.0004}}))
    assert not cli._resumable(tmp_path / "none.npz", cfg)


def test_sigterm_checkpoints_and_resume_gives_the_uninterrupted_best(
    tiny_cli_run, tmp_path, monkeypatch, capsys
):
    """SIGTERM (a cluster's notice) mid-run: the generation in hand finishes, the checkpoint is
    written, one line names `--resume`, exit code 75; resumed, the run ends on the uninterrupted
    run's best.json."""
    import os
    import signal

    out = tmp_path / "run"
    args = ["optimise", "configs/quick.toml", "--json", "--out", str(out)] + sum(
        [["--set", s] for s in TINY], []
    )
    progress = run._progress

    def term_after_one(lp, g, *a):
        if g == 1:
            os.kill(os.getpid(), signal.SIGTERM)
        return progress(lp, g, *a)

    monkeypatch.setattr(run, "_progress", term_after_one)
    assert cli.main(args) == runtime.EXIT_INTERRUPTED == 75
    err = capsys.readouterr().err.splitlines()
    stop = [line for line in err if "stopped by" in line]
    assert len(stop) == 1 and "SIGTERM after generation 1" in stop[0] and stop[0].endswith("--resume`")
    assert (out / checkpoints.CHECKPOINT).is_file() and not (out / "best.json").exists()
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL  # the handler is the run's only
    monkeypatch.setattr(run, "_progress", progress)
    assert cli.main(args + ["--resume"]) == 0
    capsys.readouterr()
    a = json.loads((tiny_cli_run[1] / "best.json").read_text())
    b = json.loads((out / "best.json").read_text())
    assert b["variables"] == a["variables"] and b["fitness"] == a["fitness"]
    assert b["report"]["clubhead_velocity_mps"] == a["report"]["clubhead_velocity_mps"]


def test_sigterm_while_writing_the_results_leaves_no_finished_run(
    tiny_cli_run, tmp_path, monkeypatch, capsys
):
    """SIGTERM after the search, while the files are written: exit 75 and one line naming
    `--resume`, no best.json (it is written last), so the directory is not taken for a finished
    run; resumed, nothing is searched again and the run ends on the uninterrupted best.json."""
    import os
    import signal

    from swing_mjx import commands
    from swing_mjx.outputs import swingfiles

    out = tmp_path / "run"
    args = ["optimise", "configs/quick.toml", "--json", "--out", str(out)] + sum(
        [["--set", s] for s in TINY], []
    )
    write_swing = swingfiles.write_swing

    def term_while_writing(*a, **k):
        os.kill(os.getpid(), signal.SIGTERM)
        return write_swing(*a, **k)

    monkeypatch.setattr(commands.swingfiles, "write_swing", term_while_writing)
    assert cli.main(args) == runtime.EXIT_INTERRUPTED
    stop = [line for line in capsys.readouterr().err.splitlines() if "stopped by" in line]
    assert len(stop) == 1 and "SIGTERM while writing the results of generation 4" in stop[0]
    assert stop[0].endswith("--resume`")
    assert (out / checkpoints.CHECKPOINT).is_file() and not (out / "best.json").exists()
    assert signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
    monkeypatch.setattr(commands.swingfiles, "write_swing", write_swing)
    assert cli.main(args + ["--resume"]) == 0
    assert "nothing left to run" in capsys.readouterr().err
    a = json.loads((tiny_cli_run[1] / "best.json").read_text())
    b = json.loads((out / "best.json").read_text())
    assert (
        b["variables"] == a["variables"] and b["fitness"] == a["fitness"] and (out / "index.html").is_file()
    )


def test_sigterm_while_a_simulation_writes_its_files_leaves_no_finished_run(tmp_path, monkeypatch, capsys):
    """`simulate --out`: SIGTERM while the files are written ends at once with exit 75 and one line
    giving the command that makes the directory again; no summary.json (written last), so
    `report` calls it unfinished; the command given then finishes it."""
    import os
    import signal

    from swing_mjx import commands
    from swing_mjx.outputs import swingfiles

    out = tmp_path / "one"
    write_swing = swingfiles.write_swing

    def term_while_writing(*a, **k):
        os.kill(os.getpid(), signal.SIGTERM)
        return write_swing(*a, **k)

    monkeypatch.setattr(commands.swingfiles, "write_swing", term_while_writing)
    assert cli.main(["simulate", "configs/quick.toml", "--out", str(out)]) == runtime.EXIT_INTERRUPTED
    stop = [line for line in capsys.readouterr().err.splitlines() if "stopped by" in line]
    assert stop == [
        f"swing-mjx: stopped by SIGTERM; {out}/ is not finished: run it again with "
        f"`swing-mjx simulate configs/quick.toml --out {out} --force`"
    ]
    assert not (out / "summary.json").exists() and signal.getsignal(signal.SIGTERM) is signal.SIG_DFL
    assert cli.main(["report", str(out)]) == 2
    monkeypatch.setattr(commands.swingfiles, "write_swing", write_swing)
    assert cli.main(["simulate", "configs/quick.toml", "--out", str(out), "--force"]) == 0
    assert (out / "summary.json").is_file() and (out / "index.html").is_file()


@pytest.mark.slow  # two restart searches to their stop (~1 min on 2 cores): make test-all
def test_restarts_run_names_its_stop_and_resumes_to_the_uninterrupted_result(tmp_path):
    """CMA-ES restarted side by side through the run loop: a tolerance every search meets at
    once ends the run with the test Agreement; interrupted after generation 2 and resumed, the
    same best as uninterrupted."""
    sets = TINY + [
        "optimiser.strategy='restarts'",
        "optimiser.restart_instances=2",
        "optimiser.generations=6",
    ]
    prob = problem.make_problem(config.load("configs/quick.toml", sets))
    steps = kernel.build(prob, engine="mjx")
    full = run.optimise(prob, tmp_path / "a", kern=steps, log=lambda s: None)
    part = run.optimise(prob, tmp_path / "b", kern=steps, log=lambda s: None, stop_after=2)
    assert int(part.history[-1][0]) == 2
    resumed = run.optimise(prob, tmp_path / "b", resume=True, kern=steps, log=lambda s: None)
    assert resumed.best_f == full.best_f and np.array_equal(resumed.best_x, full.best_x)
    assert full.stopped == "generations"
    # one group of 8 (TolFun may fire after its 40 look-back generations), every end agreeing
    easy = ["optimiser.cma_tol_fun=1e9", "optimiser.restart_agree_tol=1e9", "optimiser.restart_agree=1"]
    easy += ["optimiser.restart_instances=1", "optimiser.generations=60"]
    agreed = problem.make_problem(config.load("configs/quick.toml", sets + easy), prob.setup)
    lines = []
    res = run.optimise(agreed, None, kern=kernel.build(agreed, engine="mjx"), log=lines.append)
    assert res.stopped == "Agreement" and any("test Agreement holds" in line for line in lines)
    # the group's 40th tell (generation 0 is its first) fills TolFun's look-back
    assert int(res.history[-1][0]) == 39 and int(np.sum(res.state.restarts)) == 1


def test_resume_or_force_without_out_is_refused(capsys):
    for flag in ("--resume", "--force", "--continue"):
        assert cli.main(["optimise", "configs/quick.toml", flag]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert err == [f"swing-mjx: error: {flag} needs --out (the run directory it acts on)"]


def test_plateau_rule_by_hand():
    opt = config.Optimiser(plateau_generations=3, plateau_tolerance=0.01)
    hist = [[g, b] for g, b in enumerate([1.0, 2.0, 2.005, 2.008, 2.009])]
    assert stopping.plateau(hist[:4], opt) is None  # 2.008 - 1.0 over the last 3
    assert stopping.plateau(hist, opt) == pytest.approx(0.009)  # 2.009 - 2.0: converged
    assert stopping.plateau(hist, config.Optimiser(plateau_generations=0)) is None  # off
    assert stopping.plateau(hist, config.Optimiser(plateau_generations=3, plateau_tolerance=0.001)) is None


def test_a_converged_search_stops_and_its_resume_has_nothing_left(tiny, tmp_path):
    """A tolerance no gain can beat: the run stops after generation 1 (the rule needs one
    generation of history), checkpointed; resumed, it runs nothing more."""
    cfg, prob, steps = tiny
    conv = problem.make_problem(
        config.merge(cfg, {"optimiser": {"plateau_generations": 1, "plateau_tolerance": 1e9}}), prob.setup
    )
    lines = []
    res = run.optimise(conv, tmp_path / "r", kern=steps, log=lines.append)
    assert [int(g) for g in res.history[:, 0]] == [0, 1] and cfg.optimiser.generations == 4
    assert "converged" in lines[-1] and "stopping after generation 1 of 4" in lines[-1]
    again = run.optimise(conv, tmp_path / "r", resume=True, kern=steps, log=lines.append)
    assert again.best_f == res.best_f and "nothing left to run" in lines[-1]
    # off again (a resumable key), the same checkpoint runs on to the ceiling
    off = problem.make_problem(cfg, prob.setup)
    full = run.optimise(off, tmp_path / "r", resume=True, kern=steps, log=lines.append)
    assert [int(g) for g in full.history[:, 0]] == list(range(5))


@pytest.mark.slow  # three runs with their reports (~1 min on 2 cores; the GA's resume tests stay in the suite): make test-all
def test_cmaes_run_resumes_to_the_uninterrupted_result(tmp_path):
    """The CMA-ES state (mean, step, covariance, paths) checkpoints and resumes like the GA's."""
    cfg = config.load("configs/quick.toml", TINY + ["optimiser.strategy='cmaes'"])
    prob = problem.make_problem(cfg)
    steps = kernel.build(prob, engine="mjx")
    a = run.optimise(prob, tmp_path / "a", kern=steps, log=lambda s: None)
    run.optimise(prob, tmp_path / "c", kern=steps, log=lambda s: None, stop_after=2)
    c = run.optimise(prob, tmp_path / "c", resume=True, kern=steps, log=lambda s: None)
    assert np.array_equal(a.best_x, c.best_x) and a.best_f == c.best_f
    assert np.array_equal(np.asarray(a.state.cov), np.asarray(c.state.cov))
    assert float(a.state.sigma) != cfg.optimiser.cma_sigma0  # the step adapted
    assert np.all(np.diff(a.history[:, 1]) >= 0)


def test_the_provenance_names_the_cpu_and_its_widest_vector_set(tmp_path):
    """Two processors of one family, read from cpuinfo files written by hand: the widest set is
    named, not the first in the file; a machine with no cpuinfo gives None for both."""
    info = tmp_path / "cpuinfo"
    info.write_text(
        "processor\t: 0\nmodel name\t: AMD EPYC\nflags\t\t: fpu sse4_2 avx avx2 fma avx512f avx512bw\n\n"
        "processor\t: 1\nmodel name\t: AMD EPYC\nflags\t\t: fpu sse4_2 avx avx2 fma avx512f avx512bw\n"
    )
    assert rundir.cpu(info) == {"model": "AMD EPYC", "vector": "avx512f"}
    info.write_text("model name\t: Intel(R) Xeon(R) CPU\nflags\t\t: fpu sse4_2 avx2 avx\n")
    assert rundir.cpu(info) == {"model": "Intel(R) Xeon(R) CPU", "vector": "avx2"}
    assert rundir.cpu(tmp_path / "absent") == {"model": None, "vector": None}


def test_a_long_block_is_never_silent_and_the_heartbeat_stops_with_it():
    """runtime.heartbeat (around every cold compile): a line at least every `every` seconds while
    the block runs, naming it, and none once it has ended."""
    lines: list[str] = []
    with runtime.heartbeat(lines.append, "compiling", every=0.05):
        time.sleep(0.3)
    n = len(lines)
    time.sleep(0.2)
    assert n >= 2 and len(lines) == n
    assert all(line.startswith("  ... compiling: ") and line.endswith(" s so far") for line in lines)
