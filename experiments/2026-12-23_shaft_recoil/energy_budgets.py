"""Swings' energy budgets and their clubhead paths at the ball: one JSON line per swing.

Usage: python energy_budgets.py [--config CONFIG] [--genes GENES.jsonl] [--set KEY=VALUE ...] [--tag T]

Each swing is the config's own `[timing]`, or the `genes` of the first line of GENES.jsonl (a
`polish_grid.py` or `seed_curves.py` line), re-simulated at the report's step on MuJoCo's C engine
(analysis.analyse). A line has the report's fitness and `Gx, Gy, Gz`; the clubhead's speed and its
path's angle across the target line at impact (positive: toward +y, outside in); the energy budget
(swing_mjx/measures/energy.py); the velocity split by source; and the head's arc around impact,
every 2 ms from 24 ms before to 10 ms after: its point `r_c` (m), velocity (m/s) and path angle;
and each joint's column of the head's Jacobian at impact (where that joint alone moves the head,
and the share of it along the line) with the joint's speed.
"""

from __future__ import annotations

import argparse
import json

import mujoco
import numpy as np

from swing_mjx import config
from swing_mjx.evaluation import analysis
from swing_mjx.measures import contributions
from swing_mjx.physics import model
from swing_mjx.search import problem

ARC_S = (-0.024, 0.010, 0.002)  # the arc's window around impact and its spacing (s)


def _genes(path: str | None) -> dict | None:
    if path is None:
        return None
    with open(path) as f:
        return json.loads(f.readline())["genes"]


def _member(prob: problem.Problem, genes: dict | None) -> np.ndarray:
    if genes is None:
        return analysis.config_member(prob)
    return np.array([float(genes[name]) for name in prob.names])


def _report_model(prob: problem.Problem) -> model.Built:
    sim = prob.cfg.sim
    return model.build(
        config.merge(prob.cfg, {"sim": {"integrator": sim.report_integrator, "dt": sim.report_dt}})
    )


def head_arc(built: model.Built, traj, t_impact: float) -> list[dict]:
    """The clubhead point's position, velocity and path angle (deg) every ARC_S around impact, on
    the report's model `built`."""
    rows, qpos, qvel = traj.rows, traj.qpos, traj.qvel
    d = mujoco.MjData(built.mj)
    out = []
    for dt in np.arange(*ARC_S):
        k = int(np.argmin(np.abs(rows[:, 0] - (t_impact + dt))))
        point, jac = contributions.head_jacobian(built, d, qpos[k])
        v = jac @ qvel[k]
        out.append(
            {
                "t_s": round(float(rows[k, 0]), 5),
                "r_c_m": [round(float(x), 4) for x in point],
                "v_mps": [round(float(x), 2) for x in v],
                "path_deg": round(float(np.degrees(np.arctan2(v[1], v[0]))), 1),
            }
        )
    return out


def impact_columns(built: model.Built, traj, t_impact: float) -> dict:
    """Each joint's column of the clubhead point's Jacobian at the step after impact (m/s per
    rad/s: where that joint alone would move the head) and the joint's speed then (rad/s), on the
    report's model `built`."""
    rows, qpos, qvel = traj.rows, traj.qpos, traj.qvel
    m, d = built.mj, mujoco.MjData(built.mj)
    k, _ = contributions.bracket(rows[:, 0], t_impact)
    _, jac = contributions.head_jacobian(built, d, qpos[k])
    return {
        m.joint(m.dof_jntid[i]).name: {
            "column": [round(float(x), 4) for x in jac[:, i]],
            "along_line": round(float(jac[0, i] / max(np.linalg.norm(jac[:, i]), 1e-12)), 3),
            "speed_radps": round(float(qvel[k, i]), 3),
        }
        for i in range(m.nv)
    }


def one_swing(cfg: config.Config, genes: dict | None, tag: str) -> dict:
    prob = problem.make_problem(cfg)
    rep, traj = analysis.analyse(prob, _member(prob, genes))
    gx, gy, gz = rep["clubhead_velocity_mps"]
    built = _report_model(prob)  # the model the report's trajectory was stepped on
    return {
        "tag": tag,
        "report_fitness": rep["fitness"],
        "checks_passed": rep.get("checks_passed"),
        "clubhead_velocity_mps": [gx, gy, gz],
        "clubhead_speed_mps": rep["clubhead_speed_mps"],
        "path_deg": float(np.degrees(np.arctan2(gy, gx))),
        "ball_m": [float(x) for x in prob.setup.built.ball],
        "energy_budget_j": rep["energy_budget_j"],
        "velocity_contribution_mps": rep["velocity_contribution_mps"],
        "head_arc": head_arc(built, traj, rep["impact_time_s"]),
        "impact_columns": impact_columns(built, traj, rep["impact_time_s"]),
    }


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="configs/paper.toml")
    ap.add_argument("--genes", help="a JSON-lines file whose first line has `genes`")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--tag", default="")
    args = ap.parse_args(argv)
    cfg = config.load(args.config, args.set)
    print(json.dumps(one_swing(cfg, _genes(args.genes), args.tag)), flush=True)


if __name__ == "__main__":
    main()
