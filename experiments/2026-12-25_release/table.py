"""The counterfactual table from run_rows.py's run directories: one line per row, the R shaft's
swing beside the rigid club's.

    python experiments/2026-12-25_release/table.py runs/release --md experiments/2026-12-25_release/table.md \
        --csv experiments/2026-12-25_release/table.csv

Each column is read from the run's best.json (its report: the swing re-simulated at the report's
step); the kick (the lead/lag deflection's rate at impact) from its trajectory.npz where the report
predates `kick_mps`. A row or club not run yet is left out and named.
"""

from __future__ import annotations

import argparse
import csv
import json
from pathlib import Path

import numpy as np
from run_rows import CLUBS, ROWS, run_dir

from swing_mjx.measures import contributions
from swing_mjx.names import JOINTS

COLUMNS = (
    "row",
    "club",
    "report_fitness",
    "gx",
    "gy",
    "gz",
    "speed",
    "rigid_gap_gx",
    "lag_max_cm",
    "lag_before_impact_ms",
    "lead_at_impact_cm",
    "kick_mps",
    "shoulder_peak_nm",
    "shoulder_speed_at_peak_radps",
    "onsets_s",
    "durations_s",
    "checks",
    "penalties_mps",
    "wrist_gy",
    "shaft_gx",
)


def _kick(d: Path, rep: dict) -> float | None:
    if "kick_mps" in rep:
        return rep["kick_mps"]
    z = np.load(d / "trajectory.npz")
    cols = [str(c) for c in z["columns"]]
    if not rep["impact"]:
        return None
    from swing_mjx.physics.simulate import COL

    rows = np.zeros((len(z["samples"]), max(COL.values()) + 1))
    for i, c in enumerate(cols):
        if c in COL:
            rows[:, COL[c]] = z["samples"][:, i]
    return contributions.kick(rows, rep["impact_time_s"])


def line(row: str, club: str, d: Path) -> dict:
    best = json.loads((d / "best.json").read_text())
    rep = best["report"]
    v = rep["clubhead_velocity_mps"] or [None] * 3
    ch = rep["checks"]
    var = best["variables"]
    split = rep.get("velocity_contribution_mps") or {}
    return {
        "row": row,
        "club": club,
        "report_fitness": rep["fitness"],
        "gx": v[0],
        "gy": v[1],
        "gz": v[2],
        "speed": rep["clubhead_speed_mps"],
        "rigid_gap_gx": None,
        "lag_max_cm": rep["shaft_deflection_cm"]["lead_lag_min"],
        "lag_before_impact_ms": ch["lag_max_before_impact_ms"]["value"],
        "lead_at_impact_cm": rep["shaft_deflection_cm"]["lead_at_impact"],
        "kick_mps": _kick(d, rep),
        "shoulder_peak_nm": rep["peak_torque_nm"]["shoulder"],
        "shoulder_speed_at_peak_radps": rep["peak_torque_joint_speed_radps"]["shoulder"],
        "onsets_s": [round(var.get(f"onset_{j}", float("nan")), 3) for j in JOINTS],
        "durations_s": [round(var.get(f"duration_{j}", float("nan")), 3) for j in JOINTS],
        "checks": rep["checks_passed"],
        "penalties_mps": sum(rep["penalties"].values()),
        "wrist_gy": split.get("wrist", [None] * 3)[1],
        "shaft_gx": split.get("shaft", [None] * 3)[0],
    }


def collect(out: Path) -> tuple[list[dict], list[str]]:
    lines, missing = [], []
    for row in ROWS:
        for club in CLUBS:
            d = run_dir(out, row, club)
            if (d / "best.json").exists():
                lines.append(line(row, club, d))
            else:
                missing.append(f"{row} {club}")
    by = {(r["row"], r["club"]): r for r in lines}
    for r in lines:
        flex = by.get((r["row"], "R"))
        if r["club"] == "rigid" and flex and r["gx"] is not None and flex["gx"] is not None:
            r["rigid_gap_gx"] = flex["gx"] - r["gx"]
    return lines, missing


def _fmt(x) -> str:
    if x is None:
        return "-"
    if isinstance(x, float):
        return f"{x:.2f}"
    if isinstance(x, list):
        return ", ".join(f"{v:.3f}" for v in x)
    return str(x)


def markdown(lines: list[dict]) -> str:
    head = "| " + " | ".join(COLUMNS) + " |"
    rule = "|" + "---|" * len(COLUMNS)
    body = ["| " + " | ".join(_fmt(r[c]) for c in COLUMNS) + " |" for r in lines]
    return "\n".join([head, rule, *body]) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path, help="run_rows.py's --out folder")
    ap.add_argument("--md", type=Path, help="write the table as Markdown here")
    ap.add_argument("--csv", type=Path, help="write the table as CSV here")
    a = ap.parse_args(argv)
    lines, missing = collect(a.out)
    text = markdown(lines)
    print(text + (f"not run yet: {', '.join(missing)}" if missing else ""))
    if a.md:
        a.md.write_text(text)
    if a.csv:
        with a.csv.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(COLUMNS)
            for r in lines:
                w.writerow([_fmt(r[c]) if isinstance(r[c], list) else r[c] for c in COLUMNS])
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
