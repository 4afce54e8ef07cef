"""Markdown table of experiments/2026-12-17_open_elements/open_elements.py's CSVs (experiments/2026-12-17_open_elements/README.md).

Usage: python experiments/2026-12-17_open_elements/open_elements_table.py experiments/2026-12-17_open_elements/*.csv
"""

from __future__ import annotations

import argparse
import csv

COLS = [
    ("variant", "variant", "{}"),
    ("seed", "seed", "{}"),
    ("fitness", "fitness", "{:.2f}"),
    ("gx_mps", "Gx", "{:.1f}"),
    ("gy_mps", "Gy", "{:+.1f}"),
    ("gz_mps", "Gz", "{:+.1f}"),
    ("wrist_share", "wrist share", "{:.0%}"),
    ("toe_max_cm", "toe-up max cm", "{:.1f}"),
    ("toe_at_impact_cm", "toe at impact", "{:.1f}"),
    ("lag_max_cm", "lag max cm", "{:.1f}"),
    ("lag_max_before_impact_ms", "lag ms before", "{:.0f}"),
    ("lead_at_impact_cm", "lead at impact", "{:.1f}"),
    ("club_roll_deg", "roll deg", "{:.0f}"),
    ("penalty_mps", "penalties", "{:.2f}"),
    ("checks_passed", "checks", "{}"),
    ("score", "score", "{:.1f}"),
]


def cell(v: str, fmt: str) -> str:
    try:
        return fmt.format(float(v)) if fmt != "{}" else v
    except ValueError:
        return v or "-"


def main(paths: list[str]) -> int:
    for path in paths:
        rows = list(csv.DictReader(open(path)))
        print(f"`{path}`\n")
        print("| " + " | ".join(h for _, h, _ in COLS) + " |")
        print("|" + "---|" * len(COLS))
        for r in rows:
            print("| " + " | ".join(cell(r.get(k, ""), f) for k, _, f in COLS) + " |")
        print()
    return 0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("csv", nargs="+", help="experiments/2026-12-17_open_elements/open_elements.py's CSVs")
    raise SystemExit(main(parser.parse_args().csv))
