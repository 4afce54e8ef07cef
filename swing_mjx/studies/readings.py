"""Many readings of the open geometry at once, each re-optimised and scored against the paper.

The paper's lost figures 1-3 leave the geometry open (geometry.py lists the choices). A *reading*
is one set of those choices. Readings share the model's structure (bodies, joints, masses), so each
one is a `GeometryParams` (body frames, joint axes, ball) traced through one compiled simulation,
and the GA runs on every reading's population side by side: `vmap` over readings of the GA's
`ask`/`tell` and of the population's evaluation.

Each reading's optimum is then held against the paper's mechanisms (`checks.CHECKS`, and the hub's
height at the address: `TARGETS`): how the clubhead speed is made, not only how large it is. `score` is
the sum of each target's shortfall in its own unit scale, 0 when every target is met.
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
from ..measures import checks, contributions
from ..outputs import report
from ..physics import controls, model, native, simulate
from ..search import optimiser, problem, run


@dataclass(frozen=True)
class Target:
    name: str
    lo: float
    hi: float
    scale: float  # shortfall of one scale unit costs 1 in the score
    unit: str


# The paper's mechanisms (checks.CHECKS), and a plausible driver address for the paper's 1.83 m
# golfer (ours, not one of the paper's figures).
TARGETS = tuple(Target(c.name, c.lo, c.hi, c.scale, c.unit) for c in checks.CHECKS) + (
    Target("hub_height_m", *model.HUB_HEIGHT_M, 0.02, "m"),
)


def measures(result: dict) -> dict[str, float]:
    """The targets' quantities from an optimised member's `best.json`-style result (its report's
    `checks`, and the address's hub height)."""
    r = result["report"]
    nan = float("nan")
    res = r.get("checks") or {}
    m = {c.name: res[c.name]["value"] if c.name in res else nan for c in checks.CHECKS}
    m = {k: nan if v is None else float(v) for k, v in m.items()}
    m["hub_height_m"] = r.get("address", {}).get("hub_height_m", nan)
    return m


def shortfalls(m: dict[str, float]) -> dict[str, float]:
    """Each target's shortfall in scale units (0 = met; a missing value counts 100)."""
    return {t.name: checks.shortfall_of(m[t.name], t.lo, t.hi, t.scale) for t in TARGETS}


def score(m: dict[str, float]) -> float:
    return float(sum(shortfalls(m).values()))


def build_reading(cfg: config.Config, choices: dict) -> tuple[config.Config, model.Built]:
    """The config with one reading's [geometry] choices, and its compiled model.
    Raises config.ConfigError or geometry.GeometryError for a reading that cannot be built."""
    c = config.merge(cfg, {"geometry": choices})
    return c, model.build(c)


def same_structure(a: model.Built, b: model.Built) -> bool:
    """Readings can share one compiled simulation only if nothing but frames and axes differ."""
    ma, mb = a.mj, b.mj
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
    are compared under the paper's search), run side by side (one compiled evaluation)."""
    gp = run.ga_params(prob)
    n_read = jax.tree_util.tree_leaves(geo)[0].shape[0]
    base = dataclasses.replace(simulate.broadcast(prob.default_params, n_read), geometry=geo)

    @jax.jit
    def evaluate_tell(st, x, b):
        f, _, _ = jax.vmap(functools.partial(problem.evaluate, prob))(x, b)
        return jax.vmap(optimiser.tell)(st, x, f)

    init = jax.jit(jax.vmap(lambda k: optimiser.init(k, gp, pop)))
    ask = jax.jit(jax.vmap(optimiser.ask, in_axes=(0, 0, None)))
    key = jax.random.PRNGKey(seed)
    for g in range(generations + 1):
        keys = jax.random.split(jax.random.fold_in(key, g), n_read)
        if g == 0:
            st = init(keys)
            st = evaluate_tell(st, st.pop, base)
        else:
            st = evaluate_tell(st, ask(keys, st, gp), base)
        best = np.asarray(st.best_f)
        log(
            f"  gen {g:3d}/{generations}: best fitness over readings {best.max():7.2f}, median {np.median(best):7.2f}"
        )
    return np.asarray(st.best_x), np.asarray(st.best_f)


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
        out.append({"variables": dict(zip(prob.names, map(float, best_x[r]))), "fitness": f, "report": rep})
    return out
