"""The picture of experiments/2026-12-17_open_elements/wrist_hold.py's grid: each built reading's wrist hinge angle to `Tz` at
the top against the wrist's smallest included angle up to 0.16 s under the paper's onsets, coloured
by the top arm's elevation; the default reading marked (experiments/2026-12-17_open_elements/README.md).

Usage: python experiments/2026-12-17_open_elements/wrist_hold_plot.py wrist_hold.csv [--out runs/wrist_hold_DATE.png]
"""

import argparse
import csv
import datetime

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--out", default=f"runs/wrist_hold_{datetime.date.today().isoformat()}.png")
    ap.add_argument("--default-hinge", type=float, default=36.72, help="the default reading's angle, deg")
    ap.add_argument("--default-wrist", type=float, default=14.14, help="its wrist's smallest angle, deg")
    a = ap.parse_args()
    with open(a.csv) as f:
        rows = [r for r in csv.DictReader(f) if r.get("wrist_min_deg")]
    if not rows or "hinge_to_tz_deg" not in rows[0]:
        raise SystemExit(
            f"{a.csv}: no built readings with a hinge_to_tz_deg column (wrist_hold.py writes one)"
        )
    h = np.array([float(r["hinge_to_tz_deg"]) for r in rows])
    w = np.array([float(r["wrist_min_deg"]) for r in rows])
    e = np.array([float(r["geometry.top_arm_elevation_deg"]) for r in rows])
    fig, ax = plt.subplots(figsize=(7, 4.5), dpi=120)
    sc = ax.scatter(h, w, c=e, s=8, cmap="viridis", alpha=0.8)
    fig.colorbar(sc, ax=ax, label="top arm elevation (deg)")
    ax.axhline(40, color="grey", lw=0.8, ls="--")
    ax.text(
        1,
        41,
        "40 deg: the check's human wrist",
        fontsize=8,
        color="grey",
        bbox={"fc": "white", "ec": "none", "alpha": 0.8},
    )
    ax.plot([a.default_hinge], [a.default_wrist], "r*", ms=14, label="the default reading")
    ax.set_xlabel("wrist hinge to the torso's axis Tz at the top (deg)")
    ax.set_ylabel("wrist's smallest angle to 0.16 s (deg)")
    ax.set_title(f"{len(rows)} readings, the paper's onsets, the wrist passive")
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(a.out)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
