"""What opens and closes the wrist through a swing (experiments/2026-12-17_open_elements/README.md, "What keeps the wrist
cocked").

The swing is re-simulated on the C engine with the report's integrator and step
(`sim.report_integrator`, `sim.report_dt`; native.trajectory).
At every `--every`-th step the wrist's row of the equations of motion, `M_w . qacc + c_w = tau_w`,
is split into the generalised torques on the wrist from: `M_Wrist` itself; the arm chain's
accelerations (`-M_wj qacc_j`, torso, shoulder and arm); the shaft's joints' accelerations; the
velocity-product terms (centrifugal and Coriolis: `c_w` with gravity taken out); and gravity. Each
is positive where it opens the wrist (raises `Q_Wrist`). The wrist's stops (`[passive]`, off by
default) are in none of the columns, so with a stop on the columns do not sum to the wrist's
acceleration.

Usage: python experiments/2026-12-17_open_elements/wrist_passive.py [best.json | -] [--set KEY=VALUE ...] [--every N]
(`-`: the config's own [timing], the default's optimum).
"""

import argparse
import json

import mujoco
import numpy as np

from swing_mjx import config, runtime
from swing_mjx.evaluation import analysis
from swing_mjx.names import PAPER_OFFSET
from swing_mjx.physics import controls, native
from swing_mjx.search import problem

COLS = ("t (s)", "Q_Wrist (deg)", "dQ_Wrist (rad/s)", "M_Wrist", "arm chain", "shaft", "velocity", "gravity")


def split(prob: problem.Problem, x: np.ndarray, every: int) -> np.ndarray:
    cfg = prob.cfg
    c = controls.unravel(prob.objective.controls, x)
    _, qpos, qvel = native.trajectory(prob.setup.built, cfg, c, prob.setup.n_steps)
    m = prob.setup.built.mj
    d = mujoco.MjData(m)
    w = 3  # the wrist's dof (torso, shoulder, arm, wrist, then the shaft's six)
    law = native.Law(cfg, c)
    full = np.zeros((m.nv, m.nv))
    out = []
    for k in range(0, len(qpos), every):
        d.qpos[:], d.qvel[:], d.time = qpos[k], qvel[k], k * cfg.sim.dt
        tau, ctrl = law(d.time, d.qpos[:4] + PAPER_OFFSET, d.qvel[:4].copy())
        d.ctrl[:] = ctrl
        mujoco.mj_forward(m, d)
        mujoco.mj_fullM(m, full, d.qM)
        chain, shaft = -(full[w, :3] @ d.qacc[:3]), -(full[w, 4:] @ d.qacc[4:])
        bias = d.qfrc_bias[w]
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        grav = d.qfrc_bias[w]
        q_deg = np.rad2deg(qpos[k, w] + PAPER_OFFSET[w])
        out.append((d.time, q_deg, qvel[k, w], tau[w], chain, shaft, -(bias - grav), -grav))
    return np.array(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("best", nargs="?", default="-")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--every", type=int, default=50)
    a = ap.parse_args()
    runtime.host_devices()
    cfg = config.load("configs/paper.toml", a.set)
    sim = cfg.sim  # the swing as its report re-simulates it
    prob = problem.make_problem(
        config.merge(cfg, {"sim": {"integrator": sim.report_integrator, "dt": sim.report_dt}})
    )
    if a.best == "-":
        x = analysis.config_member(prob)
    else:
        x = np.array(list(json.load(open(a.best))["variables"].values()), float)
    rows = split(prob, x, a.every)
    print("  ".join(f"{c:>12}" for c in COLS), "(N m, + opens the wrist)")
    for r in rows:
        print("  ".join(f"{v:12.3f}" if i == 0 else f"{v:12.1f}" for i, v in enumerate(r)))


if __name__ == "__main__":
    main()
