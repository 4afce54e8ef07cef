"""The sequel's table against the thesis, from run_points.py's run directories (and, with
`--sweep`, the whole sequel's sweep by `make results`):

    python experiments/2026-12-25_sequel/table.py runs/sequel_thesis --sweep runs/results/sequel > docs/sequel_table.md

First where the runs come from (their dates, commits and CPU, from each run's provenance.json). Then
one row per golfer and shaft that has a run: each seed's report (fitness, clubhead speed, `Gx`,
dynamic loft, face, kick, checks) and the two seeds' difference in fitness (marked where it is over
0.1 m/s: the search did not reach one answer there); the points not run yet are named below it.
Then the thesis's comparisons (MacKenzie 2005, Table 3.1.2.1, as ../shared's notes quote it) beside
the same quantities here, each from the better seed of its point. With `--sweep DIR`, the sweep's
15 points (one seed, the sweep's own search) as a golfer-by-shaft grid.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from swing_mjx import rundir

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_points  # noqa: E402  (this folder's own: POINTS, the run directories' names)

AGREE = 0.1  # m/s: two seeds within this reached one answer (the thesis's resolution)
ORDER = [(g, s) for g in run_points.GOLFERS for s in run_points.SHAFTS]


def read(out: Path, golfer: str, shaft: str, seed: int) -> dict | None:
    """A finished run's numbers, or None."""
    p = run_points.run_dir(out, golfer, shaft, seed) / rundir.BEST
    if not p.is_file():
        return None
    b = rundir.read_result(p)
    r = b["report"]
    hit = bool(r.get("impact"))
    return {
        "fitness": float(r.get("fitness", b["fitness"])),
        "speed": r["clubhead_speed_mps"] if hit else None,
        "gx": r["clubhead_velocity_mps"][0] if hit else None,
        "loft": r.get("dynamic_loft_deg"),
        "loft_change": r.get("loft_change_deg"),
        "face": r.get("face_angle_deg"),
        "kick": r.get("kick_mps"),
        "checks": r.get("checks_passed", "-"),
        "status": r["status"],
    }


def _f(x: float | None, fmt: str = ".2f") -> str:
    return "-" if x is None else format(x, fmt)


def _seed_cell(r: dict | None) -> str:
    if r is None:
        return "not run yet"
    return (
        f"{r['fitness']:.2f} ({r['status']}); speed {_f(r['speed'])}, Gx {_f(r['gx'])}; "
        f"loft {_f(r['loft'], '.1f')} ({_f(r['loft_change'], '+.1f')}), "
        f"face {_f(r['face'], '+.1f')} deg; kick {_f(r['kick'], '.1f')}; {r['checks']}"
    )


def best_of(runs: dict, golfer: str, shaft: str) -> dict | None:
    got = [r for r in (runs.get((golfer, shaft, s)) for s in (0, 1)) if r is not None]
    return max(got, key=lambda r: r["fitness"]) if got else None


def point_rows(runs: dict) -> list[str]:
    lines = [
        "| golfer | shaft | seed 0: fitness (status); speed, Gx (m/s); dynamic loft (its change), face (deg); kick (m/s); checks | seed 1 | seeds apart (m/s) |",
        "|---|---|---|---|---|",
    ]
    for g, s in ORDER:
        a, b = runs.get((g, s, 0)), runs.get((g, s, 1))
        if a is None and b is None:
            continue
        apart = "-" if a is None or b is None else f"{abs(a['fitness'] - b['fitness']):.2f}"
        if apart != "-" and float(apart) > AGREE:
            apart += " **apart**"
        lines.append(f"| {g} | {s} | {_seed_cell(a)} | {_seed_cell(b)} | {apart} |")
    return lines


def _pair(pick: dict, golfer: str, key: str, fmt: str) -> str:
    """The flexible (L) and stiff (S) shafts' `key`, with the extra stiff (X) beside them."""
    cells = []
    for shaft in ("L", "S", "X"):
        r = pick[(golfer, shaft)]
        cells.append(f"{shaft} {'not run yet' if r is None else _f(r[key], fmt)}")
    return ", ".join(cells)


def _spread(pick: dict, golfer: str) -> str:
    """The clubhead speed's spread over the flexible shafts that have run (L, R, S, X)."""
    runs = {s: pick[(golfer, s)] for s in ("L", "R", "S", "X")}
    speeds = {s: r["speed"] for s, r in runs.items() if r is not None and r["speed"] is not None}
    if len(speeds) < 2:
        return "not run yet"
    lo, hi = min(speeds.values()), max(speeds.values())
    return f"{hi - lo:.2f} over {', '.join(speeds)} (speed {lo:.2f} to {hi:.2f})"


def thesis_rows(runs: dict) -> list[str]:
    """The thesis's comparisons beside this model's, each point at its better seed. The sequel's
    shafts are "flexible, regular, stiff, and completely rigid": here L, R, S and rigid; the X
    shaft (extra stiff) is shown beside the stiff one."""
    pick = {(g, s): best_of(runs, g, s) for g, s in ORDER}
    fr, fg = pick[("fast", "R")], pick[("fast", "rigid")]
    rigid = (
        "not run yet"
        if fr is None or fg is None or fr["speed"] is None or fg["speed"] is None
        else f"{fg['speed'] - fr['speed']:+.2f}"
    )
    return [
        "| comparison | thesis | this model (each point's better seed) |",
        "|---|---|---|",
        f"| fast golfer's clubhead speed, flexible (L) and stiff (S) shafts (m/s) | 52.94 and 52.94 | {_pair(pick, 'fast', 'speed', '.2f')} |",
        f"| fast golfer, rigid club less the regular shaft, clubhead speed (m/s) | -1.87 | {rigid} |",
        f"| fast golfer, the flexible shafts' spread in clubhead speed (m/s) | within 0.1 | {_spread(pick, 'fast')} |",
        f"| medium golfer, the flexible shafts' spread in clubhead speed (m/s) | within 0.1 | {_spread(pick, 'medium')} |",
        f"| slow golfer, the flexible shafts' spread in clubhead speed (m/s) | within 0.1 | {_spread(pick, 'slow')} |",
        f"| medium golfer's dynamic loft, flexible (L) and stiff (S) (deg; the static loft 10.5) | 5.47 and 4.82 | {_pair(pick, 'medium', 'loft', '.2f')} |",
        f"| fast golfer's kick at impact, flexible (L) and stiff (S) (m/s) | 10.51 and 9.55 | {_pair(pick, 'fast', 'kick', '.1f')} |",
    ]


def provenance(dirs: list[Path]) -> str:
    """Where the runs come from: their dates, commits and CPU, from their provenance.json."""
    seen = []
    for d in dirs:
        p = d / rundir.PROVENANCE
        if p.is_file():
            seen.append(json.loads(p.read_text())["runs"][-1])
    if not seen:
        return "no finished run yet"
    days = sorted(r["date"][:10] for r in seen)
    commits = sorted({r["git_commit"][:7] for r in seen})
    cpus = sorted({r.get("cpu", {}).get("model", "?") for r in seen})
    span = days[0] if days[0] == days[-1] else f"{days[0]} to {days[-1]}"
    runs = f"{len(seen)} run" + ("s" if len(seen) > 1 else "")
    return f"{runs} of {span}, commit {', '.join(commits)}, CPU {', '.join(cpus)}"


def sweep_rows(sweep: Path) -> list[str]:
    """The sweep's points as a golfer-by-shaft grid: fitness (clubhead speed) and status."""
    from swing_mjx.studies.sweeps import table as sweep_table  # the package's reader of sweep.csv

    rows = sweep_table.read_csv(sweep / rundir.SWEEP)
    scale = {float(v[0].split("=")[1]): g for g, v in run_points.GOLFERS.items()}
    cell = {}
    for r in rows:
        hit = r.get("impact") is True and r.get("clubhead_speed_mps") is not None
        speed = f"{r['clubhead_speed_mps']:.2f}" if hit else "-"
        g = scale.get(float(r["timing.tm_scale"]), r["timing.tm_scale"])
        cell[(g, r["shaft.flex"])] = f"{r['fitness']:.2f} ({speed}, {r['status']})"
    head = "| golfer | " + " | ".join(run_points.SHAFTS) + " |"
    lines = [head, "|---" * (len(run_points.SHAFTS) + 1) + "|"]
    for g in run_points.GOLFERS:
        lines.append(f"| {g} | " + " | ".join(cell.get((g, s), "-") for s in run_points.SHAFTS) + " |")
    return lines


def page(out: Path, runs: dict, sweep: Path | None) -> list[str]:
    dirs = [run_points.run_dir(out, g, s, seed) for g, s, seed in runs if runs[(g, s, seed)]]
    missing = [f"{g} {s}" for g, s in ORDER if runs[(g, s, 0)] is None and runs[(g, s, 1)] is None]
    lines = [
        "# The sequel on today's default, against the thesis",
        "",
        "Written by experiments/2026-12-25_sequel/table.py (its README says how it was asked and what",
        "it found). Each point re-optimised by `make run`'s pipeline from seeds 0 and 1:",
        f"{provenance(dirs)}.",
        "",
        *point_rows(runs),
        "",
        f"Not run yet: {', '.join(missing) or 'none'}.",
        "",
        *thesis_rows(runs),
    ]
    if sweep is not None:
        lines += [
            "",
            "## The whole sequel at the sweep's budget, one seed",
            "",
            "`swing-mjx sweep configs/sequel.toml` (`make results`' sequel study: plain CMA-ES at",
            f"64 x 300 from seed 0): {provenance([sweep])}. Each cell: fitness (clubhead speed, m/s; status).",
            "",
            *sweep_rows(sweep),
        ]
    return lines


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path, help="run_points.py's --out folder")
    ap.add_argument("--sweep", type=Path, help="a finished `sweep configs/sequel.toml` directory")
    a = ap.parse_args(argv)
    if not a.out.is_dir():
        ap.error(f"no folder '{a.out}'")
    if a.sweep is not None and not (a.sweep / rundir.SWEEP).is_file():
        ap.error(f"no finished sweep in '{a.sweep}' (its sweep.csv)")
    runs = {(g, s, seed): read(a.out, g, s, seed) for g, s in ORDER for seed in (0, 1)}
    print("\n".join(page(a.out, runs, a.sweep)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
