"""One swing's report (evaluation/summary.py and evaluation/analysis.py make it) as text and as
JSON, and an optimisation's result as text. `to_json` writes strict JSON: non-finite numbers
become null.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from .. import rundir
from ..evaluation import summary
from ..measures import checks, energy, loads, objectives, posture
from ..physics import model


def sensitivity_line(sens: dict | None, unit: str) -> str | None:
    """The text report's line, or None."""
    if not sens:
        return None
    return (
        f"timing sensitivity one gene moved {sens['shift_ms']:g} ms: worst loss {sens['worst_loss']:.2f} {unit} "
        f"({sens['worst_gene']} {sens['worst_shift_ms']:+g} ms), median {sens['median_loss']:.2f}"
    )


def to_json(obj: Any, indent: int | None = None) -> str:
    """Strict JSON (RFC 8259): NaN and infinities as null."""

    def clean(x: Any) -> Any:
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, (list, tuple)):
            return [clean(v) for v in x]
        if isinstance(x, (np.generic, np.ndarray)):
            return clean(x.tolist())
        if isinstance(x, float) and not math.isfinite(x):
            return None
        return x

    return json.dumps(clean(obj), indent=indent, allow_nan=False)


def search_line(rep: dict) -> str | None:
    """The search setting's status and fitness, where the report's swing was re-simulated."""
    search = rep.get("search")
    if not search:
        return None
    f = search.get("fitness")
    fit = f", fitness {f:.2f}" if f is not None and math.isfinite(f) and f > objectives.WORST else ""
    st = search["status"]
    if st == "miss" and search.get("miss_distance_m") is not None:
        st = f"miss by {100 * search['miss_distance_m']:.1f} cm"  # beyond penalty.miss_tolerance
    return f"search's swing     {st} ({summary.step_text(search)}){fit}"


def _impact_lines(r: dict) -> list[str]:
    vx, vy, vz = r["clubhead_velocity_mps"]
    q = r["q_at_impact_deg"]
    d = r["shaft_deflection_cm"]
    return [
        f"clubhead velocity  Gx {vx:6.1f}  Gy {vy:6.1f}  Gz {vz:6.1f} m/s  (speed {r['clubhead_speed_mps']:.1f})",
        "angles at impact   " + "  ".join(f"{k} {x:6.1f}" for k, x in q.items()) + " deg",
        "peak torques       " + "  ".join(f"{k} {x:5.0f}" for k, x in r["peak_torque_nm"].items()) + " N m",
        f"shaft deflection   toe max {d['toe_max']:.1f}, toe at impact {d['toe_at_impact']:.1f}, "
        f"lag max {d['lead_lag_min']:.1f}, lead at impact {d['lead_at_impact']:.1f} cm",
        f"swing plane        max {r['swing_plane_deg']['max']:.1f}, at impact {r['swing_plane_deg']['at_impact']:.1f} deg",
        f"face angle {r['face_angle_deg']:.1f} deg (open +), dynamic loft {r['dynamic_loft_deg']:.1f} deg "
        f"({r['loft_change_deg']:+.1f} from static), lie change {r['lie_change_deg']:+.1f} deg (toe up +), "
        f"radial wrist force {r['radial_wrist_force_at_impact_n']:.0f} N",
    ]


def address_line(address: dict) -> str:
    """The address the geometry implies: the hub's height (flagged outside a driver address's
    `model.HUB_HEIGHT_M`), the ball's horizontal distance from the hub, the paper angles there and
    the wrist hinge's angle from the face normal."""
    h = address["hub_height_m"]
    lo, hi = model.HUB_HEIGHT_M
    flag = "" if model.driver_address(h) else f" (NOT a driver address: {lo:g}-{hi:g})"
    out = math.hypot(address["ball_m"][0], address["ball_m"][1])
    q = "  ".join(f"{k} {x:.1f}" for k, x in address["q_deg"].items())
    return (
        f"address            hub {h:.2f} m up{flag}, ball {out:.2f} m out; {q} deg; "
        f"hinge {address['wrist_hinge_to_face_deg']:.1f} deg from the face normal"
    )


def ball_lines(ball: dict) -> list[str]:
    """The ball's launch and flight (objective `carry`)."""
    landed = "" if ball["landed"] else " (not landed within ball.flight_horizon)"
    half = ball.get("fairway_half_width_m")
    line = (
        []
        if half is None
        else [
            f"ball on its line   {ball['on_line_m']:.1f} m (carry {ball['downrange_m']:.1f} m along the line, "
            f"{'inside' if abs(ball['lateral_m']) <= half else 'OUTSIDE'} the fairway's +-{half:.0f} m); "
            f"aerodynamics {ball['aero']}"
        ]
    )
    return [
        f"ball launch        {ball['ball_speed_mps']:.1f} m/s at {ball['launch_angle_deg']:.1f} deg up, "
        f"{ball['launch_direction_deg']:+.1f} deg toward +y; backspin {ball['backspin_rpm']:.0f} rpm, "
        f"sidespin {ball['sidespin_rpm']:+.0f} rpm"
        + ("" if "spin_axis_deg" not in ball else f" (spin axis {ball['spin_axis_deg']:+.1f} deg)"),
        f"ball flight        carry {ball['carry_m']:.1f} m{landed}, lateral {ball['lateral_m']:+.1f} m, "
        f"apex {ball['apex_m']:.1f} m, landing {ball['landing_angle_deg']:.1f} deg after {ball['flight_time_s']:.2f} s",
        *line,
    ]


def _source_lines(rep: dict) -> list[str]:
    """Where the speed came from: the velocity split, the shaft's kick, the generators' peaks and
    their work."""
    out: list[str] = []
    split = rep.get("velocity_contribution_mps")
    if split:
        out.append(
            "speed sources      "
            + "  ".join(f"{k} ({v[0]:.1f}, {v[1]:.1f}, {v[2]:.1f})" for k, v in split.items())
            + " m/s"
        )
    if rep.get("kick_mps") is not None:
        out.append(
            f"kick               {rep['kick_mps']:+.2f} m/s: the lead/lag deflection's rate at impact "
            "(MacKenzie's thesis, its fast golfer's regular shaft: 10.51)"
        )
    if "peak_torque_joint_speed_radps" in rep:
        out.append(
            "at the peaks       "
            + "  ".join(
                f"{k} {rep['peak_torque_time_s'][k]:.3f} s {w:+.2f}"
                for k, w in rep["peak_torque_joint_speed_radps"].items()
            )
            + " rad/s (joint speed; < 0: lengthening)"
        )
    if "generator_work_j" in rep:
        out.append(
            "generator work     "
            + "  ".join(f"{k} {w:.0f}" for k, w in rep["generator_work_j"].items())
            + " J"
        )
    return out


def format_report(rep: dict) -> str:
    """A short human-readable summary: what happened at the ball, the impact's figures where there
    was one, the search's own swing, the address the geometry implies, where the speed came from,
    the golfer's posture and the grip's load, the RMSE to a golfer, the paper's checks, and the fitness (with the penalties of an objective
    that has them)."""
    lines = [summary.headline(rep)] + (_impact_lines(rep) if rep["impact"] else [])
    if search_line(rep):
        lines.append(search_line(rep))
    if rep.get("address"):
        lines.append(address_line(rep["address"]))
    if rep.get("posture"):
        lines += posture.format_posture(rep["posture"])
    if rep.get("grip_load"):
        lines.append(loads.format_grip(rep["grip_load"]))
    lines += _source_lines(rep)
    if rep.get("energy_budget_j"):
        lines.append(energy.format_energy(rep["energy_budget_j"]))
    if rep.get("ball"):
        lines += ball_lines(rep["ball"])
    if "rmse_deg" in rep:
        lines.append(
            "RMSE to the golfer " + "  ".join(f"{k} {x:.2f}" for k, x in rep["rmse_deg"].items()) + " deg"
        )
    if "checks" in rep:
        found = checks.format_checks(rep["checks"])
        lines += found if rep["impact"] else found[:1]  # without an impact, only the count
    if "fitness" in rep:
        unit = objectives.get(rep.get("objective", "speed")).unit
        fit = f"fitness {rep['fitness']:.2f} {unit} (the report's swing{summary.with_step(rep)})"
        if rep.get("penalties"):
            fit += "; penalties " + ", ".join(f"{k} {x:.2f}" for k, x in rep["penalties"].items())
        lines.append(fit)
    sens = sensitivity_line(rep.get("timing_sensitivity"), objectives.get(rep.get("objective", "speed")).unit)
    if sens:
        lines.append(sens)
    return "\n".join(lines)


BEST_KNOWN_TOLERANCE = 0.01  # fitness units: a run this close to the best known has reached it


def best_known_line(known: dict) -> str:
    """The run's optimum against its problem's best known: reached, below it (another optimum, since
    the search's answer depends on its seed and its machine, or a search stopped before it
    converged), or above it (a new best, to be earned)."""
    head = (
        f"best known         {known['search_fitness']:.3f} at the search's step, "
        f"{known['report_fitness']:.3f} by the report ({known['date']}): "
    )
    below = known["below"]
    if abs(below) <= BEST_KNOWN_TOLERANCE:
        return head + "this run reached it"
    if below > 0:
        return (
            head
            + f"this run ended {below:.3f} below it: another optimum, or a search stopped early (experiments/2026-12-17_strategies/README.md)"
        )
    return head + f"this run is {-below:.3f} above it: earn it again (experiments/2026-12-22_best_known)"


def format_result(result: dict) -> str:
    """An optimisation's result: its best swing's report, and for a validation run the recovered
    scales and the golfer fit's R^2."""
    text = format_report(result["report"])
    stopped = result.get("stopped", "generations")
    if stopped != "generations":
        why = (
            "optimiser.plateau_generations, plateau_tolerance"
            if stopped == "plateau"
            else f"the strategy's test {stopped}"
        )
        text += (
            f"\nconverged          stopped after generation {result['generations_run']} of {result['generations']} "
            f"({why})"
        )
    if result.get("restarts"):
        fired = ", ".join(f"{k} {n}" for k, n in result["restarts"].items() if n) or "none"
        text += f"\nrestarts           {sum(result['restarts'].values())} ({fired})"
    if result.get("polish"):
        pol = result["polish"]
        text += (
            f"\npolish ({pol.get('method', 'adam')})     {pol['ga_fitness']:.3f} -> {pol['fitness']:.3f} "
            f"({pol['gain']:+.3f}{'' if pol['improved'] else ', the search kept'})"
        )
        if pol.get("stopped"):  # cut short by its own tests (polish.local_cmaes)
            text += f", stopped after generation {pol['generations_run']}: {pol['stopped']}"
    if result.get("best_known"):
        text += "\n" + best_known_line(result["best_known"])
    if result.get("timing_jitter"):
        tj = result["timing_jitter"]
        text += (
            f"\ntiming jitter      fitness {result['fitness']:.3f}: the mean over {tj['samples']} swings, "
            f"each onset and duration moved by N(0, {tj['ms']:g} ms)"
        )
    v = result.get("variables", {})
    if "tm_scale" in v:
        text += f"\nrecovered scales   Tm x{v['tm_scale']:.3f}, omega_max x{v['omega_scale']:.3f}"
    if "golfer_fit_r2" in result:
        r2 = result["golfer_fit_r2"]
        text += "\ngolfer fit R^2     " + "  ".join(f"{k} {x:.4f}" for k, x in r2.items())
    if "golfer_cutoff_hz" in result:
        cut = result["golfer_cutoff_hz"]
        noise = result.get("golfer_noise_deg")
        text += "\ngolfer filter      " + "  ".join(
            f"{k} {x:g} Hz" + (f" (noise {noise[k]:.2f} deg)" if noise else "") for k, x in cut.items()
        )
    return text


def save_json(path: Path, obj: dict) -> None:
    """`obj` as strict JSON at `path`, written atomically."""
    rundir.write_atomic(path, lambda tmp: tmp.write_text(to_json(obj, indent=2)))
