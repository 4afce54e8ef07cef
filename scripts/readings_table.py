"""Markdown table of geometry readings (the CSVs of scripts/geometry_search.py), best first.

Usage: python scripts/readings_table.py CSV [CSV ...] [--top N] > experiments/2026-12-13_readings/table.md

One row per usable reading: its choices, every target's measure (a measure that misses its target
is in bold) and the score (the sum of shortfalls, each in its target's scale; 0 = every target met);
then how many readings could not be built, and why.
"""

from __future__ import annotations

import argparse
import collections
import contextlib
import csv
import math
import sys
from pathlib import Path

with contextlib.redirect_stdout(sys.stderr):
    from swing_mjx.measures import checks

CHOICES = (
    ("shoulder_axis_tilt_deg", "Sz tilt"),
    ("shoulder_axis_azimuth_deg", "Sz az"),
    ("top_arm_elevation_deg", "arm elev"),
    ("top_arm_azimuth_deg", "arm az"),
    ("arm_cone_deg", "cone"),
    ("wrist_axis_deg", "wrist"),
    ("address_q_arm_deg", "Q_Arm addr"),
    ("address_torso_deg", "torso addr"),
    ("ball_offset_x", "ball dx"),
)
SHORT = {"hub_height_m": "hub"}  # other columns: the check's name (swing_mjx/measures/checks.py)


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("csv", nargs="+")
    ap.add_argument("--top", type=int, default=30)
    a = ap.parse_args()
    rows = [r | {"round": Path(path).stem} for path in a.csv for r in csv.DictReader(open(path))]
    ok = sorted((r for r in rows if r["status"] == "ok"), key=lambda r: float(r["score"]))
    bad = collections.Counter(r["status"] for r in rows if r["status"] != "ok")
    heads = (
        ["round"] + [h for _, h in CHOICES] + [SHORT.get(t.name, t.name) for t in checks.TARGETS] + ["score"]
    )
    print("| " + " | ".join(heads) + " |")
    print("|" + "---|" * len(heads))
    for r in ok[: a.top]:
        cells = [r["round"]]
        cells += [f"{float(r[k]):.0f}" if k != "ball_offset_x" else f"{float(r[k]):.2f}" for k, _ in CHOICES]
        for t in checks.TARGETS:
            v = float(r.get(t.name) or "nan")  # rounds before the checks lack them
            txt = (
                "-"
                if not math.isfinite(v)
                else f"{v:.3f}"
                if abs(v) < 0.1
                else f"{v:.2f}"
                if abs(v) < 2
                else f"{v:.1f}"
            )
            cells.append(txt if t.passes(v) else f"**{txt}**")
        cells.append(f"{float(r['score']):.1f}")
        print("| " + " | ".join(cells) + " |")
    print(
        f"\n{len(ok)} readings built and re-optimised ({min(a.top, len(ok))} best shown); {sum(bad.values())} could not be built:"
    )
    for why, n in bad.most_common():
        print(f"- {n}: {why}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
