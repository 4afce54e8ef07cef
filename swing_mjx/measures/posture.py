"""The golfer's posture at the address and at impact, where a biomechanist looks first.

A model whose checks pass from a pose no golfer takes is not a golfer's swing, so every report
measures the pose itself and holds it against a driver's (`ADDRESS_RANGES`, `IMPACT_RANGES`; the
sources are in docs/checks.md, "The golfer's posture"):

* at the address: the hub's height (the top of the spine), the club's lie (the angle between the
  shaft and the head's sole line, which the geometry lays flat on the ground there, so with the
  sole flat the shaft stands at this angle), and the ball's horizontal distance from the hub;
* at impact: the height of the grip's butt (the club's proximal end, at the wrist joint, where the
  model's club begins) above the ground, and the shaft's angle below horizontal (the line from the
  butt to the clubhead point `r_c`, as a camera would draw it);
* through the downswing: how far the clubhead point rises above its height at the top before it
  comes down (`head_rise_m`): a golfer's clubhead falls from the top.

The ground is the plane `z = 0` (the ball sits at `geometry.ball_height` above it). Impact values
are interpolated between the two steps that bracket the impact, like every other impact value.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from ..physics import model
from ..physics.simulate import COL
from .contributions import bracket
from .trajectory import Trajectory

# A driver's address and impact for the paper's 1.83 m golfer (docs/checks.md): not the paper's
# checks, so not counted in `checks_passed`.
ADDRESS_RANGES = {
    "hub_height_m": model.HUB_HEIGHT_M,
    "lie_deg": (56.0, 60.0),
    "ball_out_m": (0.85, 1.15),
}
IMPACT_RANGES = {
    "butt_height_m": (0.75, 1.05),
    "shaft_below_horizontal_deg": (45.0, 65.0),
    "head_rise_m": (-math.inf, 0.2),
}


def _elevation_deg(vector: np.ndarray) -> float:
    return float(np.degrees(np.arctan2(vector[2], np.hypot(vector[0], vector[1]))))


def _pose(built: model.Built, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The butt (the wrist joint), Club_Proximal's axes (columns) and `r_c` at one `qpos`."""
    m = built.mj
    d = mujoco.MjData(m)
    d.qpos[:] = qpos
    mujoco.mj_kinematics(m, d)
    prox, distal = m.body("club_proximal").id, m.body("club_distal").id
    rc = d.xpos[distal] + d.xmat[distal].reshape(3, 3)[:, 2] * built.head_depth
    return d.xpos[prox].copy(), d.xmat[prox].reshape(3, 3).copy(), rc


def club_lie_deg(shaft_up: np.ndarray, sole_line: np.ndarray) -> float:
    """The angle (deg) between the shaft, pointing from the head to the butt, and the sole line,
    pointing from the toe to the heel (`sole_line` points toward the toe)."""
    cosine = -float(shaft_up @ sole_line) / (np.linalg.norm(shaft_up) * np.linalg.norm(sole_line))
    return math.degrees(math.acos(max(-1.0, min(1.0, cosine))))


def address(built: model.Built) -> dict[str, float]:
    """The address's hub height (m), the club's lie there (deg) and the ball's horizontal distance
    from the hub (m)."""
    qpos = model.paper_q_to_qpos(built.address_q, built.mj.nq)
    _, axes, _ = _pose(built, qpos)
    hub = built.geom.hub
    return {
        "hub_height_m": float(hub[2]),
        "lie_deg": club_lie_deg(-axes[:, 2], axes @ built.geom.sole_line),
        "ball_out_m": float(np.hypot(*(built.ball - hub)[:2])),
    }


def head_rise(head_height: np.ndarray) -> float:
    """How far (m) the clubhead point rises above its first height over `head_height` (m)."""
    return float(np.max(head_height) - head_height[0])


def impact(built: model.Built, rows: np.ndarray, qpos: np.ndarray, t_impact: float) -> dict[str, float]:
    """The butt's height (m) and the shaft's angle below horizontal (deg) at impact, and the
    clubhead's rise above its height at the top before impact (m; the rows' clubhead point, rows
    as simulate.COLUMNS with `qpos` the same states)."""
    k, alpha = bracket(rows[:, COL["t"]], t_impact)
    (butt_a, _, rc_a), (butt_b, _, rc_b) = _pose(built, qpos[k - 1]), _pose(built, qpos[k])
    butt, rc = butt_a + alpha * (butt_b - butt_a), rc_a + alpha * (rc_b - rc_a)
    return {
        "butt_height_m": float(butt[2]),
        "shaft_below_horizontal_deg": -_elevation_deg(rc - butt),
        "head_rise_m": head_rise(rows[:k, COL["rc_z"]]),
    }


def within(values: dict[str, float], ranges: dict[str, tuple[float, float]]) -> dict[str, bool]:
    """Each value against its range (a missing or non-finite value is outside)."""
    out = {}
    for key, (lo, hi) in ranges.items():
        v = values.get(key)
        out[key] = v is not None and math.isfinite(v) and lo <= v <= hi
    return out


def report(traj: Trajectory) -> dict[str, dict]:
    """`posture` for a swing report: the address's and the impact's measures, each with its range
    and whether it lies inside (`impact` is null without an impact)."""
    at_address = address(traj.built)
    out: dict[str, dict | None] = {
        "address": {
            "values": at_address,
            "ranges": ADDRESS_RANGES,
            "pass": within(at_address, ADDRESS_RANGES),
        }
    }
    if traj.t_impact is None:
        out["impact"] = None
        return {"posture": out}
    at_impact = impact(traj.built, traj.rows, traj.qpos, traj.t_impact)
    out["impact"] = {"values": at_impact, "ranges": IMPACT_RANGES, "pass": within(at_impact, IMPACT_RANGES)}
    return {"posture": out}


def format_posture(posture: dict) -> list[str]:
    """Text-report lines: each measure with its value and range, flagged where outside (a report
    read back from its JSON writes an open end of a range as null)."""
    lines = []
    for when in ("address", "impact"):
        block = posture.get(when)
        if not block:
            continue
        parts = []
        for key, v in block["values"].items():
            lo, hi = block["ranges"][key]
            flag = "" if block["pass"][key] else " OUTSIDE"
            open_low = lo is None or not math.isfinite(lo)  # a report read back from JSON: null
            rng = f"<= {hi:g}" if open_low else f"{lo:g}..{hi:g}"
            parts.append(f"{key} {v:.3g} ({rng}{flag})")
        lines.append(f"posture at {when:8s} " + ", ".join(parts))
    return lines
