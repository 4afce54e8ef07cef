"""Re-optimise `make run`'s pipeline (configs/paper.toml: the restarts, the polish, the report) once
per counterfactual row and club, each into its own run directory, one after the other:

    python experiments/2026-12-25_release/run_rows.py --out runs/release            # every row
    python experiments/2026-12-25_release/run_rows.py --out runs/release --rows no_stop,ga

A row is a set of `--set` overrides of the default (ROWS below); each runs with the R shaft (the
default) and with a rigid club (`shaft.flex = "rigid"`), into `OUT/ROW_CLUB/`. A run directory
whose `best.json` exists is done and skipped; an unfinished one resumes from its checkpoint
(`optimise --continue`), so the whole is resumable by rerunning the same command. table.py turns
the run directories into the table.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

CONFIG = "configs/paper.toml"
CLUBS = {"R": [], "rigid": ['shaft.flex="rigid"']}
ROWS = {
    # the default as it is
    "default": [],
    # the paper's onsets (torso 0, shoulder 0.07, arm 0.17, wrist 0.16 s), the durations searched
    "paper_onsets": ["optimiser.onset_fixed=[0.0, 0.07, 0.17, 0.16]"],
    # no radial stop at the wrist: nothing holds the top's cock but the club's own dynamics
    "no_stop": ["passive.wrist_stop_stiffness=0.0", "passive.wrist_stop_damping=0.0"],
    # eq. 3 without an eccentric branch above the isometric torque (1.0 Tm, not 1.5)
    "no_eccentric": ["muscles.eccentric_max=1.0"],
    # the paper's search: the GA at the same budget (64 x 800), then the same polish
    "ga": ['optimiser.strategy="ga"'],
    # eq. 2 in its decay form: the level reached at switch-off decays with tau_deact (muscles.py)
    "decay": ['muscles.deactivation="decay"'],
    # eq. 2 as printed: the deactivation with tau_act in both terms (tau_deact = tau_act = 20 ms)
    "eq2_printed": [f"muscles.{m}.tau_deact=0.02" for m in ("torso", "shoulder", "arm", "wrist")],
    # a driver's top: the lead arm 19.4 deg above horizontal (the default's: 1.0), the reading that
    # had the paper's path signs with the head falling from the top at the screen's budget (the first
    # row of experiments/2026-12-22_driver_address/search_lie58_high_top_text_hinge.csv), its
    # address cocked to a 58 deg lie by that study's confirm.sets_of
    "high_top": [
        "geometry.shoulder_axis_tilt_deg=45.54",
        "geometry.shoulder_axis_azimuth_deg=207.2",
        "geometry.top_arm_elevation_deg=19.43",
        "geometry.top_arm_azimuth_deg=110.8",
        "geometry.wrist_axis_deg=5.929",
        "geometry.address_q_arm_deg=88.36",
        "geometry.address_torso_deg=100.9",
        "geometry.address_wrist_deg=2.575558193182431",
        "geometry.ball_offset=[0.1593, 0.0, 0.0]",
    ],
}


def run_dir(out: Path, row: str, club: str) -> Path:
    return out / f"{row}_{club}"


def run_one(out: Path, row: str, club: str, log) -> None:
    """`optimise` for one row and club; skipped where its best.json exists."""
    d = run_dir(out, row, club)
    if (d / "best.json").exists():
        log(f"{row} {club}: done already ({d})")
        return
    sets = [a for s in ROWS[row] + CLUBS[club] for a in ("--set", s)]
    cmd = [sys.executable, "-m", "swing_mjx", "optimise", CONFIG, "--out", str(d), "--continue", *sets]
    log(f"{row} {club}: {' '.join(cmd[2:])}")
    t0 = time.time()
    with open(out / f"{row}_{club}.log", "a") as fh:
        rc = subprocess.call(cmd, stdout=fh, stderr=subprocess.STDOUT)
    log(f"{row} {club}: rc {rc} after {time.time() - t0:.0f} s")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--out", required=True, type=Path, help="the folder that holds one run directory per row and club"
    )
    ap.add_argument(
        "--rows", default=",".join(ROWS), help=f"comma-separated rows (default: all of {', '.join(ROWS)})"
    )
    ap.add_argument(
        "--clubs", default=",".join(CLUBS), help="comma-separated clubs: R, rigid (default: both)"
    )
    a = ap.parse_args(argv)
    rows, clubs = a.rows.split(","), a.clubs.split(",")
    bad = [r for r in rows if r not in ROWS] + [c for c in clubs if c not in CLUBS]
    if bad:
        ap.error(
            f"unknown row or club: {', '.join(bad)} (rows: {', '.join(ROWS)}; clubs: {', '.join(CLUBS)})"
        )
    a.out.mkdir(parents=True, exist_ok=True)
    log = lambda s: print(f"{time.strftime('%H:%M:%S')} {s}", flush=True)  # noqa: E731
    for row in rows:
        for club in clubs:
            run_one(a.out, row, club, log)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
