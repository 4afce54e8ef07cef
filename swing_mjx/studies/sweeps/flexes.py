"""The flex sweep's extra: one fixed swing with every shaft, beside each flex's own optimum.

A sweep whose only axis is `shaft.flex` (`sweep.flexes`, the default sweep) also simulates the R
shaft's optimum (else the config's timing) with every flexible shaft: the shaft's own effect on one
swing, with the golfer's timing held, each on MuJoCo's C engine at the search's step.
Its rows are in the old sweep's columns (`COLS`): the optimised flexes, then the fixed swing.
"""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path

import jax.numpy as jnp
import numpy as np

from ... import config
from ...evaluation import analysis
from ...outputs import plots
from ...physics import controls, model, shaft, simulate
from ...search import problem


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


def row(flex, cpm, fcpm, stiffness, kind, fit, rep) -> list:
    d = rep["shaft_deflection_cm"]
    v = rep["clubhead_velocity_mps"] if rep["impact"] else [np.nan] * 3
    return [
        flex,
        cpm,
        fcpm,
        *([stiffness[0], stiffness[2], stiffness[4]] if stiffness is not None else [np.nan] * 3),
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


def fixed_swing(prob: problem.Problem, params: dict, x_fixed: np.ndarray) -> tuple[list, dict]:
    """One swing with every flexible shaft, each on MuJoCo's C engine at the search's step: a
    trajectory a flex, nothing to compile (as one MJX batch it compiled the swing twice, about
    two thirds of a quick sweep's time)."""
    genes = controls.unravel(prob.objective.controls, np.asarray(x_fixed, float))
    rows, curves = [], {}
    for f, (p, cpm, fcpm) in params.items():
        c = config.merge(prob.cfg, {"shaft": {"flex": f}})
        rep, _, traj = analysis.native_swing(prob, genes, c, model.build(c))
        rows.append(row(f, cpm, fcpm, np.asarray(p.stiffness), "fixed", np.nan, rep))
        curves[f] = (traj.rows, rep["impact_time_s"])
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


def write(out: Path, table: list, curves: dict) -> list[Path]:
    """The fixed swing's table (`sweep_fixed.csv`) and figures, beside the optimised rows."""
    with open(out / "sweep_fixed.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLS)
        for r in table:
            w.writerow([f"{x:.5g}" if isinstance(x, float) else x for x in r])
    return plots.sweep_figures(table, COLS, curves, out)
