"""One JSON line per `swing-mjx optimise` run directory: its search, fitness, checks and genes.

Usage: python collect.py TAG RUN_DIR [RUN_DIR ...] >> runs.jsonl

Each line has the run's tag, seed, strategy, population, generations run, the evaluations it spent
(the search's and the polish's), the GA's or the restarts' end, the polished search fitness, the
report's fitness and checks, `Gx`, `Gy`, `Gz`, the head's rise and the genes, so that
experiments/2026-12-22_best_known/earn.py can read it.
"""

from __future__ import annotations

import argparse
import json
import tomllib
from pathlib import Path


def line(tag: str, run: Path) -> dict:
    best = json.loads((run / "best.json").read_text())
    opt = tomllib.loads((run / "config.toml").read_text())["optimiser"]
    report = best["report"]
    polish = best.get("polish") or {}
    spent = best["population"] * (best["generations_run"] + 1)
    spent += 1 + opt["polish_members"] * opt["polish_steps"] if polish else 0
    return {
        "tag": tag,
        "seed": opt["seed"],
        "strategy": opt["strategy"],
        "population": best["population"],
        "generations_run": best["generations_run"],
        "evaluations": spent,
        "search_end": round(best["ga_fitness"], 4),
        "search_fitness": round(best["fitness"], 4),
        "report_fitness": round(report["fitness"], 4),
        "checks_passed": report["checks_passed"],
        "clubhead_velocity_mps": [round(v, 2) for v in report["clubhead_velocity_mps"]],
        "head_rise_m": round(report["posture"]["impact"]["values"]["head_rise_m"], 3),
        "genes": best["variables"],
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("tag", help="what the runs are, written on each line")
    ap.add_argument("runs", nargs="+", type=Path, help="`swing-mjx optimise --out` folders")
    args = ap.parse_args(argv)
    for run in args.runs:
        if not (run / "best.json").is_file():
            ap.error(f"{run}: no best.json (not a finished run folder)")
        print(json.dumps(line(args.tag, run)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
