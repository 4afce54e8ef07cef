"""Search the geometry the paper's text allows: many readings, each re-optimised, scored on targets.

Usage: python scripts/geometry_search.py [CONFIG] [--readings N] [--pop P] [--gens G] [--seed S]
           [--out runs/readings.csv] [--set key=value ...] [--range key=lo,hi ...] [--choices CSV]

Draws N readings of the open geometry (geometry.py) from the ranges in RANGES (Latin hypercube;
`--range` narrows one, `--choices` reruns the readings of an earlier CSV), builds each (a reading
that cannot be built is listed as such),
runs the paper's speed optimisation on all of them at once (readings.py: one compiled GA over
readings x population), and scores every optimum on the targets (checks.TARGETS). Writes one CSV
row per reading: its choices, each target's measure, the score, and why a reading was unusable.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import os
import sys
import time

import numpy as np

with contextlib.redirect_stdout(sys.stderr):
    from swing_mjx import config
    from swing_mjx.measures import checks
    from swing_mjx.search import problem
    from swing_mjx.studies import readings

# the ranges, the draw and the build of one reading: swing_mjx/studies/readings.py
RANGES, build_one, choices, draw = readings.RANGES, readings.build_one, readings.choices, readings.draw


def build_candidates(cand: list[dict], cfg: config.Config, lie: float, driver: bool):
    """The buildable readings (row, config, model) that share one model structure, and the rest
    with why."""
    base = None
    ok, bad = [], []
    for row in cand:
        built = build_one(row, cfg, lie, driver)
        if isinstance(built, str):
            bad.append((row, built))
            continue
        c, b = built
        base = base or b
        if not readings.same_structure(base, b):
            bad.append((row, "different model structure"))
            continue
        ok.append((row, c, b))
    return ok, bad


def write_rows(path: str, ok: list, bad: list, res: list, variables: list[str]) -> None:
    """One CSV row per reading: its choices, the cock its address took, each target's measure,
    the score and status, and its optimum's variables; sorted by score."""
    names = [t.name for t in checks.TARGETS]
    cols = ["shoulder_axis_pose", *RANGES, "top_arm_azimuth_deg", "address_wrist_deg"]
    cols += names + ["score", "status"] + variables
    rows = []
    for (row, c, _), r in zip(ok, res):
        m = readings.measures(r)
        top = {
            "top_arm_azimuth_deg": c.geometry.top_arm_azimuth_deg,
            "address_wrist_deg": c.geometry.address_wrist_deg,
        }
        rows.append(row | top | m | {"score": readings.score(m), "status": "ok"} | r["variables"])
    for row, why in bad:
        rows.append(row | {"status": why})
    rows.sort(key=lambda r: r.get("score", np.inf))
    os.makedirs(os.path.dirname(path) or ".", exist_ok=True)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, cols, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("config", nargs="?", default="configs/paper.toml")
    ap.add_argument("--readings", type=int, default=32, help="readings to draw (besides --choices)")
    ap.add_argument("--pop", type=int, default=64)
    ap.add_argument("--gens", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="runs/readings.csv")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument(
        "--choices", action="append", default=[], help="a CSV of readings to rerun instead of drawing"
    )
    ap.add_argument("--top", type=int, default=0, help="with --choices: only each file's N best readings")
    ap.add_argument("--range", action="append", default=[], help="narrow a drawn range: key=lo,hi")
    ap.add_argument(
        "--lie", type=float, default=0.0, help="cock each address so the club stands at this lie (deg)"
    )
    ap.add_argument(
        "--driver-address",
        action="store_true",
        help="keep only readings with a driver's address (posture.py), inside the wrist's stops",
    )
    a = ap.parse_args()
    for item in a.range:
        k, v = item.split("=")
        if k not in RANGES:
            ap.error(f"--range: unknown key {k!r} (known: {', '.join(RANGES)})")
        RANGES[k] = tuple(float(x) for x in v.split(","))
    cfg = config.load(a.config, a.set)
    pose = {"shoulder_axis_pose": cfg.geometry.shoulder_axis_pose}
    cand = [r | pose for r in draw(a.readings, a.seed)]
    if a.choices:
        for path in a.choices:
            with open(path) as f:
                ok_rows = sorted(
                    (r for r in csv.DictReader(f) if r["status"] == "ok"), key=lambda r: float(r["score"])
                )
            cand += [
                {k: float(r[k]) for k in RANGES} | {"shoulder_axis_pose": r.get("shoulder_axis_pose", "top")}
                for r in ok_rows[: a.top or None]
            ]
    ok, bad = build_candidates(cand, cfg, a.lie, a.driver_address)
    print(f"{len(ok)} readings built, {len(bad)} unusable", file=sys.stderr)
    if not ok:
        print("geometry_search: no reading could be built (see --out's status column)", file=sys.stderr)
        write_rows(a.out, [], bad, [], [])
        return 1
    prob = problem.make_problem(ok[0][1])
    geo = readings.stack([readings.simulate.GeometryParams.from_built(b) for _, _, b in ok])
    t0 = time.time()
    best_x, _ = readings.optimise_readings(
        prob, geo, a.pop, a.gens, a.seed, log=lambda s: print(s, file=sys.stderr, flush=True)
    )
    print(f"optimised in {time.time() - t0:.0f} s", file=sys.stderr)
    res = readings.results(prob, geo, best_x, [c for _, c, _ in ok], [b for _, _, b in ok])
    write_rows(a.out, ok, bad, res, list(prob.names))
    print(f"wrote {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
