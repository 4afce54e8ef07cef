"""Re-optimise `make run`'s pipeline (configs/paper.toml: the restarts, the polish, the report) at
the sequel's points, from two seeds, one run directory each:

    python experiments/2026-12-25_sequel/run_points.py --out runs/sequel_thesis          # the thesis's points
    python experiments/2026-12-25_sequel/run_points.py --out runs/sequel_thesis --points all
    python experiments/2026-12-25_sequel/run_points.py --out runs/sequel_thesis --seeds 0

A point is a golfer (configs/sequel.toml's: a Tm scale with a rate of torque development) and a
shaft; each runs into `OUT/GOLFER_SHAFT_sSEED/` with `--set optimiser.seed=SEED`. THESIS is the
points the thesis gives numbers for, in the order the runs go: the fast golfer's flexible, stiff and
rigid clubs and its regular shaft first (the thesis's 52.94 m/s and -1.87 m/s), then the medium
golfer's flexible and extra stiff shafts and its regular one (the default problem), then the
medium and fast golfers' stiff (S) shafts: the sequel's shafts are "flexible, regular, stiff, and
completely rigid", here L, R, S and rigid (X was first run as the stiff one).
`--points all` adds the rest of the sequel's 15 (configs/sequel.toml's three golfers by five
shafts) after them, the medium golfer's first and the slow golfer's last. A run directory whose
`best.json` exists is done and skipped; an unfinished one resumes from its checkpoint (`optimise
--continue`), so the whole is resumed by rerunning the same command. table.py turns the run
directories into the table.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

CONFIG = "configs/paper.toml"
# configs/sequel.toml's golfers (its `sweep.points`) and shafts (its `sweep.grid`)
GOLFERS = {
    "slow": ["timing.tm_scale=0.8", "muscles.tau_act_scale=1.25"],
    "medium": ["timing.tm_scale=1.0", "muscles.tau_act_scale=1.0"],
    "fast": ["timing.tm_scale=1.2", "muscles.tau_act_scale=0.8"],
}
SHAFTS = ("L", "R", "S", "X", "rigid")
THESIS = (
    ("fast", "L"),
    ("fast", "X"),
    ("fast", "rigid"),
    ("fast", "R"),
    ("medium", "L"),
    ("medium", "X"),
    ("medium", "R"),  # the default problem: its seed 0 is make run's own
    ("medium", "S"),  # the sequel's "stiff" shaft (X, extra stiff, was run first for it)
    ("fast", "S"),
)
# then the rest of the sequel's 15: the paper's golfer first, the slow golfer last
POINTS = THESIS + tuple((g, s) for g in ("medium", "fast", "slow") for s in SHAFTS if (g, s) not in THESIS)


def run_dir(out: Path, golfer: str, shaft: str, seed: int) -> Path:
    return out / f"{golfer}_{shaft}_s{seed}"


def command(out: Path, golfer: str, shaft: str, seed: int) -> list[str]:
    """`optimise`'s command line for one point and seed, continued where it stopped."""
    sets = [*GOLFERS[golfer], f'shaft.flex="{shaft}"', f"optimiser.seed={seed}"]
    d = run_dir(out, golfer, shaft, seed)
    return ["optimise", CONFIG, "--out", str(d), "--continue", *[a for s in sets for a in ("--set", s)]]


def run_one(out: Path, golfer: str, shaft: str, seed: int, log) -> int:
    """One point's run; skipped where its best.json exists."""
    d = run_dir(out, golfer, shaft, seed)
    if (d / "best.json").exists():
        log(f"{d.name}: done already")
        return 0
    cmd = command(out, golfer, shaft, seed)
    log(f"{d.name}: swing-mjx {' '.join(cmd)}")
    t0 = time.time()
    with open(out / f"{d.name}.log", "a") as fh:
        rc = subprocess.call([sys.executable, "-m", "swing_mjx", *cmd], stdout=fh, stderr=subprocess.STDOUT)
    log(f"{d.name}: rc {rc} after {time.time() - t0:.0f} s")
    return rc


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument(
        "--out", required=True, type=Path, help="the folder that holds one run directory per point and seed"
    )
    ap.add_argument("--seeds", default="0,1", help="comma-separated seeds (default: 0,1)")
    ap.add_argument(
        "--points",
        default=",".join(f"{g}_{s}" for g, s in THESIS),
        help="comma-separated GOLFER_SHAFT, or `all` for the sequel's 15 (default: the thesis's points)",
    )
    a = ap.parse_args(argv)
    try:
        seeds = [int(s) for s in a.seeds.split(",")]
        pts = list(POINTS) if a.points == "all" else [tuple(p.split("_")) for p in a.points.split(",")]
    except ValueError:
        ap.error(f"--seeds: comma-separated integers, not {a.seeds!r}")
    bad = [p for p in pts if len(p) != 2 or p[0] not in GOLFERS or p[1] not in SHAFTS]
    if bad:
        ap.error(
            f"unknown point {'_'.join(bad[0])!r}: GOLFER_SHAFT of {', '.join(GOLFERS)} and {', '.join(SHAFTS)}"
        )
    a.out.mkdir(parents=True, exist_ok=True)
    log = lambda s: print(f"{time.strftime('%H:%M:%S')} {s}", flush=True)  # noqa: E731
    rcs = [run_one(a.out, g, s, seed, log) for g, s in pts for seed in seeds]  # a point's seeds together
    return max(rcs, default=0)


if __name__ == "__main__":
    raise SystemExit(main())
