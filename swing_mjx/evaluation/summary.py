"""One swing's report, a plain dict (the JSON the CLI prints), from its streamed Summary.

Every report has a `status`: "impact" (the clubhead crossed the ball's plane toward the target
within `miss_tolerance` of the ball), "miss" (it crossed, `miss_distance_m` away), "no_impact" (it
never crossed; `short_of_ball_m`) or "diverged" (the simulation went non-finite: a smaller
`sim.dt`), and a `headline`, its first line in words. outputs/report.py renders it.
"""

from __future__ import annotations

from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .. import config
from ..measures import objectives
from ..names import JOINTS
from ..physics import simulate
from ..physics.simulate import COL, Summary
from ..search import problem

STATUSES = ("impact", "miss", "no_impact", "diverged")


def status(summary: Summary, ball: np.ndarray | None, miss_tolerance: float) -> dict:
    """The swing's status and, where it applies, how far it missed or stayed short (m)."""
    if not bool(summary.finite):
        return {"status": "diverged"}
    if not bool(summary.impact):
        out: dict[str, Any] = {"status": "no_impact"}
        if ball is not None:
            out["short_of_ball_m"] = float(objectives.short_of_ball(summary, jnp.asarray(ball)))
        return out
    if ball is None:
        return {"status": "impact"}
    miss = float(objectives.miss_distance(summary, jnp.asarray(ball)))
    return {"status": "impact" if miss <= miss_tolerance else "miss", "miss_distance_m": miss}


def swing_report(
    summary: Summary,
    fitness: float | None = None,
    penalties: dict | None = None,
    ball: np.ndarray | None = None,
    miss_tolerance: float = 0.03,
) -> dict:
    at = np.asarray(summary.at_impact, float)
    hit = bool(summary.impact) and bool(summary.finite)

    def v(k: str) -> float | None:
        return float(at[COL[k]]) if hit else None

    vel = [v("v_x"), v("v_y"), v("v_z")]
    out = {
        **status(summary, ball, miss_tolerance),
        "impact": hit,
        "finite": bool(summary.finite),
        "impact_time_s": v("t"),
        "clubhead_velocity_mps": vel,
        "clubhead_speed_mps": float(np.linalg.norm(vel)) if hit else None,
        "clubhead_point_at_impact_m": [v("rc_x"), v("rc_y"), v("rc_z")],
        "q_at_impact_deg": {j: v(f"q_{j}") for j in JOINTS},
        "peak_torque_nm": {j: float(x) for j, x in zip(JOINTS, np.asarray(summary.torque_peak))},
        "q_min_deg": {j: float(x) for j, x in zip(JOINTS, np.asarray(jnp.rad2deg(summary.q_min)))},
        "q_max_deg": {j: float(x) for j, x in zip(JOINTS, np.asarray(jnp.rad2deg(summary.q_max)))},
        "shaft_deflection_cm": {
            "toe_max": 100 * float(summary.toe_max),
            "toe_at_impact": 100 * v("toe") if hit else None,
            "lead_lag_min": 100 * float(summary.lead_min),
            "lead_at_impact": 100 * v("lead") if hit else None,
        },
        "swing_plane_deg": {"max": float(summary.plane_max), "at_impact": v("plane")},
        "face_angle_deg": v("face"),
        "dynamic_loft_deg": v("loft"),
        "loft_change_deg": v("loft_change"),
        "lie_change_deg": v("lie"),
        "radial_wrist_force_at_impact_n": v("radial"),
    }
    if fitness is not None:
        out["fitness"] = float(fitness)
    if penalties is not None:
        out["penalties"] = {k: float(x) for k, x in penalties.items()}
    return out


def with_step(r: dict) -> str:
    sw = r.get("simulated_with")
    return f", {step_text(sw)}" if sw else ""


def step_text(block: dict) -> str:
    return f"{block['integrator']}, dt {1000 * block['dt_s']:g} ms"


def headline(rep: dict) -> str:
    """One line on what happened at the ball (the report's swing; a diverged search says so first)."""
    st = rep.get("status", "impact" if rep["impact"] else "no_impact")
    search = rep.get("search")
    lead = ""
    if search and search["status"] == "diverged" and st != "diverged":
        lead = f"WARNING: the search's swing ({step_text(search)}) diverged: make sim.dt smaller. "
    if st == "diverged":
        sw = rep.get("simulated_with")
        at = f" ({step_text(sw)})" if sw else ""
        return lead + f"diverged: the report's swing{at} went non-finite (try a smaller sim.report_dt)"
    if st == "no_impact":
        near = rep.get("short_of_ball_m")
        far = f"; it came within {near:.3f} m of the ball" if near is not None else ""
        return lead + f"no impact: the clubhead never crossed the ball's plane toward the target{far}"
    t = rep["impact_time_s"]
    if st == "miss":
        return (
            lead
            + f"MISS: the clubhead crossed the ball's plane at {t:.3f} s, {rep['miss_distance_m']:.3f} m from the ball"
        )
    return lead + f"impact at {t:.3f} s"


def summary_report(
    obj: objectives.Objective,
    pen: config.Penalty,
    summary: simulate.Summary,
    ball: jax.Array,
    ball_cfg: config.Ball | None = None,
) -> tuple[dict, float]:
    """The report dict and the objective's fitness of one streamed summary (`ball_cfg`: the ball's
    settings, for an objective of its flight)."""
    f = float(objectives.score(obj, summary, ball, pen, ball_cfg))
    pens = (
        {k: float(v) for k, v in objectives.penalties(summary, ball, pen).items()} if obj.penalised else None
    )
    r = swing_report(summary, f, pens, np.asarray(ball), pen.miss_tolerance)
    r["objective"] = obj.name
    if obj.extra is not None:
        r.update(obj.extra(summary, ball_cfg))
    return r, f


def evaluate_member(
    prob: problem.Problem, genes: np.ndarray, base: simulate.Params | None = None
) -> tuple[simulate.Summary, dict, float]:
    """Full report of one member (its summary, report dict and fitness)."""
    timing, p = problem.member(prob, jnp.asarray(genes), prob.default_params if base is None else base)
    s = problem.summary_jit(prob.setup, timing, p, prob.ref)
    r, f = summary_report(prob.objective, prob.cfg.penalty, s, simulate.ball_of(prob.setup, p), prob.cfg.ball)
    return s, r, f
