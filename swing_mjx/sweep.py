"""Shaft stiffness sweep (the question of MacKenzie & Sprigings' sequel): per flex, re-optimise
the speed objective, and simulate one fixed swing with every shaft.

All flexible shafts share one compiled model and one compiled GA step: stiffness and damping are
traced `Params`, so a new shaft is new data, not a recompile; the fixed swing over every flex is a
single `vmap`. A rigid club has no shaft joints, so it is its own (second) model.
"""

from __future__ import annotations

import csv
import dataclasses
from collections.abc import Callable
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from . import config, controls, distributed, plots, report, run, shaft, simulate


def flex_params(cfg: config.Config, flex: str, base: simulate.Params) -> tuple[simulate.Params, float, float]:
    """Params for one flex, its requested cpm and the model's calibrated first-mode cpm."""
    sh = dataclasses.replace(cfg.shaft, flex=flex)
    k, d, f = shaft.calibrate(sh, cfg.segments)
    return (
        dataclasses.replace(base, stiffness=jnp.asarray(k), damping=jnp.asarray(d)),
        shaft.target_cpm(sh),
        f,
    )


COLS = (
    "flex",
    "cpm",
    "model_cpm",
    "k_butt",
    "k_mid",
    "k_tip",
    "run",
    "status",
    "fitness",
    "gx",
    "gy",
    "gz",
    "speed",
    "impact_time_s",
    "toe_at_impact_cm",
    "lead_at_impact_cm",
    "toe_max_cm",
    "lag_max_cm",
    "face_deg",
    "loft_deg",
)


def _row(flex, cpm, fcpm, k, kind, fit, rep) -> list:
    d = rep["shaft_deflection_cm"]
    v = rep["clubhead_velocity_mps"] if rep["impact"] else [np.nan] * 3
    return [
        flex,
        cpm,
        fcpm,
        *([k[0], k[2], k[4]] if k is not None else [np.nan] * 3),
        kind,
        rep["status"],
        fit,
        *v,
        rep["clubhead_speed_mps"],
        rep["impact_time_s"],
        d["toe_at_impact"],
        d["lead_at_impact"],
        d["toe_max"],
        d["lead_lag_min"],
        rep["face_angle_deg"],
        rep["dynamic_loft_deg"],
    ]


def _optimise_flexes(prob: run.Problem, params: dict, log: Callable[[str], None]) -> tuple[list, dict]:
    """Re-optimise the speed objective with each flexible shaft: one compiled GA step for all."""
    steps = run.make_steps(prob)
    opt = prob.cfg.optimiser
    rows, best = [], {}
    for f, (p, cpm, fcpm) in params.items():
        log(
            f"flex {f} ({cpm:.0f} cpm, model {fcpm:.1f} cpm): optimising {opt.generations} generations x {opt.population}"
        )
        res = run.optimise(prob, None, log=lambda s: None, base=p, step_fns=steps)
        same = [g for g, x in best.items() if np.array_equal(x, res["best_x"])]
        if same:
            # every flex's GA starts from the same seed (common random numbers): a short search
            # may end on the same member
            log(f"  the same optimum as {same[0]}: this search did not tell the shafts apart")
        best[f] = res["best_x"]
        _, rep, fit = run.evaluate_member(prob, res["best_x"], p)
        rows.append(_row(f, cpm, fcpm, np.asarray(p.stiffness), "optimised", fit, rep))
        lines = report.format_report(rep).splitlines()
        log("  " + lines[min(1, len(lines) - 1)])
    return rows, best


def _fixed_swing(prob: run.Problem, params: dict, x_fixed: np.ndarray) -> tuple[list, dict]:
    """One swing with every flexible shaft: a single vmap over the stacked shaft parameters."""
    flexes = list(params)
    stacked = jax.tree_util.tree_map(lambda *a: jnp.stack(a), *[params[f][0] for f in flexes])
    timing, _ = run.member(prob, jnp.asarray(x_fixed), prob.default_params)  # the speed genes: timing only
    batch = jax.jit(jax.vmap(simulate.summary, in_axes=(None, None, 0, None)), static_argnums=0)
    summ = batch(prob.setup, timing, stacked, prob.ref)
    rows, curves = [], {}
    for i, f in enumerate(flexes):
        _, cpm, fcpm = params[f]
        ball = np.asarray(simulate.ball_of(prob.setup, params[f][0]))
        rep = report.swing_report(
            jax.tree_util.tree_map(lambda a, i=i: a[i], summ),
            ball=ball,
            miss_tolerance=prob.cfg.penalty.miss_tolerance,
        )
        rows.append(_row(f, cpm, fcpm, np.asarray(params[f][0].stiffness), "fixed", np.nan, rep))
        t_i, p_i = run.member(prob, jnp.asarray(x_fixed), params[f][0])
        tr, _, _ = run.trajectory_jit(prob.setup, t_i, p_i)
        curves[f] = (np.asarray(tr), rep["impact_time_s"])
    return rows, curves


def format_table(table: list) -> str:
    """The sweep's rows as a fixed-width table with a header (what `sweep` prints on stdout)."""

    def cell(x) -> str:
        if x is None or (isinstance(x, float) and not np.isfinite(x)):
            return "-"
        return f"{x:.4g}" if isinstance(x, float) else str(x)

    cells = [list(COLS)] + [[cell(x) for x in r] for r in table]
    widths = [max(len(r[i]) for r in cells) for i in range(len(COLS))]
    return "\n".join("  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in cells)


def _write(out: Path, table: list, curves: dict) -> None:
    with open(out / "sweep.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLS)
        for r in table:
            w.writerow([f"{x:.5g}" if isinstance(x, float) else x for x in r])
    plots.sweep_figures(table, COLS, curves, out)


def run_sweep(cfg: config.Config, out: Path | None, quick: bool, log: Callable[[str], None] = print) -> int:
    sw = cfg.sweep
    gens, pop = (5, 64) if quick else (sw.generations, sw.population)
    cfg = config.merge(cfg, {"optimiser": {"generations": gens, "population": pop, "objective": "speed"}})
    writer = distributed.writer()  # every process searches, process 0 reports and writes
    if not writer:
        log, out = (lambda s: None), None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "config.toml").write_text(config.to_toml(cfg))
    prob = run.make_problem(config.merge(cfg, {"shaft": {"flex": "R"}}))
    params = {f: flex_params(cfg, f, prob.default_params) for f in sw.flexes if f != "rigid"}
    rows, best = _optimise_flexes(prob, params, log)
    if "rigid" in sw.flexes:
        rprob = run.make_problem(config.merge(cfg, {"shaft": {"flex": "rigid"}}))
        log(f"rigid club: optimising {gens} generations x {pop}")
        res = run.optimise(rprob, None, log=lambda s: None)
        _, rep, fit = run.evaluate_member(rprob, res["best_x"])
        rows.append(_row("rigid", np.inf, np.inf, None, "optimised", fit, rep))
    if not writer:
        return 0
    # the fixed swing: the R shaft's optimum, else the config's timing
    x_fixed = best.get("R", controls.ravel(controls.from_config(prob.objective.controls, cfg.timing), xp=np))
    fixed_rows, curves = _fixed_swing(prob, params, np.asarray(x_fixed))
    table = rows + fixed_rows
    print(format_table(table), flush=True)  # the results on stdout, progress on stderr
    if out is not None:
        _write(out, table, curves)
        log(f"results in {out}/: sweep.csv, sweep_deflections.png, sweep_vs_cpm.png, config.toml")
    return 0
