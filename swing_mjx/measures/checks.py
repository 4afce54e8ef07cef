"""The paper's mechanisms as named checks of one swing (MacKenzie & Sprigings 2009, sec. 3.2).

The paper's optimised swing is described less by its numbers than by how it makes them: the order
in which the generators engage, what each does to the shaft, how the club turns about the arm.
Each `Check` reads one quantity of a simulated swing (a `Swing`: the trajectory up to impact, the
generators' timing and the report's impact values) and holds it against a range drawn from the
text; `evaluate` gives every check's value and pass/fail, `score` the summed shortfall (each in its
own scale, 0 when all pass). docs/checks.md gives the sentence of the paper each one follows.

The club's roll about the arm is measured, not assumed: the club's angular velocity along the lead
arm's long axis (positive in the sense `M_Arm` drives, the arm's external rotation), integrated from
the top to impact on MuJoCo's C engine.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import mujoco
import numpy as np

from ..names import JOINTS
from ..physics import model
from ..physics.simulate import COL
from . import posture
from .trajectory import Trajectory

NAN = float("nan")
BUMP_WINDOW_S = 0.04  # the toe-up bump is looked for this long after M_Wrist's onset
ARM, WRIST = JOINTS.index("arm"), JOINTS.index("wrist")


@dataclass(frozen=True)
class Swing:
    """What the checks read (cm, deg, s, m/s), all up to impact."""

    t: np.ndarray  # (n,) s
    toe: np.ndarray  # (n,) cm, toe-up +
    lead: np.ndarray  # (n,) cm, lead +, lag -
    q_arm: np.ndarray  # (n,) deg
    qd: np.ndarray  # (n, 4) rad/s
    t_impact: float
    onset: np.ndarray  # (4,) s, in JOINTS order
    roll_deg: float  # the club's roll about the arm, top to impact
    report: dict  # the swing's report (impact values, peaks, penalties, speed split)


@dataclass(frozen=True)
class Check:
    name: str
    unit: str
    lo: float
    hi: float
    scale: float  # a shortfall of one scale unit counts 1 in `score`
    measure: Callable[[Swing], float]
    what: str  # one line for the text report and docs

    def passes(self, value: float) -> bool:
        """Whether a measured `value` lies in the check's range (a missing value, NaN, fails)."""
        return math.isfinite(value) and self.lo <= value <= self.hi


def _at(sw: Swing, t: float, x: np.ndarray) -> float:
    return float(np.interp(t, sw.t, x))


def _window(sw: Swing, t0: float, t1: float) -> np.ndarray:
    return (sw.t >= t0) & (sw.t <= min(t1, sw.t_impact))


def _vel(sw: Swing, i: int) -> float:
    return sw.report["clubhead_velocity_mps"][i]


def wrist_share(swing: Swing) -> float:
    split = swing.report.get("velocity_contribution_mps") or {}
    gx = _vel(swing, 0)
    return split["wrist"][0] / gx if split and gx else NAN


def toe_bump(swing: Swing) -> float:
    """The largest toe-up rise (cm) within 40 ms after M_Wrist's onset: the toe at each step above
    the lowest toe before it in that window (the onset's value included). A bump on a falling curve
    counts, as in the paper's fig. 9, where the shaft "recovered from the toe-up deflection and
    moved steadily" toward toe-down when M_Wrist's bump came; a curve that only falls gives 0."""
    on = float(swing.onset[WRIST])
    w = _window(swing, on, on + BUMP_WINDOW_S)
    if not w.any():
        return NAN
    toe = np.concatenate([[_at(swing, on, swing.toe)], swing.toe[w]])
    return float(np.max(toe - np.minimum.accumulate(toe)))


def lag_growth(swing: Swing) -> float:
    """How much more lag (cm) the shaft takes after M_Arm's onset than it had at the onset."""
    on = float(swing.onset[ARM])
    w = _window(swing, on, swing.t_impact)
    return float(_at(swing, on, swing.lead) - swing.lead[w].min()) if w.any() else NAN


def _t_of(sw: Swing, x: np.ndarray) -> float:
    return float(sw.t[int(np.argmax(x))])


def toe_max_fraction(swing: Swing) -> float:
    """When the largest toe-up comes, as a fraction of the time to impact."""
    return _t_of(swing, swing.toe) / swing.t_impact


def toe_before_lag(swing: Swing) -> float:
    """Time (s) from the largest toe-up to the largest lag (positive: toe-up first)."""
    return _t_of(swing, -swing.lead) - _t_of(swing, swing.toe)


def lag_before_impact_ms(swing: Swing) -> float:
    return 1000.0 * (swing.t_impact - _t_of(swing, -swing.lead))


def early_lead(swing: Swing) -> float:
    """The largest lead deflection (cm) in the first half of the downswing."""
    w = _window(swing, 0.0, swing.t_impact / 2)
    return float(swing.lead[w].max())


def _sequence(times: np.ndarray) -> float:
    """How far (s) times in JOINTS order break torso <= shoulder <= the earlier of arm and wrist."""
    return max(times[0] - times[1], 0.0) + max(times[1] - min(times[2], times[3]), 0.0)


def peak_speed_sequence(swing: Swing) -> float:
    return _sequence(swing.t[np.argmax(swing.qd, axis=0)])


def q_arm_dip(swing: Swing) -> float:
    """The smallest Q_Arm (deg) between 0.05 and 0.25 s (the paper: a dip below 0 at 0.1-0.2 s)."""
    w = _window(swing, 0.05, 0.25)
    return float(swing.q_arm[w].min()) if w.any() else NAN


def _deflection(key: str) -> Callable[[Swing], float]:
    return lambda sw: sw.report["shaft_deflection_cm"][key]


CHECKS = (
    Check("gx_mps", "m/s", 38.0, 46.0, 1.0, lambda sw: _vel(sw, 0), "Gx at impact (paper 41.9)"),
    Check("gy_mps", "m/s", -math.inf, 0.0, 1.0, lambda sw: _vel(sw, 1), "Gy < 0: inside-out (paper -7.2)"),
    Check("gz_mps", "m/s", 0.0, math.inf, 1.0, lambda sw: _vel(sw, 2), "Gz > 0: ascending (paper +6.1)"),
    Check("wrist_share", "of Gx", -math.inf, 0.15, 0.05, wrist_share, "the wrist's share of Gx: minor"),
    Check(
        "toe_bump_after_wrist_cm",
        "cm",
        0.2,
        math.inf,
        0.2,
        toe_bump,
        "a toe-up bump within 40 ms of M_Wrist's onset",
    ),
    Check("lag_growth_after_arm_cm", "cm", 1.0, math.inf, 1.0, lag_growth, "lag grows after M_Arm's onset"),
    Check("toe_max_cm", "cm", 3.0, 12.0, 2.0, _deflection("toe_max"), "the largest toe-up (paper 7.3)"),
    Check(
        "toe_max_when",
        "of t_impact",
        -math.inf,
        0.5,
        0.1,
        toe_max_fraction,
        "... in the first half of the downswing",
    ),
    Check("toe_max_before_lag_s", "s", 0.0, math.inf, 0.02, toe_before_lag, "... before the largest lag"),
    Check(
        "toe_at_impact_cm",
        "cm",
        -5.0,
        -0.5,
        1.0,
        _deflection("toe_at_impact"),
        "toe-down at impact (paper -2.1)",
    ),
    Check("lag_max_cm", "cm", -8.0, -2.0, 2.0, _deflection("lead_lag_min"), "the largest lag (paper -4.0)"),
    Check(
        "lag_max_before_impact_ms",
        "ms",
        20.0,
        80.0,
        10.0,
        lag_before_impact_ms,
        "... 20-80 ms before impact (paper 40)",
    ),
    Check(
        "lead_at_impact_cm", "cm", 1.0, 8.0, 2.0, _deflection("lead_at_impact"), "lead at impact (paper +4.0)"
    ),
    Check("early_lead_cm", "cm", 0.1, 3.0, 1.0, early_lead, "a small lead in the first half (radial force)"),
    Check(
        "club_roll_deg",
        "deg",
        70.0,
        110.0,
        10.0,
        lambda sw: sw.roll_deg,
        "the club's roll about the arm, top to impact (~90)",
    ),
    Check(
        "onset_sequence_s",
        "s",
        -math.inf,
        0.0,
        0.01,
        lambda sw: _sequence(sw.onset),
        "onsets proximal to distal",
    ),
    Check(
        "peak_speed_sequence_s",
        "s",
        -math.inf,
        0.0,
        0.01,
        peak_speed_sequence,
        "peak joint speeds proximal to distal",
    ),
    Check(
        "plane_max_deg",
        "deg",
        150.0,
        175.0,
        2.0,
        lambda sw: sw.report["swing_plane_deg"]["max"],
        "swing plane max (paper 165)",
    ),
    Check(
        "plane_at_impact_deg",
        "deg",
        120.0,
        140.0,
        2.0,
        lambda sw: sw.report["swing_plane_deg"]["at_impact"],
        "swing plane at impact (paper 130)",
    ),
    Check("q_arm_dip_deg", "deg", -math.inf, 0.0, 2.0, q_arm_dip, "Q_Arm dips below 0 early, under gravity"),
    Check(
        "torque_torso_nm",
        "N m",
        100.0,
        170.0,
        10.0,
        lambda sw: sw.report["peak_torque_nm"]["torso"],
        "M_Torso's peak (paper 136)",
    ),
    Check(
        "torque_shoulder_nm",
        "N m",
        60.0,
        110.0,
        10.0,
        lambda sw: sw.report["peak_torque_nm"]["shoulder"],
        "M_Shoulder's peak (paper 85)",
    ),
    Check(
        "wrist_min_deg",
        "deg",
        40.0,
        math.inf,
        5.0,
        lambda sw: sw.report["q_min_deg"]["wrist"],
        "the wrist never closer than 40 deg (no stop)",
    ),
    Check(
        "penalty_mps",
        "m/s",
        -math.inf,
        0.5,
        1.0,
        lambda sw: sum(sw.report.get("penalties", {}).values()),
        "the optimum's penalties",
    ),
)


def address_measures(report: dict) -> dict[str, float]:
    """What `ADDRESS` reads from a swing's report: the posture's measures (posture.py), at the
    address and at impact (NaN where the report has none)."""
    out = dict.fromkeys(list(posture.ADDRESS_RANGES) + list(posture.IMPACT_RANGES), NAN)
    out["hub_height_m"] = float(report.get("address", {}).get("hub_height_m", NAN))
    for when in ("address", "impact"):
        block = (report.get("posture") or {}).get(when) or {}
        out.update({k: float(v) for k, v in block.get("values", {}).items()})
    return out


def _posture_check(name: str, unit: str, scale: float, what: str) -> Check:
    """A check of one posture measure, in its range (posture.ADDRESS_RANGES, IMPACT_RANGES)."""
    lo, hi = (posture.ADDRESS_RANGES | posture.IMPACT_RANGES)[name]
    return Check(name, unit, lo, hi, scale, lambda sw: address_measures(sw.report)[name], what)


# A driver's address and impact for the paper's 1.83 m golfer (posture.py): ours, not the paper's
# checks, so not counted in `checks_passed`. A reading of the open geometry is scored on `TARGETS`
# (studies/readings.py).
ADDRESS = (
    _posture_check("hub_height_m", "m", 0.02, "the hub's height at the address: a driver's (ours)"),
    _posture_check("lie_deg", "deg", 1.0, "the club's lie at the address, sole flat (ours)"),
    _posture_check("ball_out_m", "m", 0.02, "the ball's distance from the hub (ours)"),
    _posture_check("butt_height_m", "m", 0.02, "the grip's butt above the ground at impact (ours)"),
    _posture_check(
        "shaft_below_horizontal_deg", "deg", 1.0, "the shaft's angle below horizontal at impact (ours)"
    ),
    _posture_check(
        "head_rise_m", "m", 0.05, "the clubhead's rise above its height at the top, before impact (ours)"
    ),
)
TARGETS = CHECKS + ADDRESS


def club_roll_deg(
    built: model.Built, qpos: np.ndarray, qvel: np.ndarray, times: np.ndarray, t_impact: float
) -> float:
    """The club's rotation (deg) about the lead arm's long axis from the top to impact: its angular
    velocity along the arm joint's axis (positive: M_Arm's sense), integrated (trapezoid)."""
    m = built.mj
    d = mujoco.MjData(m)
    prox, jarm = m.body("club_proximal").id, m.joint("arm").id
    n = min(int(np.searchsorted(times, t_impact, side="right")) + 1, len(times))
    w = np.zeros(n)
    for k in range(n):
        d.qpos[:], d.qvel[:] = qpos[k], qvel[k]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_comVel(m, d)
        w[k] = d.cvel[prox, :3] @ d.xaxis[jarm]
    tt = np.minimum(times[:n], t_impact)  # the last interval ends at impact
    return float(np.degrees(np.sum(0.5 * (w[1:] + w[:-1]) * np.diff(tt))))


def swing_of(rows: np.ndarray, report: dict, onset: np.ndarray, roll_deg: float) -> Swing:
    """The checks' view of a trajectory (rows as simulate.COLUMNS) and its report, up to impact."""
    t_imp = report["impact_time_s"]
    n = int(np.searchsorted(rows[:, COL["t"]], t_imp, side="right"))
    r = rows[:n]
    return Swing(
        t=r[:, COL["t"]],
        toe=100 * r[:, COL["toe"]],
        lead=100 * r[:, COL["lead"]],
        q_arm=r[:, COL["q_arm"]],
        qd=r[:, COL["qd_torso"] : COL["qd_wrist"] + 1],
        t_impact=float(t_imp),
        onset=np.asarray(onset, float),
        roll_deg=roll_deg,
        report=report,
    )


def evaluate(swing: Swing | None) -> dict[str, dict]:
    """Every check's value, range, unit and pass/fail (no swing, i.e. no impact: all fail)."""
    out = {}
    for c in CHECKS:
        v = NAN if swing is None else float(c.measure(swing))
        rng = [x if math.isfinite(x) else None for x in (c.lo, c.hi)]  # null: no bound that side
        out[c.name] = {"value": v, "range": rng, "unit": c.unit, "pass": c.passes(v)}
    return out


def report(traj: Trajectory, rep: dict, onset: np.ndarray) -> dict:
    """`checks` (every check) and `checks_passed` ("k/n") for a swing report (`rep`: its impact
    values, peaks, penalties and speed split; `onset`: the generators' onsets, s)."""
    sw = None
    if rep.get("impact"):
        roll = club_roll_deg(traj.built, traj.qpos, traj.qvel, traj.times, rep["impact_time_s"])
        sw = swing_of(traj.rows, rep, onset, roll)
    res = evaluate(sw)
    return {"checks": res, "checks_passed": f"{sum(c['pass'] for c in res.values())}/{len(res)}"}


MISSING = 100.0  # the shortfall of a value that could not be measured


def shortfall_of(value: float | None, lo: float, hi: float, scale: float) -> float:
    """How far `value` lies outside [lo, hi], in `scale` units (0 = inside; no value: `MISSING`)."""
    if value is None or not math.isfinite(value):
        return MISSING
    return max(lo - value, 0.0, value - hi) / scale


def shortfall(res: dict[str, dict]) -> dict[str, float]:
    """Each check's shortfall in its scale."""
    return {c.name: shortfall_of(res[c.name]["value"], c.lo, c.hi, c.scale) for c in CHECKS}


def score(res: dict[str, dict]) -> float:
    return float(sum(shortfall(res).values()))


def format_checks(res: dict[str, dict]) -> list[str]:
    """Text-report lines: the count, then each check with its value and range."""
    ok = sum(c["pass"] for c in res.values())
    lines = [f"paper checks       {ok}/{len(res)} pass (docs/checks.md)"]
    for c in CHECKS:
        r = res[c.name]
        lo, hi = c.lo, c.hi  # the JSON's range writes an open end as null
        rng = (
            f"{lo:g}..{hi:g}"
            if math.isfinite(lo) and math.isfinite(hi)
            else (f"<= {hi:g}" if math.isfinite(hi) else f">= {lo:g}")
        )
        v = r["value"]
        val = "-" if v is None or not math.isfinite(v) else f"{v:.3g}"
        lines.append(
            f"  {'pass' if r['pass'] else 'FAIL'}  {c.name:26s} {val:>8s}  ({rng} {r['unit']})  {c.what}"
        )
    return lines
