"""What the CLI's commands do, once the config has been validated."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import jax.numpy as jnp
import mujoco
import numpy as np

from . import config, contributions, outcomes, plots, report, run
from . import simulate as sim_mod


def _log(s: str) -> None:
    print(s, file=sys.stderr, flush=True)


def config_member(cfg: dict) -> np.ndarray:
    """The config's own timing vector (plus the scales for the validation objective)."""
    x = sim_mod.timing_vector(cfg)
    if cfg["optimiser"]["objective"] == "validate":
        x = np.concatenate([x, [cfg["timing"]["tm_scale"], cfg["timing"]["omega_scale"]]])
    return x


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
    """One member's report, with where its clubhead speed came from, and its full trajectory."""
    _, rep, _ = run.evaluate_member(prob, x)
    timing, p = prob.member(jnp.asarray(x), prob.sim.default_params)
    rows, qpos, qvel = (np.asarray(a) for a in prob.sim.trajectory(timing, p))
    rep.update(contributions.report(prob.sim.built, rows, qpos, qvel, rep["impact_time_s"]))
    return rep, (rows, qpos, qvel)


def write_swing(
    out: Path, prob: run.Problem, traj: tuple[np.ndarray, ...], rep: dict, name: str = ""
) -> list[Path]:
    """Trajectory (.npz), figures 6-9, the strobe and the speed-source figure of one swing."""
    out.mkdir(parents=True, exist_ok=True)
    rows, qpos, _ = traj
    t_imp = rep["impact_time_s"]
    n = len(rows) if t_imp is None else int(np.searchsorted(rows[:, 0], t_imp)) + 1
    pts = skeleton_points(prob.sim.built, qpos[:n])
    np.savez_compressed(
        out / f"{name}trajectory.npz",
        columns=np.array(sim_mod.COLUMNS),
        samples=rows,
        qpos=qpos,
        skeleton=pts,
        ball=prob.sim.built.ball,
        impact_time_s=np.nan if t_imp is None else t_imp,
    )
    paths = plots.swing_figures(rows, out, t_imp)
    paths.append(plots.strobe(pts, rows[:n, 0], prob.sim.built.ball, out))
    paths.append(plots.speed_sources(rep, out))
    return paths


def simulate(cfg: dict, out: Path | None, as_json: bool) -> int:
    prob = run.make_problem(cfg)
    x = config_member(cfg)
    rep, traj = analyse(prob, x)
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


def optimise(cfg: dict, out: Path | None, resume: bool, as_json: bool) -> int:
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        saved = out / "config.toml"
        if resume and saved.exists() and saved.read_text() != config.to_toml(cfg):
            _log(f"swing-mjx: error: --resume with a config that differs from {saved}")
            return 2
        saved.write_text(config.to_toml(cfg))
    prob = run.make_problem(cfg)
    res = run.optimise(cfg, out, resume, prob=prob, log=_log)
    best = res["best_x"]
    polish = None
    if cfg["optimiser"]["polish_steps"] > 0:
        from . import polish as pol

        polish = pol.polish(
            prob, best, int(cfg["optimiser"]["polish_steps"]), cfg["optimiser"]["polish_lr"], log=_log
        )
        if polish["improved"]:
            best = polish["x"]
    rep, traj = analyse(prob, best)
    result = {
        "objective": cfg["optimiser"]["objective"],
        "variables": dict(zip(prob.names, map(float, best))),
        "fitness": float(res["best_f"]) if polish is None or not polish["improved"] else polish["fitness"],
        "ga_fitness": float(res["best_f"]),
        "generations": int(cfg["optimiser"]["generations"]),
        "population": int(cfg["optimiser"]["population"]),
        "report": rep,
    }
    if polish is not None:
        result["polish"] = {k: v for k, v in polish.items() if k != "x"}
    if prob.golfer is not None:
        result["golfer_fit_r2"] = dict(zip(("torso", "arm", "club"), map(float, prob.golfer.r2)))
    if as_json:
        print(json.dumps(result))
    else:
        print(report.format_report(rep))
    if out is not None:
        run.write_history(out / "history.csv", res["history"])
        run.save_json(out / "best.json", result)
        write_swing(out, prob, traj, rep)
        plots.convergence(res["history"], out)
        if prob.golfer is not None:
            plots.golfer_fit(prob, best, out)
        print(
            f"results in {out}/: best.json, history.csv, trajectory.npz, figures (fig6-9, strobe, convergence)"
        )
    return 0


def sweep(cfg: dict, out: Path | None, quick: bool) -> int:
    from . import sweep as sw

    return sw.run_sweep(cfg, out, quick, log=_log)
