"""The sequel's table (experiments/2026-12-17_sequel/README.md) from a finished `swing-mjx sweep configs/sequel.toml` run.

    .venv/bin/python experiments/2026-12-17_sequel/sequel_table.py runs/sequel > experiments/2026-12-17_sequel/table.md

Per golfer and shaft: Gx, the dynamic loft, the face angle at impact (the sequel's "dynamic close",
closed negative), the shaft's own term in Gx (contributions.py), the deflections at impact and the
checks passed. Per golfer: the spread of Gx over the flexible shafts, the rigid club against R, and
the spread of loft and face.
"""

from __future__ import annotations

import argparse
import csv
from pathlib import Path

GOLFERS = {"0.8": "slow", "1.0": "medium", "1": "medium", "1.2": "fast"}


def _f(r: dict, k: str) -> float:
    v = r.get(k, "")
    return float(v) if v not in ("", None) else float("nan")


def main(run_dir: str) -> None:
    rows = list(csv.DictReader(open(Path(run_dir) / "sweep.csv")))
    print(
        "| golfer | shaft | status | Gx (m/s) | fitness (m/s) | lie penalty (m/s) | dynamic loft (deg) "
        "| face (deg, closed -) | shaft's term in Gx (m/s) | toe at impact (cm) | lead at impact (cm) | checks |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {GOLFERS.get(r['timing.tm_scale'], r['timing.tm_scale'])} | {r['shaft.flex']} | {r['status']} "
            f"| {_f(r, 'clubhead_velocity_mps.x'):.2f} | {_f(r, 'fitness'):.2f} | {_f(r, 'penalties.lie'):.2f} "
            f"| {_f(r, 'dynamic_loft_deg'):.1f} | {_f(r, 'face_angle_deg'):.1f} "
            f"| {_f(r, 'velocity_contribution_mps.shaft.x'):.2f} | {_f(r, 'shaft_deflection_cm.toe_at_impact'):.1f} "
            f"| {_f(r, 'shaft_deflection_cm.lead_at_impact'):.1f} | {r.get('checks_passed', '')} |"
        )
    print()
    print(
        "| golfer | Gx over L-X: min-max (spread) | rigid - R, Gx (m/s) | fitness over L-X | rigid - R, fitness "
        "| loft over L-X (deg) | face over L-X (deg) |"
    )
    print("|---|---|---|---|---|---|---|")
    for g in dict.fromkeys(r["timing.tm_scale"] for r in rows):
        sel = [r for r in rows if r["timing.tm_scale"] == g]
        flex = [r for r in sel if r["shaft.flex"] != "rigid"]
        gx = [_f(r, "clubhead_velocity_mps.x") for r in flex]
        lo = [_f(r, "dynamic_loft_deg") for r in flex]
        fa = [_f(r, "face_angle_deg") for r in flex]
        rig = next(
            (_f(r, "clubhead_velocity_mps.x") for r in sel if r["shaft.flex"] == "rigid"), float("nan")
        )
        reg = next((_f(r, "clubhead_velocity_mps.x") for r in sel if r["shaft.flex"] == "R"), float("nan"))
        fit = [_f(r, "fitness") for r in flex]
        rig_f = next((_f(r, "fitness") for r in sel if r["shaft.flex"] == "rigid"), float("nan"))
        reg_f = next((_f(r, "fitness") for r in sel if r["shaft.flex"] == "R"), float("nan"))
        print(
            f"| {GOLFERS.get(g, g)} | {min(gx):.2f}-{max(gx):.2f} ({max(gx) - min(gx):.2f}) | {rig - reg:+.2f} "
            f"| {min(fit):.2f}-{max(fit):.2f} ({max(fit) - min(fit):.2f}) | {rig_f - reg_f:+.2f} "
            f"| {min(lo):.1f} to {max(lo):.1f} | {min(fa):.1f} to {max(fa):.1f} |"
        )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run_dir", nargs="?", default="runs/sequel", help="a finished sequel sweep")
    main(parser.parse_args().run_dir)
