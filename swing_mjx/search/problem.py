"""The problem a search solves, and its batched evaluation.

A `Problem` binds the registered objective (objectives.py: the paper's speed run, sec. 2.6, or its
validation run, sec. 2.5) to the simulation setup: its genes, bounds and golfer reference.
`evaluate(prob, x, base)` scores a whole population (vectors `x`, one row per member); callers
`jit` it with the problem static. `batch_evaluate` shards it over the devices and applies the CPU
lowering where it pays. The measures and the outputs read a problem without the run loop.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from dataclasses import dataclass

import jax
import jax.numpy as jnp
import numpy as np

from .. import config
from ..measures import kinematics, objectives
from ..physics import controls, lowering, model, simulate
from . import jitter


@dataclass(frozen=True, eq=False)
class Problem:
    """What a run optimises; hashed by identity, so it is a static argument of jitted functions."""

    cfg: config.Config
    setup: simulate.Setup
    objective: objectives.Objective
    names: tuple[str, ...]
    lo: np.ndarray
    hi: np.ndarray
    ref: simulate.Ref
    golfer: kinematics.GolferFit | None
    default_params: simulate.Params


def make_problem(cfg: config.Config, setup: simulate.Setup | None = None) -> Problem:
    obj = objectives.get(cfg.optimiser.objective)
    setup = setup or simulate.setup(model.build(cfg), cfg)
    golfer = kinematics.from_config(cfg.golfer) if obj.uses_golfer else None
    ref = simulate.Ref.none(cfg.golfer.poly_degree)
    if golfer is not None:
        ref = simulate.Ref(
            coef=jnp.asarray(golfer.coef),
            t_end=jnp.asarray(golfer.t_end),
            from_torso=jnp.asarray(golfer.from_torso),
        )
    lo, hi = controls.bounds(obj.controls, cfg.optimiser)
    return Problem(
        cfg=cfg,
        setup=setup,
        objective=obj,
        names=controls.names(obj.controls),
        lo=lo,
        hi=hi,
        ref=ref,
        golfer=golfer,
        default_params=simulate.default_params(setup.built, cfg.timing),
    )


def member(prob: Problem, x: jax.Array, base: simulate.Params) -> tuple[controls.Timing, simulate.Params]:
    """The muscles' timing and per-member Params of vectors `x` (..., n); genes that name a Params
    field (the validation scales) override `base`, the rest of `base` (shaft, geometry) is shared."""
    timing, overrides = controls.split(controls.unravel(prob.objective.controls, x))
    return timing, dataclasses.replace(simulate.broadcast(base, x.shape[:-1]), **overrides)


def evaluate(prob: Problem, x: jax.Array, base: simulate.Params) -> tuple[jax.Array, jax.Array, jax.Array]:
    """Fitness, total penalty (m/s) and Gx (m/s) of a population `x` (P, n) sharing `base`: the
    shared model's constants are computed once for the population, not once per member."""
    return jax.vmap(functools.partial(evaluate_one, prob), in_axes=(0, None))(x, base)


def evaluate_members(
    prob: Problem, x: jax.Array, base: simulate.Params
) -> tuple[jax.Array, jax.Array, jax.Array]:
    """`evaluate` with a Params per member (`base` with the leading P of `x`): the populations of
    many sweep points flattened into one (`group_evaluate`)."""
    return jax.vmap(functools.partial(evaluate_one, prob))(x, base)


def evaluate_one(
    prob: Problem, x: jax.Array, base: simulate.Params
) -> tuple[jax.Array, jax.Array, jax.Array]:
    """Fitness, total penalty and Gx of one member `x` (n,) with Params `base`."""
    timing, p = member(prob, x, base)
    s = simulate.summary(prob.setup, timing, p, prob.ref)
    return scored_summary(prob, s, simulate.ball_of(prob.setup, p))


def scored_summary(prob: Problem, summary: simulate.Summary, ball: jax.Array) -> tuple[jax.Array, ...]:
    """Fitness, total penalty (m/s) and Gx (m/s) of one swing's summary (either engine's)."""
    pen = prob.cfg.penalty
    total = sum(objectives.penalties(summary, ball, pen).values())
    return objectives.score(prob.objective, summary, ball, pen, prob.cfg.ball), total, objectives.gx(summary)


# "auto": the whole evaluation measured 0.88x as fast with it at 128 members per device (fixed
# scan), the GA step at 256 per device 1.02x against the old scan (1.2x against the stop rule's
# loop without it), 1.29x at 512 per device (docs/performance.md)
LOWERING_MIN_PER_DEVICE = 256


def lowered(sim: config.Sim, pop: int, devices: int = 0) -> bool:
    """Whether the batched evaluation of `pop` members runs through the CPU lowering (config
    `sim.lowering`; "auto": on CPU, with enough members per device for it to pay)."""
    if sim.lowering != "auto":
        return sim.lowering == "on"
    per_device = pop / max(len(jax.devices()[: devices or None]), 1)
    return lowering.lowering_enabled() and per_device >= LOWERING_MIN_PER_DEVICE


def _sharded(prob: Problem, each: Callable, simulated: int, devices: int) -> Callable:
    """`each(x, base)` (`evaluate` or `evaluate_members`) with its members sharded over the host's
    devices where they divide evenly, through the CPU lowering where it is on for `simulated`
    swings, each member's scores the mean over the timing perturbations (jitter.py)."""

    def scored(x, base):
        s = population_sharding(x.shape[0], devices)
        if s is not None:
            x = jax.lax.with_sharding_constraint(x, s)
        return each(prob, x, base)

    once = lowering.rewrite(scored) if lowered(prob.cfg.sim, simulated, devices) else scored
    return jitter.wrap(prob, once)


def batch_evaluate(prob: Problem, pop: int, devices: int = 0) -> Callable:
    """`evaluate` of `prob` as a function of (x, base) for `pop` members: the population sharded
    over the host's devices where it divides evenly, through the CPU lowering where it is on, each
    member's scores the mean over the timing perturbations where `optimiser.timing_jitter_ms` is on
    (jitter.py: `pop` times their number are simulated). Callers jit it."""
    return _sharded(prob, evaluate, pop * jitter.copies(prob), devices)


def group_evaluate(prob: Problem, n_points: int, pop: int, devices: int = 0) -> Callable:
    """`evaluate` of a group's populations as a function of (x (R, P, n), base (Params with a
    leading R)): the R x P members flattened into one batch, each with its own point's Params,
    sharded and lowered as `batch_evaluate`'s population; (f, pen, gx) each (R, P). Callers jit it."""
    members, copies = n_points * pop, jitter.copies(prob)  # each member's simulated swings
    each = _sharded(prob, evaluate_members, members * copies, devices)

    def group(x, base):
        flat = x.reshape(members, x.shape[-1])
        per_member = jax.tree_util.tree_map(lambda a: jnp.repeat(a, pop * copies, axis=0), base)
        return tuple(a.reshape(n_points, pop) for a in each(flat, per_member))

    return group


summary_jit = jax.jit(simulate.summary, static_argnums=0)


trajectory_jit = jax.jit(simulate.trajectory, static_argnums=0)


def population_sharding(pop: int, devices: int = 0):
    """Shard the population over the devices (one per core of every process of a distributed run;
    the first `devices` if > 0) when it divides evenly."""
    devs = jax.devices()[: devices or None]
    if len(devs) < 2 or pop % len(devs):
        return None
    mesh = jax.sharding.Mesh(np.array(devs), ("pop",))
    return jax.sharding.NamedSharding(mesh, jax.sharding.PartitionSpec("pop"))
