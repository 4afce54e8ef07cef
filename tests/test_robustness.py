"""What a new user hits: each case as it was reported, now a clean result."""

import csv
import json
import subprocess
import sys
from pathlib import Path

import jax.numpy as jnp
import numpy as np
import pytest

from swing_mjx import cli, config, runtime
from swing_mjx.evaluation import summary
from swing_mjx.measures import kinematics, objectives
from swing_mjx.outputs import report
from swing_mjx.physics.simulate import COL, NS, Summary
from swing_mjx.studies.sweeps import flexes as sweep

PAPER = str(Path("configs/paper.toml").resolve())


def _cli(capsys, *args):
    rc = cli.main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def test_a_diverging_search_is_said_with_its_key(capsys):
    """sim.dt = 20 ms: the report's swing (RK4, 0.2 ms) hits, but the search's own diverges; the
    report says so first, naming sim.dt."""
    rc, out, _ = _cli(capsys, "simulate", PAPER, "--json", "--set", "sim.dt=0.02")
    r = json.loads(out)
    assert rc == 0 and r["status"] == "impact"
    assert r["search"]["status"] == "diverged" and r["search"]["dt_s"] == 0.02
    assert summary.headline(r).startswith("WARNING: the search's swing (rk4, dt 20 ms) diverged: make sim.dt")


def test_the_search_line_says_how_far_a_search_swing_missed():
    """A search swing beyond the miss tolerance is said with its distance, an impact without one."""
    r = {"search": {"integrator": "euler", "dt_s": 0.0005, "status": "miss", "miss_distance_m": 0.0314}}
    r["search"]["fitness"] = 40.08
    assert report.search_line(r) == "search's swing     miss by 3.1 cm (euler, dt 0.5 ms), fitness 40.08"
    r["search"].update(status="impact", miss_distance_m=0.01)
    assert report.search_line(r) == "search's swing     impact (euler, dt 0.5 ms), fitness 40.08"


def test_a_diverging_report_keeps_stdout_json_and_the_cwd_clean(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    over = ["--set", "sim.report_dt=0.02", "--set", "sim.report_integrator='euler'"]
    rc, out, err = _cli(capsys, "simulate", PAPER, "--json", *over)
    r = json.loads(out)  # the whole of stdout is one JSON object
    # the report's step diverges; the search's own step does not (it reaches the ball's plane)
    assert rc == 0 and r["status"] == "diverged" and r["search"]["status"] in ("impact", "miss")
    assert "MuJoCo warning: Nan, Inf or huge value in QACC" in err and "QACC" not in out
    assert err.count("MuJoCo warning") == 1  # once, not once a step
    assert "sim.report_dt" in summary.headline(r) and "sim.dt " not in summary.headline(r)
    assert r["headline"] == summary.headline(r)  # the JSON carries the text's hint itself
    assert list(tmp_path.iterdir()) == []  # no MUJOCO_LOG.TXT


def test_a_diverged_swing_still_writes_its_files(capsys, tmp_path):
    """A swing that goes non-finite mid-way: its figures are drawn up to where it did (the grip's
    load, stopped there, once crashed the figure) and the run ends normally."""
    over = ["--set", "sim.dt=0.01", "--set", "sim.report_dt=0.01"]
    over += ["--set", "sim.integrator='euler'", "--set", "sim.report_integrator='euler'"]
    rc, _, err = _cli(capsys, "simulate", PAPER, "--out", str(tmp_path / "s"), *over)
    assert rc == 0, err
    assert json.loads((tmp_path / "s" / "summary.json").read_text())["status"] == "diverged"
    assert (tmp_path / "s" / "fig9b_grip_loads.png").is_file()


@pytest.mark.parametrize("key, value", [("sim.dt", "0.02"), ("sim.report_dt", "0.02")])
def test_a_run_on_a_diverging_step_is_refused_naming_the_key(capsys, tmp_path, key, value):
    extra = ["--set", "sim.report_integrator='euler'"] if key == "sim.report_dt" else []
    rc, _, err = _cli(
        capsys,
        "optimise",
        "configs/quick.toml",
        "--out",
        str(tmp_path / "r"),
        "--set",
        f"{key}={value}",
        *extra,
    )
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and f"config key '{key}'" in lines[0] and "diverges" in lines[0]
    assert not (tmp_path / "r").exists()


def test_no_impact_says_how_close_the_clubhead_came_and_the_penalty_grades(capsys):
    rc, out, _ = _cli(capsys, "simulate", PAPER, "--json", "--set", "timing.onset=[0.35,0.35,0.35,0.35]")
    r = json.loads(out)
    assert rc == 0 and r["status"] == "no_impact"
    pen = config.Penalty()
    assert r["short_of_ball_m"] > 0.1  # it was 0.0: measured from a point already past the ball's plane
    assert r["penalties"]["no_impact"] == pytest.approx(
        pen.no_impact + pen.miss_per_m * r["short_of_ball_m"], rel=1e-5
    )
    assert f"within {r['short_of_ball_m']:.3f} m of the ball" in summary.headline(r)


def _summary(impact: bool) -> Summary:
    at = np.zeros(NS)
    at[COL["v_x"]], at[COL["rc_y"]], at[COL["rc_z"]] = 40.0, -1.0, 0.03
    at[COL["face"]] = 12.0  # a face 7 deg past the speed run's tolerance
    return Summary(
        impact=jnp.asarray(impact),
        at_impact=jnp.asarray(at if impact else np.zeros(NS)),
        toe_max=jnp.asarray(0.05),
        lead_min=jnp.asarray(-0.04),
        plane_max=jnp.asarray(160.0),
        torque_peak=jnp.zeros(4),
        q_min=jnp.zeros(4),
        q_max=jnp.zeros(4),
        chest_gap_min=jnp.asarray(0.2),
        ball_gap_min=jnp.asarray(0.0 if impact else 0.4),
        rc_z_min=jnp.asarray(0.02),
        finite=jnp.asarray(True),
        sse=jnp.asarray([4.0, 1.0, 9.0]) * 100,
        n_ref=jnp.asarray(100),
        t_start=jnp.asarray(0.0),
        ref_short=jnp.asarray(0.0),
    )


@pytest.mark.parametrize("impact", [False, True])
def test_validate_reports_rmse_and_fitness_without_speed_penalties(impact):
    ball = jnp.asarray([0.0, -1.0, 0.03])
    rep, f = summary.summary_report(objectives.VALIDATE, config.Penalty(), _summary(impact), ball)
    text = report.format_report(rep)
    assert "RMSE to the golfer torso 2.00  arm 1.00  club 3.00 deg" in text
    assert f"fitness {f:.2f} -RMSE deg (the report's swing" in text and f == pytest.approx(
        -np.sqrt(14 / 3), rel=1e-6
    )
    assert "penalties" not in text and "penalties" not in rep  # the -RMSE fitness has none
    speed, _ = summary.summary_report(objectives.SPEED, config.Penalty(), _summary(True), ball)
    assert speed["penalties"]["face"] == pytest.approx(7.0)


def test_report_json_of_a_sweep_is_json(tmp_path, capsys):
    d = tmp_path / "sweep"
    d.mkdir()
    (d / "config.toml").write_text(config.to_toml(config.Config()))
    with open(d / "sweep.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(sweep.COLS)
        w.writerow(
            [
                "R",
                250,
                250.1,
                191,
                123,
                55,
                "optimised",
                "impact",
                46.8,
                51.3,
                -4.3,
                -7.1,
                52,
                0.35,
                -15,
                7,
                0,
                -24,
                -3,
                8,
            ]
        )
    rc, out, _ = _cli(capsys, "report", str(d), "--json")
    r = json.loads(out)
    assert rc == 0 and r["kind"] == "sweep" and r["rows"][0]["flex"] == "R" and r["rows"][0]["gx"] == 51.3
    assert r["rows"][0]["status"] == "impact"


def test_a_sweeps_report_types_its_values_and_prints_the_sweeps_table(tmp_path, capsys):
    """`report` on a sweep: booleans and integers as such in the JSON, and the text is the table
    `sweep` printed, not the CSV."""
    from swing_mjx.studies.sweeps import table

    d = tmp_path / "sweep"
    d.mkdir()
    (d / "config.toml").write_text(config.to_toml(config.Config()))
    rows = [
        {
            "point": i,
            "group": 0,
            "shaft.cpm": cpm,
            "status": "impact",
            "search_best_fitness": 40.5 + i,
            "generations_run": 20,
            "fitness": 40.1 + i,
            "impact": True,
            "clubhead_velocity_mps.x": 40.2 + i,
            "dynamic_loft_deg": 12.5,
            "face_angle_deg": -1.0,
            "checks_passed": "14/24",
            "check.gx_mps.pass": i == 1,
        }
        for i, cpm in enumerate((230.0, 270.0))
    ]
    table.write_csv(d / "sweep.csv", rows)
    rc, out, _ = _cli(capsys, "report", str(d), "--json")
    got = json.loads(out)["rows"]
    assert rc == 0 and got[0]["impact"] is True and got[1]["check.gx_mps.pass"] is True
    assert got[0]["point"] == 0 and isinstance(got[0]["point"], int) and got[0]["generations_run"] == 20
    assert got[1]["shaft.cpm"] == 270.0 and got[0]["checks_passed"] == "14/24"
    rc, out, _ = _cli(capsys, "report", str(d))
    assert rc == 0 and out.strip() == table.format_table(table.read_csv(d / "sweep.csv"), ["shaft.cpm"])
    assert out.splitlines()[0].split() == [
        "point",
        "shaft.cpm",
        "status",
        "fitness",
        "gx",
        "dynamic_loft_deg",
        "face_angle_deg",
        "checks_passed",
    ]


def test_a_sweep_written_by_a_newer_package_is_refused_in_one_line(tmp_path, capsys):
    """A sweep's rows carry their layout's version; `report` refuses a newer one in one line, and
    reads a table from before the version as it always has."""
    from swing_mjx import rundir
    from swing_mjx.studies.sweeps import table

    d = tmp_path / "sweep"
    d.mkdir()
    (d / "config.toml").write_text(config.to_toml(config.Config()))
    row = table.row(
        0,
        0,
        {"shaft.flex": "R"},
        {
            "status": "impact",
            "fitness": 40.0,
            "generations_run": 3,
            "stopped": "generations",
            "variables": {},
            "report": {"impact": True},
        },
    )
    assert row["schema_version"] == rundir.SCHEMA_VERSION
    table.write_csv(d / "sweep.csv", [row])
    assert table.read_csv(d / "sweep.csv")[0]["schema_version"] == rundir.SCHEMA_VERSION
    table.write_csv(d / "sweep.csv", [{**row, "schema_version": rundir.SCHEMA_VERSION + 1}])
    rc, out, err = _cli(capsys, "report", str(d), "--json")
    assert rc == 2 and out == "" and len(err.strip().splitlines()) == 1
    assert "written by a newer swing-mjx" in err and "sweep.csv" in err
    table.write_csv(d / "sweep.csv", [{k: v for k, v in row.items() if k != "schema_version"}])
    rc, out, _ = _cli(capsys, "report", str(d), "--json")
    assert rc == 0 and json.loads(out)["rows"][0]["status"] == "impact"


def test_sweep_table_has_a_header_and_a_status():
    row = ["R", 250.0, 250.1, 191.0, 123.0, 55.0, "optimised", "miss", 46.8, 51.3, -4.3, -7.1, 52.0, 0.35]
    row += [-15.0, 7.0, 0.0, -24.0, -3.0, 8.0]
    lines = sweep.format_table([row]).splitlines()
    assert lines[0].split() == list(sweep.COLS) and lines[1].split()[7] == "miss"


@pytest.mark.parametrize(
    "key, reads",
    [("optimiser.generations", "sweep.generations"), ("optimiser.population", "sweep.population")],
)
def test_a_sweep_refuses_a_budget_it_would_ignore(capsys, key, reads):
    rc, _, err = _cli(capsys, "sweep", "configs/shaft_sweep.toml", "--quick", "--set", f"{key}=2")
    assert rc == 2 and err.strip().splitlines() == [
        f"swing-mjx: error: --set {key}: a sweep searches each point with its own budget and does not read "
        f"{key}; set {reads} instead"
    ]


def test_an_unknown_flex_is_refused(capsys):
    rc, _, err = _cli(capsys, "sweep", "configs/shaft_sweep.toml", "--quick", "--set", 'sweep.flexes=["Q"]')
    assert rc == 2 and err.strip().splitlines() == [
        "swing-mjx: error: config key 'sweep.flexes': ('Q',) is not allowed: a non-empty list of L, A, R, S, X, rigid "
        "(unit: L/A/R/S/X/rigid)"
    ]


def test_a_golfer_file_given_by_set_reruns_from_the_saved_config(tmp_path, monkeypatch):
    cfg = config.load("configs/validate.toml", ["golfer.csv='configs/golfer_example.csv'"])
    assert Path(cfg.golfer.csv).is_absolute() and Path(cfg.golfer.csv).is_file()
    (tmp_path / "config.toml").write_text(config.to_toml(cfg))
    monkeypatch.chdir(tmp_path)
    assert config.load("config.toml").golfer.csv == cfg.golfer.csv


def test_a_golfer_file_in_milliseconds_is_named_with_the_unit(tmp_path):
    t = np.linspace(0.0, 300.0, 151)  # ms
    p = tmp_path / "ms.csv"
    kinematics.write_csv(p, t, np.column_stack([t / 3, t / 2, t]))
    with pytest.raises(kinematics.KinematicsError) as e:
        kinematics.load(p, 12.0, 6)
    assert f"golfer file '{p}'" in str(e.value) and "milliseconds" in str(e.value)
    # named in a config, the error leads with the key that named the file
    cfg = config.load("configs/validate.toml", [f"golfer.csv='{p}'"])
    with pytest.raises(kinematics.KinematicsError) as e:
        kinematics.from_config(cfg.golfer)
    assert str(e.value).startswith(f"config key 'golfer.csv': golfer file '{p}': ") and "milliseconds" in str(
        e.value
    )
    coarse = tmp_path / "coarse.csv"
    tc = np.linspace(0.0, 6.0, 61)  # 10 samples a second: a Nyquist of 5 Hz
    kinematics.write_csv(coarse, tc, np.column_stack([20 * tc, 30 * tc, 40 * tc]))
    with pytest.raises(
        kinematics.KinematicsError, match="golfer file .*config key 'golfer.cutoff_hz' .12 Hz"
    ):
        kinematics.load(coarse, 12.0, 6)


@pytest.mark.parametrize("force", [[], ["--force"]])
def test_export_model_onto_a_directory_is_one_line(tmp_path, capsys, force):
    rc, _, err = _cli(capsys, "export-model", PAPER, "--out", str(tmp_path), *force)
    assert rc == 2 and err.strip().splitlines() == [
        f"swing-mjx: error: --out '{tmp_path}': is a directory (give the .xml file to write)"
    ]


def test_importing_the_package_prints_nothing():
    r = subprocess.run(
        [sys.executable, "-c", "import swing_mjx.physics.simulate"],
        capture_output=True,
        text=True,
        check=True,
    )
    assert r.stdout == "" and "warp" not in r.stderr


def test_the_compilation_cache_is_the_users_and_can_be_switched_off(monkeypatch, tmp_path):
    import jax

    before = jax.config.jax_compilation_cache_dir
    monkeypatch.setenv("SWING_MJX_CACHE", "off")
    assert runtime.compilation_cache() is None
    monkeypatch.delenv("JAX_COMPILATION_CACHE_DIR", raising=False)
    monkeypatch.delenv("SWING_MJX_CACHE")
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    try:
        assert runtime.compilation_cache() == str(tmp_path / "swing_mjx" / "jax")
        assert jax.config.jax_compilation_cache_dir == str(tmp_path / "swing_mjx" / "jax")
    finally:
        jax.config.update("jax_compilation_cache_dir", before)


def test_time_left_comes_from_generations_that_compiled_nothing(tiny_cli_run):
    """A fresh run: generations 0 and 1 (the compiles) give no estimate; generation 2's is no more
    than twice what the rest then took (it said 48 s with 12 s left)."""
    lines = [line for line in tiny_cli_run[3].splitlines() if line.startswith("gen") and "elapsed" in line]
    assert all("time left after the next one" in line for line in lines[:2])
    est = float(lines[2].split("~")[1].split("s left")[0])
    elapsed = [float(line.split("elapsed")[1].split("s")[0]) for line in lines]
    assert est <= 2 * (elapsed[-1] - elapsed[2]) + 0.5


def test_a_result_carries_its_schema_version_and_a_newer_one_is_one_line(tmp_path, capsys):
    from swing_mjx import rundir

    d = tmp_path / "run"
    d.mkdir()
    (d / rundir.CONFIG).write_text(config.to_toml(config.Config()))
    old = {"status": "impact", "impact": False}  # written before the version: read as it is
    (d / rundir.SUMMARY).write_text(json.dumps(old))
    assert rundir.read_result(d / rundir.SUMMARY) == old
    (d / rundir.SUMMARY).write_text(json.dumps({**old, "schema_version": rundir.SCHEMA_VERSION + 1}))
    rc, _, err = _cli(capsys, "report", str(d))
    assert rc == 2 and err.strip().splitlines() == [
        f"swing-mjx: error: '{d / rundir.SUMMARY}': schema_version {rundir.SCHEMA_VERSION + 1}, written by a newer "
        f"swing-mjx (this one reads up to {rundir.SCHEMA_VERSION}): update the package to read it"
    ]
