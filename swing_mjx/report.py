"""One swing's outcomes as a plain dict (the JSON the CLI prints), from a streamed Summary."""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np

from .names import JOINTS
from .simulate import COL, Summary


def swing_report(s: Summary, fitness: float | None = None, penalties: dict | None = None) -> dict:
    at = np.asarray(s.at_impact, float)
    hit = bool(s.impact)

    def v(k: str) -> float | None:
        return float(at[COL[k]]) if hit else None

    vel = [v("v_x"), v("v_y"), v("v_z")]
    out = {
        "impact": hit,
        "finite": bool(s.finite),
        "impact_time_s": v("t"),
        "clubhead_velocity_mps": vel,
        "clubhead_speed_mps": float(np.linalg.norm(vel)) if hit else None,
        "clubhead_point_at_impact_m": [v("rc_x"), v("rc_y"), v("rc_z")],
        "q_at_impact_deg": {j: v(f"q_{j}") for j in JOINTS},
        "peak_torque_nm": {j: float(x) for j, x in zip(JOINTS, np.asarray(s.torque_peak))},
        "q_min_deg": {j: float(x) for j, x in zip(JOINTS, np.asarray(jnp.rad2deg(s.q_min)))},
        "shaft_deflection_cm": {
            "toe_max": 100 * float(s.toe_max),
            "toe_at_impact": 100 * v("toe") if hit else None,
            "lead_lag_min": 100 * float(s.lead_min),
            "lead_at_impact": 100 * v("lead") if hit else None,
        },
        "swing_plane_deg": {"max": float(s.plane_max), "at_impact": v("plane")},
        "face_angle_deg": v("face"),
        "dynamic_loft_deg": v("loft"),
        "radial_wrist_force_at_impact_n": v("radial"),
    }
    if fitness is not None:
        out["fitness"] = float(fitness)
    if penalties is not None:
        out["penalties"] = {k: float(x) for k, x in penalties.items()}
    return out


def format_report(r: dict) -> str:
    """A short human-readable summary."""
    if not r["impact"]:
        return "no impact within the horizon (the clubhead never crossed the ball's plane toward the target)"
    vx, vy, vz = r["clubhead_velocity_mps"]
    q = r["q_at_impact_deg"]
    d = r["shaft_deflection_cm"]
    lines = [
        f"impact at {r['impact_time_s']:.3f} s",
        f"clubhead velocity  Gx {vx:6.1f}  Gy {vy:6.1f}  Gz {vz:6.1f} m/s  (speed {r['clubhead_speed_mps']:.1f})",
        "angles at impact   " + "  ".join(f"{k} {x:6.1f}" for k, x in q.items()) + " deg",
        "peak torques       " + "  ".join(f"{k} {x:5.0f}" for k, x in r["peak_torque_nm"].items()) + " N m",
        f"shaft deflection   toe max {d['toe_max']:.1f}, toe at impact {d['toe_at_impact']:.1f}, "
        f"lag max {d['lead_lag_min']:.1f}, lead at impact {d['lead_at_impact']:.1f} cm",
        f"swing plane        max {r['swing_plane_deg']['max']:.1f}, at impact {r['swing_plane_deg']['at_impact']:.1f} deg",
        f"face angle {r['face_angle_deg']:.1f} deg (open +), dynamic loft {r['dynamic_loft_deg']:.1f} deg, "
        f"radial wrist force {r['radial_wrist_force_at_impact_n']:.0f} N",
    ]
    split = r.get("velocity_contribution_mps")
    if split:
        lines.append(
            "speed sources      "
            + "  ".join(f"{k} ({v[0]:.1f}, {v[1]:.1f}, {v[2]:.1f})" for k, v in split.items())
            + " m/s"
        )
    if "generator_work_j" in r:
        lines.append(
            "generator work     " + "  ".join(f"{k} {w:.0f}" for k, w in r["generator_work_j"].items()) + " J"
        )
    if "fitness" in r:
        lines.append(
            f"fitness {r['fitness']:.2f} m/s; penalties "
            + ", ".join(f"{k} {x:.2f}" for k, x in r.get("penalties", {}).items())
        )
    return "\n".join(lines)
