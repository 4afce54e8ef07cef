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
from ..evaluation import summary
from ..measures import checks, contributions, posture
from ..measures.trajectory import Trajectory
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
        rep, f = summary.summary_report(prob.objective, c.penalty, sr, jnp.asarray(b.ball), c.ball)
        genes = controls.unravel(prob.objective.controls, np.asarray(best_x[r]))
        traj = Trajectory(b, *native.trajectory(b, c, genes, prob.setup.n_steps), rep["impact_time_s"])
        rep.update(contributions.report(traj))
        rep.update(checks.report(traj, rep, np.asarray(genes.onset)))
        rep.update(posture.report(traj))
        out.append({"variables": dict(zip(prob.names, map(float, best_x[r]))), "fitness": f, "report": rep})
    return out


# The whole range each open choice can take that a golfer's top of backswing allows (deg, m).
# Sz azimuths outside 90-300 deg put the arm's lowest point behind the golfer at the address; the
# top arm is drawn by its elevation and its angle to Sz (90 = the paper's ab/adduction plane), on the
# side away from the target.
# (Sz's tilt and azimuth are in the pose that geometry.shoulder_axis_pose names.)
RANGES = {
    "shoulder_axis_tilt_deg": (40.0, 60.0),
    "shoulder_axis_azimuth_deg": (90.0, 300.0),
    "top_arm_elevation_deg": (0.0, 50.0),
    "arm_cone_deg": (70.0, 110.0),
    "wrist_axis_deg": (-90.0, 90.0),
    "address_q_arm_deg": (60.0, 120.0),
    "address_torso_deg": (80.0, 110.0),
    "ball_offset_x": (-0.10, 0.20),
}


def top_arm_azimuth(sz: np.ndarray, elev: float, cone: float) -> float:
    """Azimuth (deg) of the top arm at `elev` that makes `cone` deg with `sz` (at the top), of the
    (usually two) solutions the one pointing farthest away from the target; nan where none points
    away (x < 0)."""
    grid = np.arange(-180.0, 180.0, 0.25)
    dirs = np.array([geometry.direction(elev, p) for p in grid])
    err = np.degrees(np.arccos(np.clip(dirs @ sz, -1, 1))) - cone
    hit = np.where(np.sign(err) != np.sign(np.roll(err, -1)))[0]
    if len(hit) == 0:
        return float("nan")
    i = hit[np.argmin(dirs[hit, 0])]
    return float(grid[i]) if dirs[i, 0] < 0 else float("nan")


def choices(row: dict, geo: config.GeometryChoices) -> dict:
    """A reading's [geometry] keys from a drawn row (`geo`: the config's other [geometry] keys)."""
    ch = {k: v for k, v in row.items() if k not in ("arm_cone_deg", "ball_offset_x")}
    sz = geometry.shoulder_axis_at_top(dataclasses.replace(geo, **ch))
    ch["top_arm_azimuth_deg"] = top_arm_azimuth(sz, row["top_arm_elevation_deg"], row["arm_cone_deg"])
    ch["ball_offset"] = [row["ball_offset_x"], 0.0, 0.0]
    return ch


def draw(n: int, seed: int) -> list[dict]:
    rng = np.random.default_rng(seed)
    keys = list(RANGES)
    u = (np.argsort(rng.random((len(keys), n)), axis=1).T + rng.random((n, len(keys)))) / n
    out = []
    for row in u:
        out.append({k: float(lo + f * (hi - lo)) for k, (lo, hi), f in zip(keys, RANGES.values(), row)})
    return out


def build_one(row: dict, cfg: config.Config, lie: float, driver: bool):
    """One drawn reading built, or why it is unusable: with `lie` > 0 the wrist is cocked at the
    address so that the club stands at that lie (cocked_for_lie); with `driver`, a reading
    whose address is not a driver's (posture.ADDRESS_RANGES) or lies past the wrist's ulnar stop
    (a stop that is on) is unusable."""
    ch = choices(row, cfg.geometry)
    if not np.isfinite(ch["top_arm_azimuth_deg"]):
        return "no top arm at that elevation makes that angle with Sz"
    try:
        c, b = cocked_for_lie(cfg, ch, lie) if lie > 0 else build_reading(cfg, ch)
    except (config.ConfigError, geometry.GeometryError) as e:
        return str(e)
    if driver:
        at = posture.address(b)
        outside = [k for k, inside in posture.within(at, posture.ADDRESS_RANGES).items() if not inside]
        if outside:
            return "not a driver's address: " + ", ".join(f"{k} {at[k]:.3g}" for k in outside)
        q_wrist = 180.0 - c.geometry.address_wrist_deg
        if c.passive.wrist_max_stiffness > 0 and q_wrist > c.passive.wrist_max_deg:
            return f"the address's wrist ({q_wrist:.1f} deg) lies past the ulnar stop"
    return c, b
