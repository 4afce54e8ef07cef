"""Muscle torque generators (MacKenzie & Sprigings 2009, sec. 2.3, Table 1).

Activation (eq. 1) and deactivation (eq. 2, with the deactivation constant in the second term):

    T = Tm (1 - exp(-t/tau_act))                                  while on,
    T = Tm [(1 - exp(-t/tau_act)) - (1 - exp(-t'/tau_deact))]     after switch-off ("mixed"),

`t` since onset, `t'` since switch-off. Eq. 2 as printed has tau_act in both terms, and then it is
the level reached at switch-off decaying: `Tm (1 - exp(-d/tau_act)) exp(-t'/tau_act)`, `d` the
duration. With tau_deact in the second term only ("mixed", `muscles.deactivation = "mixed"`) a
generator switched off sooner than `tau_act ln(tau_deact/tau_act)` (14 ms at Table 1's constants)
keeps rising after it is off: one of zero duration gives `Tm (exp(-t/tau_deact) - exp(-t/tau_act))`,
0.25 Tm 28 ms after its onset. `"decay"` is the printed equation's own form with tau_deact:

    T = Tm (1 - exp(-d/tau_act)) exp(-t'/tau_deact)               after switch-off ("decay"),

continuous at switch-off, falling after it, and zero for a generator of zero duration. Force-velocity (eq. 3) for shortening (`omega >= 0`, the
joint moving in the downswing direction):

    T_new = T (omega_max - omega) / (omega_max + Gamma omega),   clipped at 0 beyond omega_max.

Eq. 3 is singular at `omega = -omega_max/Gamma`, and the joints start the downswing moving backwards
(eccentric). For `omega < 0` we use a hyperbola in the spirit of van Soest & Bobbert (1993) that
meets eq. 3 with the same value and slope at `omega = 0` and rises to `eccentric_max * T`:

    T_new = T [e - (e - 1) b / (b - omega)],   b = (e - 1) omega_max / (1 + Gamma),

so every generator's output lies in `[0, eccentric_max * Tm]`. The paper leaves this branch open
(experiments/2026-12-17_open_elements/README.md tests it): `muscles.eccentric_form = "printed"` keeps eq. 3 as printed for
`omega < 0` too, clipped at `eccentric_max` (and held there past the singularity), so a large cap
(10) is "eq. 3 up to near its singularity"; `eccentric_max = 1` is no eccentric gain in either form.
The form is a traced 0/1 number (`eccentric_printed`), so a sweep over it is a `vmap`. Works on
numpy or JAX arrays.
"""

from __future__ import annotations

from dataclasses import dataclass

import jax
import jax.numpy as jnp
import numpy as np

from .. import config
from ..names import JOINTS


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class MuscleParams:
    """Per-generator constants (arrays of shape (4,), order torso, shoulder, arm, wrist)."""

    tm: jax.Array
    tau_act: jax.Array
    tau_deact: jax.Array
    omega_max: jax.Array
    gamma: jax.Array
    eccentric_max: jax.Array
    eccentric_printed: jax.Array  # 1.0: eq. 3 as printed below omega = 0; 0.0: the hyperbola
    decay: jax.Array  # 1.0: after switch-off the level reached decays; 0.0: eq. 2's "mixed" form

    @staticmethod
    def from_config(mus: config.Muscles) -> MuscleParams:
        def col(k: str) -> jax.Array:
            return jnp.asarray([getattr(mus.of(j), k) for j in JOINTS], dtype=float)

        return MuscleParams(
            tm=col("tm"),
            tau_act=col("tau_act") * mus.tau_act_scale,
            tau_deact=col("tau_deact"),
            omega_max=col("omega_max"),
            gamma=col("gamma"),
            eccentric_max=jnp.asarray(mus.eccentric_max, dtype=float),
            eccentric_printed=jnp.asarray(float(mus.eccentric_form == "printed")),
            decay=jnp.asarray(float(mus.deactivation == "decay")),
        )


def activation(time, onset, duration, tau_act, tau_deact, decay=0.0, xp=jnp):
    """Eqs. 1-2 as a fraction of Tm, in the "mixed" form or, `decay` 1, the "decay" form (module
    docstring); zero before onset. The two agree while the generator is on."""
    ton = xp.maximum(time - onset, 0.0)
    toff = xp.maximum(time - onset - duration, 0.0)
    mixed = (1.0 - xp.exp(-ton / tau_act)) - (1.0 - xp.exp(-toff / tau_deact))
    level = 1.0 - xp.exp(-xp.minimum(ton, duration) / tau_act)  # reached at switch-off (or now)
    a = xp.where(decay > 0.5, level * xp.exp(-toff / tau_deact), mixed)
    return xp.where(time >= onset, xp.maximum(a, 0.0), 0.0)


def force_velocity(omega, omega_max, gamma, eccentric_max, printed=0.0, xp=jnp):
    """Eq. 3 with the bounded eccentric branch (module docstring); a factor in [0, eccentric_max]."""
    conc = xp.maximum((omega_max - omega) / (omega_max + gamma * xp.maximum(omega, 0.0)), 0.0)
    neg = xp.minimum(omega, 0.0)
    b = (eccentric_max - 1.0) * omega_max / (1.0 + gamma)
    den = b - neg  # 0 only where omega >= 0 and there is no eccentric gain: never selected
    hyper = eccentric_max - (eccentric_max - 1.0) * b / xp.where(den > 0.0, den, 1.0)
    den3 = omega_max + gamma * neg  # eq. 3's denominator, 0 at the singularity
    eq3 = xp.where(den3 > 0.0, (omega_max - neg) / xp.where(den3 > 0.0, den3, 1.0), eccentric_max)
    ecc = xp.where(printed > 0.5, xp.minimum(eq3, eccentric_max), hyper)
    return xp.where(omega >= 0.0, conc, ecc)


def torque(t, omega, onset, duration, params: MuscleParams, tm_scale=1.0, omega_scale=1.0, xp=jnp):
    """Torques (N m) of the four generators at time `t` given joint speeds `omega` (rad/s)."""
    a = activation(t, onset, duration, params.tau_act, params.tau_deact, params.decay, xp)
    fv = force_velocity(
        omega,
        params.omega_max * omega_scale,
        params.gamma,
        params.eccentric_max,
        params.eccentric_printed,
        xp,
    )
    return params.tm * tm_scale * a * fv


def wrist_stop(
    q_wrist,
    qd_wrist,
    q_min,
    stiffness,
    damping,
    q_max=np.inf,
    stiffness_max=0.0,
    damping_max=0.0,
    xp=jnp,
):
    """Passive torque (N m, uncocking positive) once the wrist cocks past `q_min` (rad), and once
    it uncocks past `q_max` (rad, the ulnar side), each a one-sided spring-damper (N m/rad,
    N m s/rad)."""
    pen = xp.maximum(q_min - q_wrist, 0.0)
    low = xp.where(pen > 0.0, stiffness * pen - damping * xp.minimum(qd_wrist, 0.0), 0.0)
    over = xp.maximum(q_wrist - q_max, 0.0)
    high = xp.where(over > 0.0, -stiffness_max * over - damping_max * xp.maximum(qd_wrist, 0.0), 0.0)
    return low + high


def stop_params(pas: config.Passive) -> tuple[float, ...]:
    """`wrist_stop`'s constants from the config's [passive] (angles in rad)."""
    return (
        float(np.deg2rad(pas.wrist_min_deg)),
        pas.wrist_stop_stiffness,
        pas.wrist_stop_damping,
        float(np.deg2rad(pas.wrist_max_deg)),
        pas.wrist_max_stiffness,
        pas.wrist_max_damping,
    )


def numpy_params(params: MuscleParams) -> MuscleParams:
    return jax.tree_util.tree_map(np.asarray, params)
