"""How far a wrist torque bends the shaft toe-up, by hand (experiments/2026-12-17_open_elements/README.md, "How large a
wrist pulse's toe-up should be, by hand").

With the arm held, a wrist torque `T` turns the club (the hand with it) at `T / I` about the
wrist's hinge; the head's inertia loads the shaft's tip with `m_d L_d T / I` (Club_Distal's mass
and its CM's distance from the hinge), and the shaft's three joints bend under that load
quasi-statically by `sum (L_d - x_i)^2 / k_i` per newton. Also prints the wrist speed at which
eq. 3 cuts a fully active `M_Wrist` to a given torque. The numbers come from the built config.

Usage: python experiments/2026-12-18_wrist_bump_by_hand/wrist_bump_by_hand.py [CONFIG] [--torque N_M ...]
"""

import argparse

import mujoco
import numpy as np

from swing_mjx import config
from swing_mjx.physics import model, shaft


def club_numbers(cfg: config.Config) -> dict:
    built = model.build(cfg)
    m = built.mj
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    wrist = m.joint("wrist").id
    anchor, axis = d.xanchor[wrist], d.xaxis[wrist]
    club = [i for i in range(m.nbody) if m.body(i).name.startswith("club")]
    inertia = 0.0
    for i in club:
        r = d.xipos[i] - anchor
        rot = d.ximat[i].reshape(3, 3)
        perp = r - np.dot(r, axis) * axis
        inertia += axis @ rot @ np.diag(m.body_inertia[i]) @ rot.T @ axis + m.body_mass[i] * perp @ perp
    distal = m.body("club_distal").id
    length = float(np.linalg.norm(d.xipos[distal] - anchor))
    k, _, _ = shaft.calibrate(cfg.shaft, cfg.segments)
    xs = [float(np.linalg.norm(d.xanchor[m.joint(n).id] - anchor)) for n in ("s1x", "s2x", "s3x")]
    compliance = sum((length - x) ** 2 / ki for x, ki in zip(xs, k[::2]))
    return {
        "inertia": float(inertia),
        "head_mass": float(m.body_mass[distal]),
        "length": length,
        "joints": xs,
        "k": [float(v) for v in k[::2]],
        "tip_stiffness": 1.0 / compliance,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config", nargs="?", default="configs/paper.toml")
    ap.add_argument("--torque", type=float, nargs="*", default=[20.0, 44.0, 80.0, 85.0])
    a = ap.parse_args()
    cfg = config.load(a.config)
    c = club_numbers(cfg)
    per_nm = c["head_mass"] * c["length"] / c["inertia"] / c["tip_stiffness"]
    print(
        f"club about the wrist's hinge: {c['inertia']:.3f} kg m^2; head {c['head_mass']:.3f} kg at {c['length']:.3f} m"
    )
    print(
        f"shaft joints at {np.round(c['joints'], 3)} m, k {np.round(c['k'], 1)} N m/rad: {c['tip_stiffness']:.0f} N/m at the head's CM"
    )
    print(f"toe-up per N m of wrist torque (quasi-static, arm held): {100 * per_nm:.3f} cm")
    for t in a.torque:
        print(f"  {t:5.1f} N m -> {100 * per_nm * t:5.1f} cm")
    mw = cfg.muscles.wrist  # Table 1's M_Wrist
    tm, w_max, gamma = mw.tm, mw.omega_max, mw.gamma
    for t in a.torque:
        r = min(t / tm, 1.0)
        w = w_max * (1.0 - r) / (1.0 + gamma * r)  # eq. 3 solved for the wrist's speed
        print(f"  eq. 3 gives a fully active M_Wrist {t:5.1f} N m at a wrist speed of {w:5.1f} rad/s")


if __name__ == "__main__":
    main()
