"""Shaft stiffness from a club fitter's frequency (cycles per minute, butt clamped, head on).

Not in MacKenzie & Sprigings (2009); their sequel models the shaft. The three shaft joints (both
axes, a round shaft) get stiffness `k_i = k_tip * profile_i`, rising linearly from tip to butt by
`butt_tip_ratio`. `k_tip` is solved so that the lowest natural frequency of the linearised,
butt-clamped club (Club_Proximal fixed, gravity off) equals the requested cpm: with `M` the mass
matrix at the straight shaft and `K = diag(k)`, `omega^2` are the eigenvalues of `M^-1 K`, which
scale linearly with `k_tip`, so one eigen-solve fixes it. Damping is stiffness-proportional,
`c = (2 zeta / omega_1) k`, which gives the first mode the damping ratio `zeta`.
"""

from __future__ import annotations

import mujoco
import numpy as np

from . import club, config

FLEXES = ("L", "A", "R", "S", "X")


def target_cpm(sh: config.Shaft) -> float:
    """The requested frequency: a named flex's (`shaft.flex_cpm`) or `shaft.cpm` for "custom"."""
    if sh.flex in FLEXES:
        return float(sh.flex_cpm[FLEXES.index(sh.flex)])
    return float(sh.cpm)


def profile(butt_tip_ratio: float) -> np.ndarray:
    """Relative stiffness of joints 1 (butt) .. 3 (tip), repeated for the x and y axes."""
    p = np.linspace(butt_tip_ratio, 1.0, 3)
    return np.repeat(p, 2)


def clamped_mjcf(segments: config.Segments) -> str:
    grip = club.inertial(segments.club_proximal)
    return f"""<mujoco><option gravity="0 0 0"><flag contact="disable"/></option>
  <worldbody><body name="club_proximal">{grip}{club.shaft_bodies(segments)}</body>
  </worldbody></mujoco>"""


def modes(m: mujoco.MjModel, k: np.ndarray) -> np.ndarray:
    """Natural angular frequencies (rad/s, ascending) of the clamped club at the straight shaft."""
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    mass = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, mass, d.qM)
    w2 = np.linalg.eigvals(np.linalg.solve(mass, np.diag(k)))
    return np.sqrt(np.sort(np.real(w2)))


def calibrate(sh: config.Shaft, segments: config.Segments) -> tuple[np.ndarray, np.ndarray, float]:
    """Joint stiffness (N m/rad), damping (N m s/rad) and the achieved first-mode cpm."""
    m = mujoco.MjModel.from_xml_string(clamped_mjcf(segments))
    p = profile(sh.butt_tip_ratio)
    w1_unit = modes(m, p)[0]
    w_target = target_cpm(sh) / 60.0 * 2 * np.pi
    k = p * (w_target / w1_unit) ** 2
    w1 = modes(m, k)[0]
    c = 2 * sh.damping_ratio / w1 * k
    return k, c, float(w1 / (2 * np.pi) * 60.0)
