"""Objectives of the paper's two optimisations (MacKenzie & Sprigings 2009, secs. 2.5-2.6).

* speed: `Gx` clubhead speed at impact minus penalties (all in m/s), to maximise. The penalties
  are graded so the search can climb out of a bad region: the wrist passing too close to (or
  through) the chest, the face not square at impact, missing the ball (distance of the clubhead
  point from the ball in the ball's plane; also the clubhead going below the ground), joints beyond
  a human range, and no impact at all (a constant plus the distance the clubhead stayed short of the
  ball's plane). Diverged or non-finite swings score `WORST`, never better than any finite one.
* validate: RMSE (deg) between the model's camera-projected angles and a golfer's fitted curves;
  see kinematics.py.
"""

from __future__ import annotations

import jax
import jax.numpy as jnp

from .simulate import COL, Summary

WORST = -1.0e6


def penalties(s: Summary, ball: jax.Array, pen: dict) -> dict[str, jax.Array]:
    """Each penalty (m/s, >= 0) of one swing."""
    at = s.at_impact
    miss = jnp.sqrt((at[COL["rc_y"]] - ball[1]) ** 2 + (at[COL["rc_z"]] - ball[2]) ** 2)
    miss = jnp.maximum(miss - pen["miss_tolerance"], 0.0) + jnp.maximum(-s.rc_z_min, 0.0)
    face = jnp.maximum(jnp.abs(at[COL["face"]]) - pen["face_tolerance_deg"], 0.0)
    hit = s.impact
    return {
        "miss": jnp.where(hit, pen["miss_per_m"] * miss, 0.0),
        "face": jnp.where(hit, pen["face_per_deg"] * face, 0.0),
        "arm_torso": pen["arm_torso_per_m"] * s.chest_violation,
        "range": pen["range_per_deg"] * s.range_excess_deg,
        "no_impact": jnp.where(
            hit, 0.0, pen["no_impact"] + pen["miss_per_m"] * jnp.maximum(ball[0] - s.rc_x_max, 0.0)
        ),
    }


def speed_fitness(s: Summary, ball: jax.Array, pen: dict) -> tuple[jax.Array, dict[str, jax.Array]]:
    """Fitness (m/s, higher is better) and its penalties; non-finite swings get WORST."""
    p = penalties(s, ball, pen)
    gx = jnp.where(s.impact, s.at_impact[COL["v_x"]], 0.0)
    f = gx - sum(p.values())
    return jnp.where(s.finite & jnp.isfinite(f), f, WORST), p
