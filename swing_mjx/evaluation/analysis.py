"""One swing re-simulated on MuJoCo's C engine for its report: the search's own step beside the
report's accuracy (`sim.report_integrator`, `sim.report_dt`), with every measure of its
`Trajectory` (`measured`: where its clubhead speed came from, the paper's checks, the posture,
the grip's load, the energy budget) and its timing's sensitivity. `optimise`, `simulate` and every
sweep point report through `analyse`, so their reports read alike; this is where a report's cost
is (the outputs only write it).
"""

from __future__ import annotations

from collections.abc import Callable

import jax
import jax.numpy as jnp
import numpy as np

from .. import config
from ..measures import checks, contributions, energy, loads, posture
from ..measures.trajectory import Trajectory
from ..physics import controls, model, native, simulate
from ..search import problem
from . import repeatability, summary


def config_member(prob: problem.Problem) -> np.ndarray:
    """The config's own member: its [timing] value of each of the objective's genes."""
    c = controls.from_config(prob.objective.controls, prob.cfg.timing)
    return np.asarray(controls.ravel(c, xp=np))


rows_summary = jax.jit(simulate.summary_of_rows)


def native_swing(
    prob: problem.Problem, genes, rcfg: config.Config, built: model.Built
) -> tuple[dict, float, Trajectory]:
    """One member on MuJoCo's C engine with the model `built` of config `rcfg`: its report, fitness
    and trajectory."""
    rows, qpos, qvel = native.trajectory(built, rcfg, genes, rcfg.sim.n_steps)
    s = rows_summary(rows, simulate.GeometryParams.from_built(built), prob.ref)
    rep, f = summary.summary_report(
        prob.objective, prob.cfg.penalty, s, jnp.asarray(built.ball), prob.cfg.ball
    )
    return rep, f, Trajectory(built, rows, qpos, qvel, rep["impact_time_s"])


def measured(traj: Trajectory, rep: dict, onset: np.ndarray, passive: config.Passive) -> dict:
    """What the measures add to a swing's report `rep`: where its speed came from, the paper's
    checks, the posture at address and impact, the grip's load and the energy budget."""
    out = contributions.report(traj)
    out.update(checks.report(traj, rep | out, onset))
    out.update(posture.report(traj))
    out.update(loads.report(traj, passive))
    out["energy_budget_j"] = energy.budget(traj, passive)
    return out


def analyse(
    prob: problem.Problem,
    member: np.ndarray,
    search_f: float | None = None,
    log: Callable[[str], None] = lambda s: None,
) -> tuple[dict, Trajectory]:
    """One member's report, with where its clubhead speed came from and the paper's checks, and its
    full trajectory: the swing re-simulated on the C engine at the report's accuracy
    (`sim.report_integrator`, `sim.report_dt`). Beside it, `search`: the same swing at the search's
    own step (`sim.integrator`, `sim.dt`), its status and fitness (the GA's, `search_f`, where given;
    else the C engine's at that step), so a search whose swings diverge is never hidden behind a
    sound report. Progress goes to `log`."""
    sim = prob.cfg.sim
    genes = controls.unravel(prob.objective.controls, np.asarray(member))
    srep, sf, _ = native_swing(prob, genes, prob.cfg, prob.setup.built)  # the search's own model
    log(
        f"re-simulating the swing on MuJoCo's C engine ({sim.report_integrator}, dt {1000 * sim.report_dt:g} ms) "
        "for the report ..."
    )
    rcfg = config.merge(prob.cfg, {"sim": {"integrator": sim.report_integrator, "dt": sim.report_dt}})
    rb = model.build(rcfg)
    rep, _, traj = native_swing(prob, genes, rcfg, rb)
    search = {"integrator": sim.integrator, "dt_s": sim.dt, "status": srep["status"]}
    if "miss_distance_m" in srep:
        search["miss_distance_m"] = srep["miss_distance_m"]
    search["fitness"] = sf if search_f is None else search_f
    rep["search"] = search
    rep["search_fitness"] = search["fitness"]
    rep["simulated_with"] = {
        "engine": "MuJoCo C, float64",
        "integrator": sim.report_integrator,
        "dt_s": sim.report_dt,
    }
    rep.update(measured(traj, rep, np.asarray(genes.onset), prob.cfg.passive))
    rep["timing_sensitivity"] = repeatability.timing_sensitivity(prob, np.asarray(member, float))
    rep["headline"] = summary.headline(rep)  # the text report's first line, hints included, in the JSON too
    return rep, traj
