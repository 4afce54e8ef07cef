"""Accuracy of the integrator and time step: one optimised swing on the C engine at several dt.

Usage: python experiments/accuracy_dt.py [runs/DIR/best.json]
"""

import json
import sys

import numpy as np

from swing_mjx import config, model, native, simulate

x = np.array(
    list(json.load(open(sys.argv[1] if len(sys.argv) > 1 else "runs/quick/best.json"))["variables"].values())
)[:8]
for integ in ["euler", "rk4"]:
    for dt in [0.00005, 0.0001, 0.0002, 0.0005, 0.001]:
        try:
            cfg = config.load(overrides=[f"sim.dt={dt}", f"sim.integrator='{integ}'"])
            b = model.build(cfg)
            n = int(round(0.4 / dt))
            rows, _, _ = native.trajectory(b, cfg, x, n)
            C = simulate.COL
            k = np.where(
                (rows[:-1, C["rc_x"]] < b.ball[0])
                & (rows[1:, C["rc_x"]] >= b.ball[0])
                & (rows[1:, C["rc_y"]] < 0)
            )[0]
            k = k[0] if len(k) else -1
            print(
                integ,
                dt,
                "t",
                rows[k, 0].round(4),
                "v",
                rows[k, C["v_x"] : C["v_z"] + 1].round(2),
                "toe/lead cm",
                (100 * rows[k, [C["toe"], C["lead"]]]).round(2),
                "q",
                rows[k, 1:5].round(1),
            )
        except Exception as e:
            print(integ, dt, "fail", e)
