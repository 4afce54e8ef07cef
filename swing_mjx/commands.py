"""What the CLI's commands do, once the config has been validated."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

from . import config, contributions, controls, model, native, outcomes, plots, report, run, simulate


def _log(s: str) -> None:
    print(s, file=sys.stderr, flush=True)


def config_member(prob: run.Problem) -> np.ndarray:
    """The config's own member: its [timing] value of each of the objective's genes."""
    c = controls.from_config(prob.objective.controls, prob.cfg.timing)
    return np.asarray(controls.ravel(c, xp=np))


def skeleton_points(built, qpos: np.ndarray) -> np.ndarray:
    m = built.mj
    d = mujoco.MjData(m)
    c = outcomes.consts_from(built)
    pts = np.zeros((len(qpos), 9, 3))
    for k, q in enumerate(qpos):
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        pts[k] = outcomes.skeleton(d.xpos, d.xmat, c)
    return pts


def analyse(prob: run.Problem, x: np.ndarray) -> tuple[dict, tuple[np.ndarray, ...]]:
    """One member's report, with where its clubhead speed came from, and its full trajectory: the
    swing re-simulated on the C engine at the report's accuracy (`sim.report_integrator`,
    `sim.report_dt`); the search's own (MJX) fitness of it beside."""
    _, _, search_f = run.evaluate_member(prob, x)
    sim = prob.cfg.sim
    rcfg = config.merge(prob.cfg, {"sim": {"integrator": sim.report_integrator, "dt": sim.report_dt}})
    rb = model.build(rcfg)
    genes = controls.unravel(prob.objective.controls, np.asarray(x))
    rows, qpos, qvel = native.trajectory(rb, rcfg, genes, rcfg.sim.n_steps)
    s = _rows_summary(rows, simulate.GeometryParams.from_built(rb), prob.ref)
    rep, _ = run.summary_report(prob.objective, prob.cfg.penalty, s, jnp.asarray(rb.ball))
    rep["search_fitness"] = search_f
    rep["simulated_with"] = {
        "engine": "MuJoCo C, float64",
        "integrator": rcfg.sim.integrator,
        "dt_s": rcfg.sim.dt,
    }
    rep.update(contributions.report(rb, rows, qpos, qvel, rep["impact_time_s"]))
    return rep, (rows, qpos, qvel)


_rows_summary = jax.jit(simulate.summary_of_rows)


def write_swing(
    out: Path, prob: run.Problem, traj: tuple[np.ndarray, ...], rep: dict, name: str = ""
) -> list[Path]:
    """Trajectory (.npz), figures 6-9, the strobe and the speed-source figure of one swing."""
    out.mkdir(parents=True, exist_ok=True)
    rows, qpos, _ = traj
    t_imp = rep["impact_time_s"]
    n = len(rows) if t_imp is None else int(np.searchsorted(rows[:, 0], t_imp)) + 1
    built = prob.setup.built
    pts = skeleton_points(built, qpos[:n])
    np.savez_compressed(
        out / f"{name}trajectory.npz",
        columns=np.array(simulate.COLUMNS),
        samples=rows,
        qpos=qpos,
        skeleton=pts,
        ball=built.ball,
        impact_time_s=np.nan if t_imp is None else t_imp,
    )
    paths = plots.swing_figures(rows, out, t_imp)
    paths.append(plots.strobe(pts, rows[:n, 0], built.ball, out))
    paths.append(plots.speed_sources(rep, out))
    return paths


def simulate_one(cfg: config.Config, out: Path | None, as_json: bool) -> int:
    prob = run.make_problem(cfg)
    rep, traj = analyse(prob, config_member(prob))
    if as_json:
        print(json.dumps(rep))
    else:
        print(report.format_report(rep))
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "config.toml").write_text(config.to_toml(cfg))
        run.save_json(out / "summary.json", rep)
        write_swing(out, prob, traj, rep)
        _log(f"wrote {out}/: config.toml, summary.json, trajectory.npz, fig6-9, strobe and speed_sources.png")
    return 0


def _polish(prob: run.Problem, best: np.ndarray) -> dict | None:
    opt = prob.cfg.optimiser
    if opt.polish_steps <= 0:
        return None
    from . import polish

    return polish.polish(prob, best, int(opt.polish_steps), opt.polish_lr, log=_log)


def _save_optimum(out: Path, prob: run.Problem, res: dict, result: dict, traj, best: np.ndarray) -> None:
    run.write_history(out / "history.csv", res["history"])
    run.save_json(out / "best.json", result)
    write_swing(out, prob, traj, result["report"])
    plots.convergence(res["history"], out)
    if prob.golfer is not None:
        plots.golfer_fit(prob, best, out)
    print(f"results in {out}/: best.json, history.csv, trajectory.npz, figures (fig6-9, strobe, convergence)")


def optimise(cfg: config.Config, out: Path | None, resume: bool, as_json: bool) -> int:
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        saved = out / "config.toml"
        if resume and saved.exists() and saved.read_text() != config.to_toml(cfg):
            _log(f"swing-mjx: error: --resume with a config that differs from {saved}")
            return 2
        saved.write_text(config.to_toml(cfg))
    prob = run.make_problem(cfg)
    res = run.optimise(prob, out, resume, log=_log)
    best, fitness = res["best_x"], float(res["best_f"])
    polish = _polish(prob, best)
    if polish is not None and polish["improved"]:
        best, fitness = polish["x"], polish["fitness"]
    rep, traj = analyse(prob, best)
    opt = cfg.optimiser
    result = {
        "objective": opt.objective,
        "variables": dict(zip(prob.names, map(float, best))),
        "fitness": fitness,
        "ga_fitness": float(res["best_f"]),
        "generations": int(opt.generations),
        "population": int(opt.population),
        "report": rep,
    }
    if polish is not None:
        result["polish"] = {k: v for k, v in polish.items() if k != "x"}
    if prob.golfer is not None:
        result["golfer_fit_r2"] = dict(zip(("torso", "arm", "club"), map(float, prob.golfer.r2)))
    print(json.dumps(result) if as_json else report.format_report(rep))
    if out is not None:
        _save_optimum(out, prob, res, result, traj, best)
    return 0


def sweep(cfg: config.Config, out: Path | None, quick: bool) -> int:
    from . import sweep as sw

    return sw.run_sweep(cfg, out, quick, log=_log)
