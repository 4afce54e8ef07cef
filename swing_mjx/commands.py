"""What the CLI's commands do, once the config has been validated."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import config, distributed, rundir, runtime
from .evaluation import analysis
from .measures import objectives
from .outputs import export, pages, plots, report, swingfiles
from .search import checkpoints, problem

_log = runtime.say


def simulate_one(cfg: config.Config, out: Path | None, as_json: bool, argv: list[str] | None = None) -> int:
    """One swing with the config's timing; with `out`, its files, `summary.json` last. SIGTERM or
    SIGINT while a run directory is being made stops at once with one line and exit 75."""
    try:
        with runtime.Signals(out is not None, writing=0):
            _simulate_into(cfg, out, as_json, argv)
    except runtime.Interrupted as e:
        again = rundir.again(argv or ["swing-mjx", "simulate"], "--force")
        _log(f"swing-mjx: stopped by {e.signame}; {out}/ is not finished: run it again with `{again}`")
        return runtime.EXIT_INTERRUPTED
    return 0


def _simulate_into(cfg: config.Config, out: Path | None, as_json: bool, argv: list[str] | None) -> None:
    prob = problem.make_problem(cfg)
    rep, traj = analysis.analyse(prob, analysis.config_member(prob), log=_log)
    summary = {"schema_version": rundir.SCHEMA_VERSION, **rep}  # what --json prints and summary.json holds
    print(report.to_json(summary) if as_json else report.format_report(rep))
    if out is not None:
        rd = rundir.RunDir(out)
        rd.config.write_text(config.to_toml(cfg))
        rundir.record(out, cfg, argv)
        _log("writing the trajectory, its exports and figures ...")
        swingfiles.write_swing(out, prob, traj, rep)
        pages.run_page(out, rep, "simulate")
        # last: a directory without it is not a finished run
        report.save_json(rd.summary, summary)
        _log(f"wrote {out}/: {rundir.SUMMARY}, {swingfiles.SWING_FILES}, {rundir.PAGE}")


def _again(argv: list[str] | None) -> str:
    """The command line that continues this run."""
    return rundir.again(argv or ["swing-mjx", "optimise"])


def _continue_line(e: runtime.Interrupted, out: Path | None, argv: list[str] | None) -> str:
    return f"swing-mjx: stopped by {e.signame} {e.when}, checkpoint in {out}/: continue with `{_again(argv)}`"


def optimise(
    cfg: config.Config, out: Path | None, resume: bool, as_json: bool, argv: list[str] | None = None
) -> int:
    """`swing-mjx optimise` (and `validate`): pipeline.optimise into the run directory the CLI has
    claimed, the result printed; exit 75 for a signal, 74 for a failed write, each with the
    command that goes on."""
    from . import pipeline

    try:
        done = pipeline.optimise(cfg, out, resume, log=_log, argv=argv, claimed=True)
    except runtime.Interrupted as e:
        if distributed.writer():
            _log(_continue_line(e, out, argv))
        return runtime.EXIT_INTERRUPTED
    except rundir.WriteError as e:
        _log(
            f"swing-mjx: error: {e}; the run stopped, what it wrote before is intact: {_resume_hint(out, argv)}"
        )
        return rundir.EXIT_WRITE_FAILED
    if done is not None:  # process 0 reports and writes
        print(report.to_json(done.result) if as_json else report.format_result(done.result), flush=True)
    return 0


def _resume_hint(out: Path | None, argv: list[str] | None) -> str:
    """The command that goes on after a failed write: with no checkpoint yet, the same command
    with --force (the partial run directory is moved aside, never deleted), else --resume."""
    if out is None:
        return "make room and run the command again"
    if not (out / checkpoints.CHECKPOINT).is_file():
        again = rundir.again(argv or ["swing-mjx", "optimise"], "--force")
        return f"make room and start it again with `{again}` (what it wrote is moved aside)"
    return f"make room and continue with `{_again(argv)}`"


def sweep(
    cfg: config.Config,
    out: Path | None,
    quick: bool,
    argv: list[str] | None = None,
    grid: list[str] | None = None,
    resume: bool = False,
) -> int:
    from .studies.sweeps import study

    try:
        return study.run_sweep(cfg, out, quick, log=_log, grid=grid, resume=resume, argv=argv)
    except rundir.WriteError as e:
        _log(
            f"swing-mjx: error: {e}; the sweep stopped, what it wrote before is intact: make room and continue with --resume"
        )
        return rundir.EXIT_WRITE_FAILED


def export_model(cfg: config.Config, path: Path, force: bool) -> int:
    if path.is_dir():
        raise rundir.RunDirError(f"--out '{path}': is a directory (give the .xml file to write)")
    if path.exists() and not force:
        raise rundir.RunDirError(f"--out '{path}': exists (--force to replace it)")
    try:
        path.write_text(export.model_xml(cfg))
    except OSError as e:
        raise rundir.RunDirError(f"--out '{path}': cannot write ({e.strerror})") from None
    _log(f"wrote {path}: open it with `python -m mujoco.viewer --mjcf={path}` (keyframe 'top')")
    return 0


def _read_run(run_dir: Path) -> tuple[config.Config, dict, str]:
    """A finished run directory's config, result and kind ("optimise", "simulate" or "sweep")."""
    rd = rundir.RunDir(run_dir)
    if not rd.config.is_file():
        raise rundir.RunDirError(f"'{run_dir}': no {rundir.CONFIG} (not a run directory)")
    cfg = config.load(rd.config)
    found = rd.result()
    if found is not None:
        kind, path = found
        return cfg, rundir.read_result(path), kind
    if rd.sweep.is_file():
        return cfg, {}, "sweep"
    raise rundir.RunDirError(
        f"'{run_dir}': no {rundir.BEST}, {rundir.SUMMARY} or {rundir.SWEEP} (unfinished run?)"
    )


def finished_run(cmd: str, run_dir: Path, as_json: bool) -> int:
    """`plot` (redraw the figures from the saved trajectory and history) or `report`."""
    cfg, res, kind = _read_run(run_dir)
    rd = rundir.RunDir(run_dir)
    if cmd == "report":
        if kind == "sweep":
            from .studies.sweeps import table

            rows = table.read_csv(rd.sweep)
            if as_json:
                print(report.to_json({"kind": "sweep", "rows": rows}))
            else:
                print(table.format_table(rows, table.grid_keys(rows)))
        elif as_json:
            print(report.to_json(res))
        else:
            print(report.format_result(res) if kind == "optimise" else report.format_report(res))
        return 0
    if kind == "sweep":
        raise rundir.RunDirError(f"'{run_dir}': a sweep's figures are drawn by the sweep itself")
    if cmd == "page":
        _log(f"wrote {pages.run_page(run_dir, res, kind)}")
        return 0
    rep = res["report"] if kind == "optimise" else res
    obj = objectives.get(res.get("objective", "speed"))
    try:
        z = np.load(rd.trajectory())
        rows, pts, ball = z["samples"], z["skeleton"], z["ball"]
        grip = z["grip_load"] if "grip_load" in z else None  # runs written before the grip's load
    except (OSError, KeyError, ValueError) as e:
        raise rundir.RunDirError(f"'{rd.trajectory()}': unreadable ({e})") from None
    paths = swingfiles.draw_swing(run_dir, rows, pts, ball, rep, ball_cfg=cfg.ball, grip=grip)
    if rd.history.is_file():
        hist = np.loadtxt(rd.history, delimiter=",", skiprows=1, ndmin=2)
        paths.append(plots.convergence(hist, run_dir, obj.unit))
    if obj.uses_golfer and cfg.golfer.csv:
        from .measures import kinematics

        paths.append(plots.golfer_fit(kinematics.from_config(cfg.golfer), rows, run_dir))
    _log(f"drew {len(paths)} figures in {run_dir}/")
    return 0


def bench(
    cfg: config.Config,
    path: str | None,
    overrides: list[str],
    quick: bool,
    as_json: bool,
    pops: list[int] | None,
    native_max: int | None,
    solve: bool,
    seeds: list[int] | None,
) -> int:
    """`bench`: the engines' speed, or with `solve` the time to the answer (from each of `seeds`)."""
    if solve:
        from .studies import solve_bench

        if seeds:
            res = solve_bench.solve_seeds(cfg, seeds, log=_log, quick=quick)
            print(report.to_json(res) if as_json else solve_bench.format_solve_seeds(res))
        else:
            res = solve_bench.solve(cfg, quick=quick, log=_log)
            print(report.to_json(res) if as_json else solve_bench.format_solve(res))
        return 0
    from .studies import bench as engines_bench

    res = engines_bench.run_bench(
        cfg, quick=quick, log=_log, path=path, overrides=overrides, pops=pops, native_max=native_max
    )
    print(report.to_json(res) if as_json else engines_bench.format_table(res))
    return 0


def compare_runs(runs: list[Path], out: Path) -> int:
    """`compare`: finished runs side by side in `out`."""
    from .outputs import compare

    paths = compare.compare(runs, out)
    _log(f"wrote {', '.join(str(p) for p in paths)}")
    return 0


def animate_run(run_dir: Path, out: Path | None, every: float, exaggerate: float, force: bool) -> int:
    """`animate`: a GIF of a finished run's swing (default RUN_DIR/swing.gif)."""
    from .outputs import animate

    gif = out or run_dir / "swing.gif"
    frames = animate.from_run(run_dir, gif, every, exaggerate, force)
    _log(f"wrote {gif}: {frames} frames")
    return 0
