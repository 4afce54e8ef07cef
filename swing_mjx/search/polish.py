"""Gradient polish of the GA's best member (beyond the paper): MJX is differentiable, so the
fitness of one swing can be climbed with optax's Adam through the whole simulation.

The impact time is found by interpolating the crossing of the ball's plane, so Gx at impact is a
smooth function of the timing vector between crossings, but the penalties have kinks; we keep the
best point seen and report whether the polish improved on the GA.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import jax
import jax.numpy as jnp
import numpy as np
import optax

from . import problem
from .problem import Problem


def polish(prob: Problem, x0: np.ndarray, steps: int, lr: float, log: Callable[[str], None] = print) -> dict:
    base = prob.default_params
    # the gradient needs the fixed-length scan (a while loop has no reverse-mode derivative)
    prob = dataclasses.replace(prob, setup=dataclasses.replace(prob.setup, stop_at_impact=False))
    lo, hi = jnp.asarray(prob.lo), jnp.asarray(prob.hi)

    def fitness(x):
        f, _, _ = problem.evaluate(prob, x[None, :], base)
        return f[0]

    value_and_grad = jax.jit(jax.value_and_grad(fitness))
    opt = optax.adam(lr)
    x = jnp.asarray(x0)
    state = opt.init(x)
    f0 = None
    best_x, best_f = x, -np.inf
    history = []
    for i in range(steps + 1):
        f, g = value_and_grad(x)  # the value at x, and the way up from it
        f = float(f)
        f0 = f if f0 is None else f0
        history.append(f)
        if f > best_f:
            best_x, best_f = x, f
        if i:
            log(f"polish step {i}/{steps}: fitness {f:.3f} (best {best_f:.3f}, GA {f0:.3f})")
        if i == steps:
            break
        if not np.all(np.isfinite(np.asarray(g))):
            log(f"polish step {i + 1}: non-finite gradient, stopping")
            break
        upd, state = opt.update(-g, state, x)  # ascend
        x = jnp.clip(optax.apply_updates(x, upd), lo, hi)
    return {
        "x": np.asarray(best_x),
        "fitness": best_f,
        "ga_fitness": f0,
        "improved": best_f > f0,
        "gain": best_f - f0,
        "history": history,
    }
