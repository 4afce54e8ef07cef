"""Many readings of the open geometry at once, each re-optimised and scored against the paper.

The paper's lost figures 1-3 leave the geometry open (geometry.py lists the choices). A *reading*
is one set of those choices. Readings share the model's structure (bodies, joints, masses), so each
one is a `GeometryParams` (body frames, joint axes, ball) traced through one compiled simulation,
and the GA runs on every reading's population side by side, as a sweep's points do (the sweep's
multi-point search on MJX, sweeps/search.py).

Each reading's optimum is then held against the paper's mechanisms (`checks.CHECKS`, and the hub's
height at the address: `checks.TARGETS`): how the clubhead speed is made, not only how large it is. `score` is
the sum of each target's shortfall in its own unit scale, 0 when every target is met.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import jax
import jax.numpy as jnp
import numpy as np

from .. import config
from ..measures import checks, contributions, posture
from ..outputs import report
from ..physics import controls, geometry, model, native, simulate
from ..search import problem
from .sweeps import search


def measures(result: dict) -> dict[str, float]:
    """The targets' quantities (`checks.TARGETS`) from an optimised member's `best.json`-style
    result: its report's `checks`, and what `checks.ADDRESS` reads from its report."""
    r = result["report"]
    nan = float("nan")
    res = r.get("checks") or {}
    m = {c.name: res[c.name]["value"] if c.name in res else nan for c in checks.CHECKS}
    m = {k: nan if v is None else float(v) for k, v in m.items()}
    return m | checks.address_measures(r)


def shortfalls(measured: dict[str, float]) -> dict[str, float]:
    """Each target's shortfall in scale units (0 = met; a missing value counts 100)."""
    return {t.name: checks.shortfall_of(measured[t.name], t.lo, t.hi, t.scale) for t in checks.TARGETS}


def score(measured: dict[str, float]) -> float:
    return float(sum(shortfalls(measured).values()))


def build_reading(cfg: config.Config, choices: dict) -> tuple[config.Config, model.Built]:
    """The config with one reading's [geometry] choices, and its compiled model.
    Raises config.ConfigError or geometry.GeometryError for a reading that cannot be built."""
    c = config.merge(cfg, {"geometry": choices})
    return c, model.build(c)


def cocked_for_lie(
    cfg: config.Config, choices: dict, lie_deg: float, tol_deg: float = 0.1, tries: int = 6
) -> tuple[config.Config, model.Built]:
    """`build_reading` with the wrist cocked at the address (`address_wrist_deg`) so that the club's
    lie there is `lie_deg` (posture.py: the shaft standing at its lie with the sole flat). Cocking
    about the text's hinge turns the shaft in its own vertical plane, so the lie falls about one
    degree per degree of cock: a secant search from that slope, to `tol_deg`. Raises
    geometry.GeometryError where it does not settle within `tries`."""
    cock, slope = 0.0, -1.0
    c, b = build_reading(cfg, choices | {"address_wrist_deg": cock})
    lie = posture.address(b)["lie_deg"]
    for _ in range(tries):
        if abs(lie - lie_deg) <= tol_deg:
            return c, b
        step = (lie_deg - lie) / slope
        c, b = build_reading(cfg, choices | {"address_wrist_deg": cock + step})
        new = posture.address(b)["lie_deg"]
        slope = (new - lie) / step if abs(new - lie) > 1e-6 else slope
        cock, lie = cock + step, new
    if abs(lie - lie_deg) <= tol_deg:
        return c, b
    raise geometry.GeometryError(
        f"geometry: no address_wrist_deg gives the lie {lie_deg:g} deg (reached {lie:.2f})"
    )


def same_structure(first: model.Built, second: model.Built) -> bool:
    """Readings can share one compiled simulation only if nothing but frames and axes differ."""
    ma, mb = first.mj, second.mj
    keys = ("body_parentid", "jnt_type", "body_mass", "body_inertia", "body_ipos", "jnt_stiffness")
    return (ma.nbody, ma.njnt, ma.nv) == (mb.nbody, mb.njnt, mb.nv) and all(
        np.array_equal(getattr(ma, k), getattr(mb, k)) for k in keys
    )


def stack(geoms: list[simulate.GeometryParams]) -> simulate.GeometryParams:
    return jax.tree_util.tree_map(lambda *xs: jnp.stack(xs), *geoms)


def optimise_readings(
    prob: problem.Problem,
    geo: simulate.GeometryParams,
    pop: int,
    generations: int,
    seed: int,
    log: Callable[[str], None] = print,
) -> tuple[np.ndarray, np.ndarray]:
    """Best member (R, n) and fitness (R,) of each of R readings (`geo` with leading R) after
    `generations` generations of the paper's GA (whatever `optimiser.strategy` says: the readings
    are compared under the paper's search) at `pop` members, the plateau rule off: the sweep's
    multi-point search on MJX, which traces the geometry (sweeps/search.py: one compiled
    evaluation, common random numbers)."""
    opt = {
        "strategy": "ga",
        "population": pop,
        "generations": generations,
        "seed": seed,
        "plateau_generations": 0,
    }
    ga = problem.make_problem(config.merge(prob.cfg, {"optimiser": opt}), prob.setup)
    n_read = jax.tree_util.tree_leaves(geo)[0].shape[0]
    bases = dataclasses.replace(simulate.broadcast(ga.default_params, n_read), geometry=geo)
    kern = search.group_kernel(ga, bases, [f"reading {i}" for i in range(n_read)], engine="mjx")
    res = search.optimise_group(kern, log=log)
    return np.stack([r.best_x for r in res]), np.array([r.best_f for r in res])


def results(
    prob: problem.Problem,
    geo: simulate.GeometryParams,
    best_x: np.ndarray,
    reading_cfgs: list[config.Config],
    builts: list[model.Built],
) -> list[dict]:
    """A `best.json`-style result (variables, report with the speed split) per reading's best."""
    timing, p = problem.member(prob, jnp.asarray(best_x), prob.default_params)
    p = dataclasses.replace(p, geometry=geo)
    batch = jax.jit(jax.vmap(simulate.summary, in_axes=(None, 0, 0, None)), static_argnums=0)
    s = batch(prob.setup, timing, p, prob.ref)
    out = []
    for r, (c, b) in enumerate(zip(reading_cfgs, builts)):
        sr = jax.tree_util.tree_map(lambda a: a[r], s)
        rep, f = report.summary_report(prob.objective, c.penalty, sr, jnp.asarray(b.ball), c.ball)
        genes = controls.unravel(prob.objective.controls, np.asarray(best_x[r]))
        rows, qpos, qvel = native.trajectory(b, c, genes, prob.setup.n_steps)
        rep.update(contributions.report(b, rows, qpos, qvel, rep["impact_time_s"]))
        rep.update(checks.report(b, rows, qpos, qvel, rep, np.asarray(genes.onset)))
        rep.update(posture.report(b, rows, qpos, rep["impact_time_s"]))
        out.append({"variables": dict(zip(prob.names, map(float, best_x[r]))), "fitness": f, "report": rep})
    return out
