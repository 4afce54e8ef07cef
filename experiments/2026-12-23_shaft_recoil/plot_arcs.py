"""The clubhead's arc around impact, seen from above and from behind the ball, one line per swing.

Usage: python plot_arcs.py LINES.jsonl [LINES.jsonl ...] --out arcs.png

Each line is an `energy_budgets.py` output: its `head_arc` (the clubhead point every 2 ms around
impact) is drawn in the ground plane (x toward the target, y toward the golfer) and in the x-z
plane, with the ball, and an arrow for the head's velocity at impact labelled with its speed and
path angle.
"""

from __future__ import annotations

import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ARROW_S = 0.004  # the velocity arrow's length: 4 ms of travel


def swings(paths: list[str]) -> list[dict]:
    return [json.loads(line) for p in paths for line in open(p) if line.strip()]


def _panel(ax, swing_list: list[dict], axes: tuple[int, int], ylabel: str) -> None:
    for i, s in enumerate(swing_list):
        arc = np.array([a["r_c_m"] for a in s["head_arc"]])
        colour = f"C{i}"
        ax.plot(arc[:, axes[0]], arc[:, axes[1]], "o-", ms=3, color=colour, label=s["tag"])
        at = min(s["head_arc"], key=lambda a: abs(a["r_c_m"][0] - s["ball_m"][0]))
        p, v = np.array(at["r_c_m"]), np.array(at["v_mps"])
        ax.annotate(
            "",
            xy=(p[axes[0]] + ARROW_S * v[axes[0]], p[axes[1]] + ARROW_S * v[axes[1]]),
            xytext=(p[axes[0]], p[axes[1]]),
            arrowprops={"arrowstyle": "->", "color": colour, "lw": 2},
        )
    ball = swing_list[0]["ball_m"]
    ax.plot(ball[axes[0]], ball[axes[1]], "ko", ms=8, mfc="white", label="ball")
    ax.set_xlabel("x, toward the target (m)")
    ax.set_ylabel(ylabel)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)


def plot(swing_list: list[dict], out: str) -> None:
    fig, (top, side) = plt.subplots(2, 1, figsize=(8, 8))
    _panel(top, swing_list, (0, 1), "y, toward the golfer (m)")
    top.set_title("from above: the clubhead every 2 ms, its velocity at the ball (4 ms arrows)")
    _panel(side, swing_list, (0, 2), "z, up (m)")
    side.set_title("the same arcs by height (the x-z plane)")
    labels = [
        f"{s['tag']}: Gx {s['clubhead_velocity_mps'][0]:.1f}, speed {s['clubhead_speed_mps']:.1f} m/s, "
        f"path {s['path_deg']:+.1f} deg"
        for s in swing_list
    ]
    top.legend(
        top.get_legend_handles_labels()[0], labels + ["ball"], fontsize=7, loc="upper left", framealpha=0.9
    )
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("lines", nargs="+", help="energy_budgets.py outputs (JSON lines)")
    ap.add_argument("--out", required=True, help="the PNG to write")
    args = ap.parse_args(argv)
    plot(swings(args.lines), args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
