"""What throws the wrist at impact and what bends the shaft in lag early: one swing read through.

    python experiments/2026-12-25_release/release_diagnosis.py                       # the default's [timing]
    python experiments/2026-12-25_release/release_diagnosis.py --genes runs/release/default_R/best.json

The swing is re-simulated at the report's step on the C engine (shaft_beam.swing). It prints, every
`--every` ms to impact: the wrist's angle and speed (+: uncocking, toward the ulnar end), the
arm's roll and its speed, the four generators' torques, the lead/lag deflection, the clubhead's
distance from the lead arm's long axis (the lever the arm's roll turns the head on) and the wrist
hinge's angle from the target line. Then the numbers the diagnosis rests on: the wrist's speed and
hinge direction at impact, and at the lag's peak the wrist's angle and the head's lever about the
lead arm's axis. And which joint's
acceleration bent the shaft (`lag_sources`): the lead-direction acceleration a rigid club's
clubhead point would have, split into each joint's column of its Jacobian times that joint's
acceleration, the velocity products and gravity, each driving the shaft's first mode (a linear
oscillator at the clamped club's frequency and damping ratio, its gain fitted to the recorded
lead/lag deflection up to `--fit-until`): each source's share of the lag at its peak.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import mujoco
import numpy as np
from shaft_beam import layout, swing, swing_args

from swing_mjx import config
from swing_mjx.names import JOINTS
from swing_mjx.physics import shaft
from swing_mjx.physics.simulate import COL


def geometry_series(built, qpos: np.ndarray) -> dict:
    """Per step: the head's lever about the lead arm's long axis (m) and the wrist hinge's angle
    from the target line (deg, 0: along x)."""
    m, d = built.mj, mujoco.MjData(built.mj)
    arm, prox, distal = (m.body(b).id for b in ("arm", "club_proximal", "club_distal"))
    wj = m.joint("wrist").id
    lever, hinge = np.zeros(len(qpos)), np.zeros(len(qpos))
    for k, q in enumerate(qpos):
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        u = d.xpos[prox] - d.xpos[arm]
        u /= np.linalg.norm(u)
        rc = d.xpos[distal] + d.xmat[distal].reshape(3, 3)[:, 2] * built.head_depth
        lever[k] = np.linalg.norm(np.cross(rc - d.xpos[arm], u))
        hinge[k] = np.degrees(np.arccos(min(1.0, abs(d.xaxis[wj][0]))))
    return {"lever": lever, "hinge": hinge}


def table(rows: np.ndarray, geo: dict, t_imp: float, every_ms: float) -> list[str]:
    t = rows[:, COL["t"]]
    dt = float(t[1] - t[0])
    step = max(1, int(round(every_ms / 1000 / dt)))
    head = "   t s  wrist deg  rad/s   arm deg  rad/s  " + "  ".join(f"tau_{j[:4]:4}" for j in JOINTS)
    lines = [head + "  lead cm  lever m  hinge-x deg"]
    for k in list(range(0, int(np.searchsorted(t, t_imp)), step)) + [int(np.searchsorted(t, t_imp))]:
        r = rows[k]
        taus = "  ".join(f"{r[COL[f'tau_{j}']]:8.1f}" for j in JOINTS)
        lines.append(
            f"{r[COL['t']]:6.3f} {r[COL['q_wrist']]:10.1f} {r[COL['qd_wrist']]:6.1f} {r[COL['q_arm']]:9.1f} "
            f"{r[COL['qd_arm']]:6.1f}  {taus} {100 * r[COL['lead']]:8.1f} {geo['lever'][k]:8.2f} {geo['hinge'][k]:12.1f}"
        )
    return lines


def numbers(rows: np.ndarray, geo: dict, t_imp: float) -> dict:
    t = rows[:, COL["t"]]
    ki = int(np.searchsorted(t, t_imp))
    lead = rows[:ki, COL["lead"]]
    kl = int(np.argmin(lead))
    uncock = np.nonzero(rows[:ki, COL["qd_wrist"]] > 0)[0]
    return {
        "impact_time_s": t_imp,
        "wrist_at_impact": {
            "angle_deg": float(rows[ki, COL["q_wrist"]]),
            "speed_radps": float(rows[ki, COL["qd_wrist"]]),
            "hinge_from_target_line_deg": float(geo["hinge"][ki]),
            "peak_uncock_speed_radps": float(rows[:ki, COL["qd_wrist"]].max()),
            "peak_uncock_time_s": float(t[int(np.argmax(rows[:ki, COL["qd_wrist"]]))]),
            "uncocking_from_s": float(t[uncock[0]]) if len(uncock) else None,
        },
        "lag_peak": {
            "lead_cm": float(100 * lead[kl]),
            "time_s": float(t[kl]),
            "head_lever_m": float(geo["lever"][kl]),
            "wrist_angle_deg": float(rows[kl, COL["q_wrist"]]),
        },
        "wrist_generator_peak_nm": float(rows[:ki, COL["tau_wrist"]].max()),
        "wrist_generator_peak_time_s": float(t[int(np.argmax(rows[:ki, COL["tau_wrist"]]))]),
    }


def lead_forcing(built, qpos: np.ndarray, qvel: np.ndarray, t: np.ndarray, tip: float) -> dict:
    """Per step, the lead-direction forcing (m/s^2, g - a along Club_Proximal's lead axis) of the
    rigid clubhead point, by source: each paper joint's J_j qdd_j, the velocity products, gravity."""
    m, d = built.mj, mujoco.MjData(built.mj)
    prox = m.body("club_proximal").id
    n = len(qpos)
    p, e = np.zeros((n, 3)), np.zeros((n, 3))
    cols = np.zeros((n, 4))
    qdd = np.gradient(qvel[:, :4], t, axis=0)
    jac = np.zeros((3, m.nv))
    for k in range(n):
        d.qpos[:] = qpos[k]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        rp = d.xmat[prox].reshape(3, 3)
        p[k], e[k] = d.xpos[prox] + rp[:, 2] * tip, -rp[:, 1]
        mujoco.mj_jac(m, d, jac, None, p[k], prox)
        cols[k] = (e[k] @ jac[:, :4]) * qdd[k]
    acc = np.gradient(np.gradient(p, t, axis=0), t, axis=0)
    along = np.einsum("ij,ij->i", acc, e)
    g = np.einsum("ij,j->i", e, m.opt.gravity)
    out = {f"{j} (J qdd)": -cols[:, i] for i, j in enumerate(JOINTS)}
    out["velocity products"] = -(along - cols.sum(axis=1))
    out["gravity"] = g
    return out


def mode_response(force: np.ndarray, t: np.ndarray, hz: float, zeta: float) -> np.ndarray:
    """x'' + 2 zeta w x' + w^2 x = force, from rest (semi-implicit Euler at the rows' step)."""
    w = 2 * np.pi * hz
    x, v = 0.0, 0.0
    out = np.zeros(len(t))
    for k in range(1, len(t)):
        h = t[k] - t[k - 1]
        v += h * (force[k - 1] - 2 * zeta * w * v - w * w * x)
        x += h * v
        out[k] = x
    return out


def lag_sources(cfg, built, rows, qpos, qvel, t_imp: float, fit_until: float) -> dict:
    """Each source's share of the lag at its peak, through the first mode (module docstring)."""
    t = rows[:, COL["t"]]
    ki = int(np.searchsorted(t, t_imp))
    lay = layout(cfg)
    k, _, _ = shaft.calibrate(cfg.shaft, cfg.segments)
    mclub = mujoco.MjModel.from_xml_string(shaft.clamped_mjcf(cfg.segments))
    hz = float(shaft.modes(mclub, k)[0] / (2 * np.pi))
    forcing = lead_forcing(built, qpos[: ki + 1], qvel[: ki + 1], t[: ki + 1], lay["tip"])
    resp = {s: mode_response(f, t[: ki + 1], hz, cfg.shaft.damping_ratio) for s, f in forcing.items()}
    total = sum(resp.values())
    lead = rows[: ki + 1, COL["lead"]]
    use = t[: ki + 1] <= fit_until
    gain = float(total[use] @ lead[use] / (total[use] @ total[use]))
    kl = int(np.argmin(lead))
    return {
        "first_mode_hz": hz,
        "gain": gain,
        "fit_rms_cm": float(100 * np.sqrt(np.mean((gain * total[use] - lead[use]) ** 2))),
        "lag_peak_cm": float(100 * lead[kl]),
        "modelled_at_the_peak_cm": float(100 * gain * total[kl]),
        "by_source_at_the_peak_cm": {s: float(100 * gain * r[kl]) for s, r in resp.items()},
    }


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    swing_args(ap)
    ap.add_argument("--every", type=float, default=10.0, help="ms between the table's rows")
    ap.add_argument(
        "--fit-until", type=float, default=0.2, help="s: the first mode's gain is fitted up to here"
    )
    ap.add_argument("--out", type=Path, help="write the numbers as JSON here")
    a = ap.parse_args(argv)
    cfg = config.load(a.config, a.set)
    built, rows, qpos, qvel, t_imp = swing(cfg, a.genes)
    geo = geometry_series(built, qpos)
    print("\n".join(table(rows, geo, t_imp, a.every)))
    res = numbers(rows, geo, t_imp)
    res["lag_sources"] = lag_sources(cfg, built, rows, qpos, qvel, t_imp, a.fit_until)
    print(json.dumps(res, indent=1))
    if a.out:
        a.out.write_text(json.dumps(res, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
