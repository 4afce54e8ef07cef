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

from . import config, plots, report, run, shaft, simulate


def flex_params(cfg: dict, flex: str, base: simulate.Params) -> tuple[simulate.Params, float, float]:
    """Params for one flex, its requested cpm and the model's calibrated first-mode cpm."""
    c = config.merge(cfg, {"shaft": {"flex": flex}})
    k, d, f = shaft.calibrate(c)
    return (
        dataclasses.replace(base, stiffness=jnp.asarray(k), damping=jnp.asarray(d)),
        shaft.target_cpm(c),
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


def run_sweep(cfg: dict, out: Path | None, quick: bool, log: Callable[[str], None] = print) -> int:
    sw = cfg["sweep"]
    gens, pop = (5, 64) if quick else (sw["generations"], sw["population"])
    cfg = config.merge(cfg, {"optimiser": {"generations": gens, "population": pop, "objective": "speed"}})
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "config.toml").write_text(config.to_toml(cfg))
    flex_cfg = config.merge(cfg, {"shaft": {"flex": "R"}})
    prob = run.make_problem(flex_cfg)
    steps = run.make_steps(flex_cfg, prob)
    base = prob.sim.default_params
    rows, curves, fixed_rows = [], {}, []
    flexes = [f for f in sw["flexes"] if f != "rigid"]
    params = {f: flex_params(cfg, f, base) for f in flexes}
    best_by_flex = {}
    for f in flexes:
        p, cpm, fcpm = params[f]
        log(f"flex {f} ({cpm:.0f} cpm, model {fcpm:.1f} cpm): optimising {gens} generations x {pop}")
        res = run.optimise(flex_cfg, None, prob=prob, log=lambda s: None, base=p, step_fns=steps)
        best_by_flex[f] = res["best_x"]
        _, rep, fit = run.evaluate_member(prob, res["best_x"], p)
        rows.append(_row(f, cpm, fcpm, np.asarray(p.stiffness), "optimised", fit, rep))
        log("  " + report.format_report(rep).splitlines()[1])
    if "rigid" in sw["flexes"]:
        rig_cfg = config.merge(cfg, {"shaft": {"flex": "rigid"}})
        rprob = run.make_problem(rig_cfg)
        log(f"rigid club: optimising {gens} generations x {pop}")
        res = run.optimise(rig_cfg, None, prob=rprob, log=lambda s: None)
        _, rep, fit = run.evaluate_member(rprob, res["best_x"])
        rows.append(_row("rigid", np.inf, np.inf, None, "optimised", fit, rep))
    # one fixed swing (the R shaft's optimum, else the config's timing) with every flexible shaft:
    # a single vmap over the stacked shaft parameters
    x_fixed = best_by_flex.get("R", simulate.timing_vector(cfg))
    stacked = jax.tree_util.tree_map(lambda *a: jnp.stack(a), *[params[f][0] for f in flexes])
    timing = jnp.broadcast_to(jnp.asarray(x_fixed[:8]), (len(flexes), 8))
    summ = prob.sim.batch_summary(timing, stacked, prob.ref)
    for i, f in enumerate(flexes):
        s_i = jax.tree_util.tree_map(lambda a, i=i: a[i], summ)
        rep = report.swing_report(s_i)
        _, cpm, fcpm = params[f]
        fixed_rows.append(_row(f, cpm, fcpm, np.asarray(params[f][0].stiffness), "fixed", np.nan, rep))
        tr, _, _ = prob.sim.trajectory(jnp.asarray(x_fixed[:8]), params[f][0])
        curves[f] = (np.asarray(tr), rep["impact_time_s"])
    table = rows + fixed_rows
    for r in table:
        log("  ".join(str(round(x, 2)) if isinstance(x, float) else str(x) for x in r))
    if out is not None:
        with open(out / "sweep.csv", "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(COLS)
            for r in table:
                w.writerow([f"{x:.5g}" if isinstance(x, float) else x for x in r])
        plots.sweep_figures(table, COLS, curves, out)
        print(f"results in {out}/: sweep.csv, sweep_deflections.png, sweep_vs_cpm.png")
    return 0
