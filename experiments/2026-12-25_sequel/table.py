"""The sequel's points against the thesis, from run_points.py's run directories:

    python experiments/2026-12-25_sequel/table.py runs/sequel_thesis > experiments/2026-12-25_sequel/table.md

One row per golfer and shaft: each seed's report (fitness, clubhead speed, `Gx`, dynamic loft,
face, kick, checks), the two seeds' difference in fitness (marked where it is over 0.1 m/s: the
search did not reach one answer there), then the thesis's comparisons (MacKenzie 2005, Table
3.1.2.1, as ../shared's notes quote it) beside the same quantities here, each from the better
seed of its point. A point or seed not run yet is said to be.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_points  # noqa: E402  (this folder's own: POINTS, the run directories' names)

AGREE = 0.1  # m/s: two seeds within this reached one answer (the thesis's resolution)
ORDER = [("medium", s) for s in ("L", "R", "X")] + [("fast", s) for s in ("L", "R", "X", "rigid")]


def read(out: Path, golfer: str, shaft: str, seed: int) -> dict | None:
    """A finished run's numbers, or None."""
    p = run_points.run_dir(out, golfer, shaft, seed) / "best.json"
    if not p.is_file():
        return None
    b = json.loads(p.read_text())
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
        apart = "-" if a is None or b is None else f"{abs(a['fitness'] - b['fitness']):.2f}"
        if apart != "-" and float(apart) > AGREE:
            apart += " **apart**"
        lines.append(f"| {g} | {s} | {_seed_cell(a)} | {_seed_cell(b)} | {apart} |")
    return lines


def thesis_rows(runs: dict) -> list[str]:
    """The thesis's comparisons beside this model's, each point at its better seed."""
    pick = {(g, s): best_of(runs, g, s) for g, s in ORDER}

    def diff(key: str, a: tuple, b: tuple, fmt: str = "+.2f") -> str:
        x, y = pick[a], pick[b]
        if x is None or y is None or x[key] is None or y[key] is None:
            return "not run yet"
        return format(x[key] - y[key], fmt)

    def spread(golfer: str) -> str:
        vals = [pick[(golfer, s)] for s in ("L", "R", "X")]
        if any(v is None or v["speed"] is None for v in vals):
            return "not run yet"
        sp = [v["speed"] for v in vals]
        return f"{max(sp) - min(sp):.2f} (speed {min(sp):.2f} to {max(sp):.2f})"

    fl, fx = pick[("fast", "L")], pick[("fast", "X")]
    ml, mx = pick[("medium", "L")], pick[("medium", "X")]
    fast = "not run yet" if fl is None or fx is None else f"L {_f(fl['speed'])}, X {_f(fx['speed'])}"
    loft = (
        "not run yet"
        if ml is None or mx is None
        else f"X {_f(mx['loft'], '.2f')}, L {_f(ml['loft'], '.2f')} (the static loft 10.5 "
        f"{_f(mx['loft_change'], '+.2f')} and {_f(ml['loft_change'], '+.2f')})"
    )
    return [
        "| comparison | thesis | this model (each point's better seed) |",
        "|---|---|---|",
        f"| fast golfer's clubhead speed, flexible (L) and stiff (X) shafts (m/s) | 52.94 and 52.94 | {fast} |",
        f"| fast golfer, rigid club less the regular shaft, clubhead speed (m/s) | -1.87 | {diff('speed', ('fast', 'rigid'), ('fast', 'R'))} |",
        f"| fast golfer, the flexible shafts' spread in clubhead speed (m/s) | within 0.1 | {spread('fast')} |",
        f"| medium golfer, the flexible shafts' spread in clubhead speed (m/s) | within 0.1 | {spread('medium')} |",
        f"| medium golfer's dynamic loft, stiff and flexible (deg) | 4.82 and 5.47 | {loft} |",
        f"| fast golfer's kick at impact, L (m/s) | 10.51 | {'not run yet' if fl is None else _f(fl['kick'], '.1f')} |",
    ]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", type=Path, help="run_points.py's --out folder")
    a = ap.parse_args(argv)
    if not a.out.is_dir():
        ap.error(f"no folder '{a.out}'")
    runs = {(g, s, seed): read(a.out, g, s, seed) for g, s in ORDER for seed in (0, 1)}
    print("\n".join(point_rows(runs) + [""] + thesis_rows(runs)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
