"""Batched forward simulation of the downswing with MJX (MacKenzie & Sprigings 2009, sec. 2).

`make(built, cfg)` builds the MJX model once and returns a `Simulator` whose functions are pure
and jit-compiled:

* `summary(timing, params)` runs one swing through a `lax.scan` and streams only what the fitness
  and the reports need: the values at impact (interpolated between the two steps that bracket the
  first crossing of the ball's plane `x = x_ball` by the clubhead point, moving toward the target,
  in front of the golfer and below the hub), extremes up to impact, and flags. `vmap` it over a
  population of timing vectors: `batch_summary`.
* `trajectory(timing, params)` keeps every step of one swing (for plots and tests).

Each step: the muscle torques from the time and the joint speeds (muscles.py), then `mjx.step`;
the sample of step k is the state at `t_k = k dt` (MuJoCo's kinematics at the start of the step).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import jax
import jax.numpy as jnp
import numpy as np
from mujoco import mjx

from . import model, muscles, outcomes

# columns of a trajectory sample: time, paper angles (deg), joint speeds, torques, outcome fields,
# radial wrist force (N, pull toward the hands positive)
COLUMNS = (
    ("t",)
    + tuple(f"q_{j}" for j in model.ARM_JOINTS)
    + tuple(f"qd_{j}" for j in model.ARM_JOINTS)
    + tuple(f"tau_{j}" for j in model.ARM_JOINTS)
    + outcomes.FIELDS
    + ("radial",)
)
COL = {k: i for i, k in enumerate(COLUMNS)}
NS = len(COLUMNS)


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class GeometryParams:
    """One reading of the open geometry as traced MJX model fields, so many readings of the same
    model structure run in one compiled function (`readings.py`)."""

    body_pos: jax.Array  # (nbody, 3)
    body_quat: jax.Array  # (nbody, 4)
    jnt_axis: jax.Array  # (njnt, 3)
    ball: jax.Array  # (3,)
    hub_z: jax.Array  # ()
    face_normal: jax.Array  # (3,) in Club_Distal's frame

    @staticmethod
    def from_built(built: model.Built) -> GeometryParams:
        m = built.mj
        return GeometryParams(
            body_pos=jnp.asarray(m.body_pos),
            body_quat=jnp.asarray(m.body_quat),
            jnt_axis=jnp.asarray(m.jnt_axis),
            ball=jnp.asarray(built.ball),
            hub_z=jnp.asarray(float(built.geom.hub[2])),
            face_normal=jnp.asarray(built.face_normal),
        )


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class Params:
    """Traced numeric settings: sweep them with vmap, no recompilation."""

    tm_scale: jax.Array
    omega_scale: jax.Array
    stiffness: jax.Array  # (6,) shaft joints, N m/rad
    damping: jax.Array  # (6,) shaft joints, N m s/rad
    geometry: GeometryParams | None = None  # None: the built model's own (constants, faster to compile)


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class Ref:
    """A golfer's fitted 2D angles (deg) for the validation objective: polynomial coefficients
    (3, degree + 1), highest power first, for torso, arm and club, valid up to `t_end` (s)."""

    coef: jax.Array
    t_end: jax.Array

    @staticmethod
    def none(degree: int = 6) -> Ref:
        return Ref(coef=jnp.zeros((3, degree + 1)), t_end=jnp.asarray(-1.0))


@jax.tree_util.register_dataclass
@dataclass(frozen=True)
class Summary:
    """What one swing streams out (angles deg, lengths m, speeds m/s, torques N m, time s)."""

    impact: jax.Array  # bool
    at_impact: jax.Array  # (NS,) sample interpolated at impact (zeros if none)
    toe_max: jax.Array
    lead_min: jax.Array  # most lag (negative)
    plane_max: jax.Array
    torque_peak: jax.Array  # (4,)
    q_min: jax.Array  # (4,) smallest paper angles up to impact (deg)
    range_excess_deg: jax.Array  # worst excursion beyond the human range
    chest_violation: jax.Array  # m by which the wrist came closer to the chest than allowed
    rc_x_max: jax.Array
    rc_z_min: jax.Array  # lowest clubhead point before impact
    finite: jax.Array  # bool: no NaN or inf anywhere
    sse: jax.Array  # (3,) summed squared 2D-angle error against a Ref (deg^2)
    n_ref: jax.Array  # samples that entered sse


@dataclass(frozen=True)
class Simulator:
    built: model.Built
    mx: mjx.Model
    n_steps: int
    dt: float
    summary: Callable  # (timing (8,), Params, Ref) -> Summary
    batch_summary: Callable  # (timing (P, 8), Params with leading P, Ref) -> Summary with leading P
    summary_fn: Callable  # the same, not jit-compiled, to compose into larger jitted functions
    trajectory: Callable
    default_params: Params
    ball_of: Callable  # Params -> the ball's position (m) they imply


def default_params(built: model.Built, cfg: dict) -> Params:
    return Params(
        tm_scale=jnp.asarray(cfg["timing"]["tm_scale"], float),
        omega_scale=jnp.asarray(cfg["timing"]["omega_scale"], float),
        stiffness=jnp.asarray(built.k, float),
        damping=jnp.asarray(built.c, float),
    )


def broadcast(p: Params, lead: int | tuple[int, ...]) -> Params:
    """Params with leading population axes: `lead` members (an int) or a leading shape."""
    lead = (lead,) if isinstance(lead, int) else tuple(lead)
    return jax.tree_util.tree_map(lambda x: jnp.broadcast_to(x, lead + jnp.shape(x)), p)


def timing_vector(cfg: dict) -> np.ndarray:
    """The config's (onset x4, duration x4) as one vector of 8 (s)."""
    return np.concatenate([cfg["timing"]["onset"], cfg["timing"]["duration"]]).astype(float)


def make(built: model.Built, cfg: dict) -> Simulator:
    m = built.mj
    mx = mjx.put_model(m)
    c = outcomes.consts_from(built)
    own_geometry = GeometryParams.from_built(built)
    mp = muscles.MuscleParams.from_config(cfg)
    dt = float(m.opt.timestep)
    n_steps = int(round(cfg["sim"]["horizon"] / dt))
    pen = cfg["penalty"]
    q_lo = jnp.deg2rad(jnp.asarray(pen["q_min_deg"]))
    q_hi = jnp.deg2rad(jnp.asarray(pen["q_max_deg"]))
    clearance = float(pen["arm_torso_clearance"])
    shaft_jnt = np.array([m.joint(j).id for j in model.SHAFT_JOINTS]) if not built.rigid else None
    shaft_dof = m.jnt_dofadr[shaft_jnt] if shaft_jnt is not None else None
    qpos0 = jnp.asarray(built.qpos_init)
    qvel0 = jnp.asarray(built.qvel_init)
    offset = jnp.asarray([0.0, 0.0, 0.0, model.WRIST_OFFSET])
    pas = cfg["passive"]
    stop_args = (
        float(np.deg2rad(pas["wrist_min_deg"])),
        pas["wrist_stop_stiffness"],
        pas["wrist_stop_damping"],
    )

    def geometry_of(p: Params) -> GeometryParams:
        return own_geometry if p.geometry is None else p.geometry

    def with_params(p: Params) -> mjx.Model:
        g = p.geometry
        mxg = mx if g is None else mx.replace(body_pos=g.body_pos, body_quat=g.body_quat, jnt_axis=g.jnt_axis)
        if built.rigid:
            return mxg
        return mxg.replace(
            jnt_stiffness=mx.jnt_stiffness.at[shaft_jnt].set(p.stiffness),
            dof_damping=mx.dof_damping.at[shaft_dof].set(p.damping),
        )

    def club_momentum(d: mjx.Data) -> jax.Array:
        return outcomes.club_momentum(d.cvel, d.xipos, d.subtree_com, c)

    def one_step(mxp, timing, p: Params, carry):
        cs = dataclasses.replace(c, face_normal=geometry_of(p).face_normal)
        d, mom_prev = carry
        t, q, qd = d.time, d.qpos[:4] + offset, d.qvel[:4]
        tau = muscles.torque(t, qd, timing[:4], timing[4:], mp, p.tm_scale, p.omega_scale)
        stop = muscles.wrist_stop(q[3], qd[3], *stop_args)
        d = mjx.step(mxp, d.replace(ctrl=tau.at[3].add(stop)))
        s = outcomes.sample(d.xpos, d.xmat, d.cvel, d.subtree_com, cs)
        mom = club_momentum(d)
        radial = outcomes.radial_force(mom, mom_prev, dt, d.xmat, c)
        row = jnp.concatenate([jnp.stack([t]), jnp.rad2deg(q), qd, tau, s, jnp.stack([radial])])
        return (d, mom), row, q

    def init(mxp) -> tuple[mjx.Data, jax.Array]:
        d = mjx.make_data(mxp).replace(qpos=qpos0, qvel=qvel0)
        d = mjx.kinematics(mxp, d)
        d = mjx.com_pos(mxp, d)
        d = mjx.com_vel(mxp, d)
        return d, club_momentum(d)

    def summary(timing: jax.Array, p: Params, ref: Ref) -> Summary:
        mxp = with_params(p)
        ball, hub_z = geometry_of(p).ball, geometry_of(p).hub_z
        I = COL  # noqa: E741 (short: used on every line below)

        def body(carry, _):
            state, prev, acc = carry
            state, row, q = one_step(mxp, timing, p, state)
            x0, x1 = prev[I["rc_x"]], row[I["rc_x"]]
            cross = (
                (x0 < ball[0])
                & (x1 >= ball[0])
                & (row[I["v_x"]] > 0)
                & (row[I["rc_y"]] < 0)
                & (row[I["rc_z"]] < hub_z)
                & (prev[I["t"]] >= 0)
            )
            hit = cross & ~acc["impact"]
            alpha = jnp.clip((ball[0] - x0) / jnp.where(x1 > x0, x1 - x0, 1.0), 0.0, 1.0)
            before = ~acc["impact"]  # extremes are tracked up to impact, as the paper plots them
            first = prev[I["t"]] < 0
            exc = jnp.max(jnp.maximum(q_lo - q, 0.0) + jnp.maximum(q - q_hi, 0.0))
            upd = {
                "impact": acc["impact"] | cross,
                "at": jnp.where(hit, prev + alpha * (row - prev), acc["at"]),
                "toe_max": jnp.where(before, jnp.maximum(acc["toe_max"], row[I["toe"]]), acc["toe_max"]),
                "lead_min": jnp.where(before, jnp.minimum(acc["lead_min"], row[I["lead"]]), acc["lead_min"]),
                "plane_max": jnp.where(
                    before, jnp.maximum(acc["plane_max"], row[I["plane"]]), acc["plane_max"]
                ),
                "tpk": jnp.where(
                    before, jnp.maximum(acc["tpk"], row[I["tau_torso"] : I["tau_wrist"] + 1]), acc["tpk"]
                ),
                "qmin": jnp.where(before, jnp.minimum(acc["qmin"], jnp.rad2deg(q)), acc["qmin"]),
                "exc": jnp.where(before, jnp.maximum(acc["exc"], jnp.rad2deg(exc)), acc["exc"]),
                "chest": jnp.where(
                    before, jnp.maximum(acc["chest"], clearance - row[I["chest_gap"]]), acc["chest"]
                ),
                "xmax": jnp.maximum(acc["xmax"], row[I["rc_x"]]),
                "zmin": jnp.where(before & ~first, jnp.minimum(acc["zmin"], row[I["rc_z"]]), acc["zmin"]),
                "finite": acc["finite"] & jnp.all(jnp.isfinite(row)),
            }
            t = row[I["t"]]
            use = t <= ref.t_end
            err = row[I["ang_torso"] : I["ang_club"] + 1] - jax.vmap(jnp.polyval, (0, None))(ref.coef, t)
            err = jnp.mod(err + 180.0, 360.0) - 180.0
            upd["sse"] = acc["sse"] + jnp.where(use, err**2, 0.0)
            upd["n"] = acc["n"] + use
            return (state, row, upd), None

        big = jnp.asarray(1e9)
        acc0 = {
            "impact": jnp.asarray(False),
            "at": jnp.zeros(NS),
            "toe_max": -big,
            "lead_min": big,
            "plane_max": -big,
            "tpk": jnp.zeros(4),
            "qmin": jnp.full(4, big),
            "exc": jnp.asarray(0.0),
            "chest": -big,
            "xmax": -big,
            "zmin": big,
            "finite": jnp.asarray(True),
            "sse": jnp.zeros(3),
            "n": jnp.asarray(0),
        }
        prev0 = jnp.zeros(NS).at[I["t"]].set(-1.0)
        (_, _, acc), _ = jax.lax.scan(body, (init(mxp), prev0, acc0), None, length=n_steps)
        return Summary(
            impact=acc["impact"],
            at_impact=acc["at"],
            toe_max=acc["toe_max"],
            lead_min=acc["lead_min"],
            plane_max=acc["plane_max"],
            torque_peak=acc["tpk"],
            q_min=acc["qmin"],
            range_excess_deg=acc["exc"],
            chest_violation=jnp.maximum(acc["chest"], 0.0),
            rc_x_max=acc["xmax"],
            rc_z_min=acc["zmin"],
            finite=acc["finite"],
            sse=acc["sse"],
            n_ref=acc["n"],
        )

    def trajectory(timing: jax.Array, p: Params) -> tuple[jax.Array, jax.Array, jax.Array]:
        """Every step of one swing: samples (n_steps, NS), qpos (n_steps, nq), qvel (n_steps, nv),
        each row the state at t_k = k dt."""
        mxp = with_params(p)

        def body(state, _):
            q_all, v_all = state[0].qpos, state[0].qvel
            state, row, _ = one_step(mxp, timing, p, state)
            return state, (row, q_all, v_all)

        _, (rows, qs, vs) = jax.lax.scan(body, init(mxp), None, length=n_steps)
        return rows, qs, vs

    def ball_of(p: Params) -> jax.Array:
        return geometry_of(p).ball

    summary_j = jax.jit(summary)
    batch = jax.jit(jax.vmap(summary, in_axes=(0, 0, None)))
    return Simulator(
        built=built,
        mx=mx,
        n_steps=n_steps,
        dt=dt,
        summary=summary_j,
        batch_summary=batch,
        summary_fn=summary,
        trajectory=jax.jit(trajectory),
        default_params=default_params(built, cfg),
        ball_of=ball_of,
    )
