"""Screened readings polished as `optimise` polishes its best: each reading of a geometry-search
CSV rebuilt (the wrist cocked for a 58 deg lie at a driver's address), its screened genes polished
by polish.local_cmaes at the config's `optimiser.polish_*` settings and step, and the polished
swing re-reported with the paper's checks.

Usage: python polish_readings.py CSV ROW [ROW ...] [--config CONFIG] [--set KEY=VALUE ...]
           [--out polished.csv]
  e.g. python polish_readings.py rerun_top8_rk4_05ms.csv 0 1 2 3 5 8 16 24 --out polished_top.csv

ROW is a 0-based row of CSV (a scripts/geometry_search.py output with its genes). One output row
per reading: its row, the screened and the polished fitness at the search's step, the report's
fitness, the checks passed, `Gx`, `Gy`, `Gz`, the head's rise, the penalties, the seconds and the
polished genes.
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from pathlib import Path

import numpy as np

from swing_mjx import config
from swing_mjx.evaluation import analysis
from swing_mjx.search import polish, problem
from swing_mjx.studies import readings

ROOT = Path(__file__).resolve().parents[2]
LIE_DEG = 58.0  # the screens' lie (geometry_search.py --lie 58 --driver-address)


def polished_row(cfg: config.Config, row: dict, index: int) -> dict:
    drawn = {k: float(row[k]) for k in readings.RANGES} | {
        "shoulder_axis_pose": row.get("shoulder_axis_pose", "top")
    }
    built = readings.build_one(drawn, cfg, LIE_DEG, True)
    if isinstance(built, str):
        return {"row": index, "status": built}
    reading_cfg, _ = built
    prob = problem.make_problem(reading_cfg)
    x0 = np.array([float(row[name]) for name in prob.names])
    opt = reading_cfg.optimiser
    t0 = time.time()
    out = polish.local_cmaes(
        prob, x0, opt.polish_steps, opt.polish_sigma, opt.polish_members, opt.seed, log=lambda s: None
    )
    rep, _ = analysis.analyse(prob, out["x"], out["fitness"])
    gx, gy, gz = rep["clubhead_velocity_mps"]
    return {
        "row": index,
        "status": rep["status"],
        "screened_fitness": round(out["ga_fitness"], 4),
        "polished_fitness": round(out["fitness"], 4),
        "report_fitness": round(float(rep["fitness"]), 4),
        "checks_passed": rep["checks_passed"],
        "gx_mps": round(gx, 2),
        "gy_mps": round(gy, 2),
        "gz_mps": round(gz, 2),
        "head_rise_m": round(rep["posture"]["impact"]["values"]["head_rise_m"], 3),
        "penalty_mps": round(float(sum(rep["penalties"].values())), 3),
        "seconds": round(time.time() - t0, 1),
        **dict(zip(prob.names, np.round(out["x"], 6).tolist())),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv", help="a scripts/geometry_search.py output with its genes")
    ap.add_argument("rows", nargs="+", type=int, help="0-based rows of CSV to polish")
    ap.add_argument("--config", default=str(ROOT / "configs/paper.toml"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--out", default="polished.csv")
    args = ap.parse_args(argv)
    cfg = config.load(args.config, args.set)
    with open(args.csv) as f:
        table = list(csv.DictReader(f))
    done = []
    for index in args.rows:
        done.append(polished_row(cfg, table[index], index))
        print(f"row {index}: {done[-1]}", file=sys.stderr, flush=True)
    keys = list(dict.fromkeys(k for d in done for k in d))
    with open(args.out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=keys)
        writer.writeheader()
        writer.writerows(done)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
