"""The elements the paper leaves open, tested one at a time.

Usage: python experiments/2026-12-17_open_elements/open_elements.py [CONFIG] --out DIR [--base NAME] [--pop P] [--gens G]
           [--seed S] [--only VARIANT ...] [--csv runs/open_elements_BASE.csv]

For a base reading of the geometry (`BASES`: the default, or the text's hinge on round 7's best
reading, experiments/2026-12-13_readings/README.md), runs `swing-mjx optimise` once per variant (`VARIANTS`: the base, then
each open element changed alone), each in its own run directory under DIR (an existing one is read,
not rerun, so a killed table resumes). Scores each optimum as the geometry search does
(readings.score over the paper's checks) and writes one CSV row per variant: the keys it set, Gx,
Gy, Gz, the checks passed, the deflections, the penalties and the score.
"""

from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
import time
from pathlib import Path

from swing_mjx.studies import readings

ROUND7_BEST = [  # experiments/2026-12-13_readings/round7_hinge0.csv, its best-scoring reading (57.2)
    "geometry.wrist_axis_pose='address'",
    "geometry.wrist_axis_deg=0.0",
    "geometry.shoulder_axis_tilt_deg=59.94",
    "geometry.shoulder_axis_azimuth_deg=223.2",
    "geometry.top_arm_elevation_deg=41.58",
    "geometry.top_arm_azimuth_deg=123.0",
    "geometry.address_q_arm_deg=77.78",
    "geometry.address_torso_deg=104.4",
    "geometry.ball_offset=[0.06207,0.0,0.0]",
]
# Both bases hold the model's own 30 cm clamp behind the cpm: the default when these tables were made
# (2026-12-17), which chose the fitter's 13 cm from them (experiments/2026-12-17_open_elements/README.md)
OLD_CLAMP = ["shaft.clamp_length=0.30"]
BASES = {"default": OLD_CLAMP, "text_hinge": OLD_CLAMP + ROUND7_BEST}

# One open element changed at a time (experiments/2026-12-17_open_elements/README.md says which sentence leaves each open).
VARIANTS = {
    "base": [],
    "eccentric_none": ["muscles.eccentric_max=1.0"],
    "eccentric_printed_1.5": ["muscles.eccentric_form='printed'", "muscles.eccentric_max=1.5"],
    "eccentric_printed_10": ["muscles.eccentric_form='printed'", "muscles.eccentric_max=10.0"],
    "clamp_13cm": ["shaft.clamp_length=0.13"],
    "damping_0.01": ["shaft.damping_ratio=0.01"],
    "damping_0.10": ["shaft.damping_ratio=0.10"],
    "ranges_none": ["penalty.range_per_deg=0.0"],
    "address_wrist_15": ["geometry.address_wrist_deg=15.0"],
    "address_wrist_30": ["geometry.address_wrist_deg=30.0"],
    # not an open element: the test of a reading, the paper's onsets held
    "onsets_paper": ["optimiser.onset_fixed=[0.0,0.07,0.17,0.16]"],
}

CHECK_COLUMNS = (
    "wrist_share",
    "toe_max_cm",
    "toe_at_impact_cm",
    "lag_max_cm",
    "lag_max_before_impact_ms",
    "lead_at_impact_cm",
    "club_roll_deg",
    "onset_sequence_s",
)


def run_variant(cfg: str, out: Path, sets: list[str], pop: int, gens: int, seed: int) -> dict:
    best = out / "best.json"
    if not best.exists():
        exe = Path(sys.executable).with_name("swing-mjx")
        cmd = [str(exe), "optimise", cfg, "--out", str(out), "--force"]
        sets = sets + [
            f"optimiser.population={pop}",
            f"optimiser.generations={gens}",
            f"optimiser.seed={seed}",
        ]
        for s in sets:
            cmd += ["--set", s]
        t0 = time.time()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        print(f"  {out.name}: {time.time() - t0:.0f} s", file=sys.stderr, flush=True)
    return json.loads(best.read_text())


def row(name: str, sets: list[str], res: dict) -> dict:
    rep = res["report"]
    m = readings.measures(res)
    shares = {k: v[0] for k, v in (rep.get("velocity_contribution_mps") or {}).items()}
    out = {"variant": name, "sets": " ".join(sets)}
    out["fitness"] = res.get("fitness")
    out["gx_mps"], out["gy_mps"], out["gz_mps"] = (m.get("gx_mps"), m.get("gy_mps"), m.get("gz_mps"))
    out.update({k: m.get(k) for k in CHECK_COLUMNS})
    out["checks_passed"] = rep.get("checks_passed")
    out["penalty_mps"] = m.get("penalty_mps")
    out["score"] = readings.score(m)
    out.update({f"gx_from_{k}": v for k, v in shares.items()})
    out.update({f"penalty_{k}": v for k, v in (rep.get("penalties") or {}).items()})
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config", nargs="?", default="configs/paper.toml")
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--base", default="default", choices=sorted(BASES))
    ap.add_argument("--pop", type=int, default=256)
    ap.add_argument("--gens", type=int, default=60)
    ap.add_argument("--seed", type=int, default=17)
    ap.add_argument("--only", nargs="*", choices=sorted(VARIANTS))
    ap.add_argument("--csv", type=Path)
    a = ap.parse_args(argv)
    rows = []
    for name in a.only or VARIANTS:
        sets = BASES[a.base] + VARIANTS[name]
        tag = f"{a.base}_{name}" + ("" if a.seed == 17 else f"_s{a.seed}")
        res = run_variant(a.config, a.out / tag, sets, a.pop, a.gens, a.seed)
        rows.append(row(name, VARIANTS[name], res) | {"seed": a.seed})
        r = rows[-1]
        print(
            f"{a.base:10s} {name:22s} Gx {r['gx_mps']:6.2f} Gy {r['gy_mps']:6.2f} Gz {r['gz_mps']:6.2f} "
            f"checks {r['checks_passed']} score {r['score']:.1f}",
            flush=True,
        )
    path = a.csv or a.out / f"open_elements_{a.base}_s{a.seed}.csv"
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        w.writerows(rows)
    print(f"wrote {path}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
