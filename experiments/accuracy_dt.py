"""Accuracy of the integrator and time step: one optimised swing on the C engine at several dt.

Impact is found by the simulation's own rule (`simulate.impact_from_rows`). Usage:
python experiments/accuracy_dt.py [runs/DIR/best.json]
"""

import json
import sys

import numpy as np

from swing_mjx import config, controls, model, native, simulate

best = json.load(open(sys.argv[1] if len(sys.argv) > 1 else "runs/quick/best.json"))
x = np.array([best["variables"][k] for k in controls.names(controls.Timing)])
genes = controls.unravel(controls.Timing, x)
C = simulate.COL
for integ in ["euler", "rk4"]:
    for dt in [0.00005, 0.0001, 0.0002, 0.0005, 0.001]:
        cfg = config.load(overrides=[f"sim.dt={dt}", f"sim.integrator='{integ}'"])
        b = model.build(cfg)
        rows, _, _ = native.trajectory(b, cfg, genes, cfg.sim.n_steps)
        at = simulate.impact_from_rows(rows, simulate.GeometryParams.from_built(b))
        if at is None:
            print(integ, dt, "no impact")
            continue
        print(
            f"{integ:6s} dt {dt:.5f}  t {at[C['t']]:.4f}  v {np.round(at[C['v_x'] : C['v_z'] + 1], 2)}  "
            f"toe/lead cm {np.round(100 * at[[C['toe'], C['lead']]], 2)}  q {np.round(at[1:5], 1)}"
        )
