"""Re-optimise the readings that hold the wrist (experiments/2026-12-17_open_elements/wrist_hold.py's CSV) with the paper's
onsets held (experiments/2026-12-17_open_elements/README.md, "Which readings hold the wrist under the paper's onsets").

Takes the rows of a wrist_hold.py CSV whose wrist stayed at or above `--min-wrist` deg up to 0.16 s
and whose head crossed the ball's plane, nearest the ball first (with `--any`, crossed or not, the
best-held wrist first); builds the first `--top` of them that build (readings.build_reading), with
`--human` only those whose address puts the hub where a driver address does (`model.HUB_HEIGHT_M`),
and runs the paper's speed optimisation on all of them at once (readings.optimise_readings: one
compiled GA over readings x population) with the config's `optimiser.onset_fixed` (pass
`--set 'optimiser.onset_fixed=[0.0,0.07,0.17,0.16]'`), then writes each reading's optimum with every
measure of checks.TARGETS and its score.

Usage: python experiments/2026-12-17_open_elements/wrist_hold_search.py wrist_hold.csv [--min-wrist 50] [--top 64] [--pop 64]
       [--gens 30] [--seed 0] [--set KEY=VALUE ...] [--only KEY=V1,V2 ...]
       [--at-least KEY=V ...] [--any] [--human] [--out wrist_hold_search.csv]
"""

import argparse
import contextlib
import csv
import sys
import time
from pathlib import Path

import numpy as np

with contextlib.redirect_stdout(sys.stderr):
    from swing_mjx import config, runtime
    from swing_mjx.physics import geometry, model
    from swing_mjx.search import problem
    from swing_mjx.studies import readings


def candidates(path: str, min_wrist: float, only: list[str], at_least: list[str], any_: bool) -> list[dict]:
    """The rows to search: built, wrist held, the filters met; nearest the ball first, or with
    `any_` (crossed or not) the best-held wrist first."""
    with open(path) as f:
        rows = [r for r in csv.DictReader(f) if r["status"] == "crossed" or (any_ and r["wrist_min_deg"])]
    rows = [r for r in rows if float(r["wrist_min_deg"]) >= min_wrist]
    for o in only:
        key, vals = o.split("=", 1)
        rows = [r for r in rows if r.get(key) in vals.split(",")]
    for o in at_least:
        key, val = o.split("=", 1)
        rows = [r for r in rows if float(r[key]) >= float(val)]
    rows.sort(key=(lambda r: -float(r["wrist_min_deg"])) if any_ else (lambda r: float(r["miss_cm"])))
    keys = [k for k in rows[0] if k.startswith("geometry.")] if rows else []
    return [{k.split(".", 1)[1]: float(r[k]) for k in keys} | {"_row": r} for r in rows]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--min-wrist", type=float, default=50.0)
    ap.add_argument("--top", type=int, default=64)
    ap.add_argument("--pop", type=int, default=64)
    ap.add_argument("--gens", type=int, default=30)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--only", action="append", default=[], help="KEY=V1,V2: only the rows with these values")
    ap.add_argument("--at-least", action="append", default=[], help="KEY=V: only the rows with KEY >= V")
    ap.add_argument(
        "--human",
        action="store_true",
        help="only the readings whose address has the hub where a driver address puts it (model.HUB_HEIGHT_M)",
    )
    ap.add_argument(
        "--any", action="store_true", help="crossed the ball's plane or not, best-held wrist first"
    )
    ap.add_argument("--out", default="wrist_hold_search.csv")
    a = ap.parse_args()
    runtime.host_devices()
    cfg = config.load("configs/paper.toml", overrides=a.set)
    ok = []
    for ch in candidates(a.csv, a.min_wrist, a.only, a.at_least, a.any):
        if len(ok) == a.top:
            break
        row = ch.pop("_row")
        try:
            c, b = readings.build_reading(cfg, ch)
        except (config.ConfigError, geometry.GeometryError) as e:
            print(f"skipped {ch}: {e}", file=sys.stderr)
            continue
        if a.human and not model.driver_address(b.geom.hub[2]):
            continue
        if ok and not readings.same_structure(ok[0][2], b):
            continue
        ok.append((row, c, b))
    if not ok:
        print(f"no reading of {a.csv} that holds the wrist at {a.min_wrist} deg meets the filters and builds")
        return 2
    print(f"{len(ok)} readings", file=sys.stderr)
    prob = problem.make_problem(ok[0][1])
    geo = readings.stack([readings.simulate.GeometryParams.from_built(b) for _, _, b in ok])
    t0 = time.time()
    best_x, _ = readings.optimise_readings(
        prob, geo, a.pop, a.gens, a.seed, log=lambda s: print(s, file=sys.stderr)
    )
    print(f"optimised in {time.time() - t0:.0f} s", file=sys.stderr)
    res = readings.results(prob, geo, best_x, [c for _, c, _ in ok], [b for _, _, b in ok])
    out = []
    for (row, _, _), r in zip(ok, res, strict=True):
        m = readings.measures(r)
        keep = {k: row[k] for k in row if k.startswith("geometry.") or k == "wrist_min_deg"}
        rep = r["report"]
        miss = 100 * rep.get("miss_distance_m", 0.0)
        head = {
            "fitness": r["fitness"],
            "status": rep["status"],
            "miss_cm": miss,
            "checks": rep.get("checks_passed"),
        }
        out.append(keep | head | m | {"score": readings.score(m)} | r["variables"])
    out.sort(key=lambda r: -r["fitness"])
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, list(out[0]))
        w.writeheader()
        for r in out:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float | np.floating) else v) for k, v in r.items()})
    print(f"wrote {a.out}; best fitness {out[0]['fitness']:.2f} ({out[0]['status']})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
