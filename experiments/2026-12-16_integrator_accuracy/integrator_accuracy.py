"""Outcome error of each integrator and time step against a dt -> 0 reference (the
integrator and step at equal accuracy). C engine, the same muscle law and impact rule as MJX.

For a few swings (the config's own timing, the synthetic golfer's true controls, and any
`best.json` given), each integrator (Euler, implicitfast, RK4) at each dt is held against RK4 at
dt = 12.5 us: Gx, Gy, Gz at impact (m/s), the shaft deflections at impact and their extremes (cm),
and the impact time (ms). The cost column is the C step's time per simulated second (one core),
RK4 paying four model evaluations per step. Usage:
python experiments/2026-12-16_integrator_accuracy/integrator_accuracy.py [--out experiments/2026-12-16_integrator_accuracy/integrator_accuracy_2026-12-16.csv] [best.json ...]
"""

import argparse
import csv
import json
import time

import numpy as np

from swing_mjx import config
from swing_mjx.physics import controls, model, native, simulate

C = simulate.COL
DTS = (0.0001, 0.0002, 0.00025, 0.0004, 0.0005, 0.0008, 0.001)
REF = ("rk4", 0.0000125)


def outcomes_of(cfg: config.Config, genes) -> tuple[dict, float]:
    b = model.build(cfg)
    t0 = time.perf_counter()
    rows, _, _ = native.trajectory(b, cfg, genes, cfg.sim.n_steps)
    sec = time.perf_counter() - t0
    at = simulate.impact_from_rows(rows, simulate.GeometryParams.from_built(b))
    if at is None:
        return {}, sec
    k = int(np.searchsorted(rows[:, C["t"]], at[C["t"]]))
    return {
        "gx": at[C["v_x"]],
        "gy": at[C["v_y"]],
        "gz": at[C["v_z"]],
        "toe_cm": 100 * at[C["toe"]],
        "lead_cm": 100 * at[C["lead"]],
        "toe_max_cm": 100 * rows[:k, C["toe"]].max(),
        "lag_max_cm": 100 * rows[:k, C["lead"]].min(),
        "t_ms": 1000 * at[C["t"]],
    }, sec


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("best", nargs="*")
    ap.add_argument(
        "--out", default="experiments/2026-12-16_integrator_accuracy/integrator_accuracy_2026-12-16.csv"
    )
    a = ap.parse_args()
    base = config.load()
    swings = {"config": controls.from_config(controls.Timing, base.timing)}
    truth = config.load("configs/golfer_example_truth.toml").timing
    swings["golfer_truth"] = controls.from_config(controls.ScaledTiming, truth)
    for p in a.best:
        v = json.load(open(p))["variables"]
        swings[p] = controls.unravel(
            controls.Timing, np.array([v[k] for k in controls.names(controls.Timing)])
        )
    rows = []
    for name, genes in swings.items():
        ref, _ = outcomes_of(config.merge(base, {"sim": {"integrator": REF[0], "dt": REF[1]}}), genes)
        for integ in ("euler", "implicitfast", "rk4"):
            for dt in DTS:
                out, sec = outcomes_of(config.merge(base, {"sim": {"integrator": integ, "dt": dt}}), genes)
                err = {k: abs(out[k] - ref[k]) if k in out else np.nan for k in ref}
                speed = max(err["gx"], err["gy"], err["gz"])
                defl = max(err[k] for k in ("toe_cm", "lead_cm", "toe_max_cm", "lag_max_cm"))
                row = {"swing": name, "integrator": integ, "dt": dt, "max_speed_err_mps": speed}
                row |= {"max_deflection_err_cm": defl, "impact_time_err_ms": err["t_ms"]}
                row |= {
                    "c_seconds_per_sim_second": sec / base.sim.horizon,
                    "ok": speed <= 0.05 and defl <= 0.3,
                }
                rows.append(row | {f"err_{k}": v for k, v in err.items()})
                print(
                    " ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in row.items())
                )
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
