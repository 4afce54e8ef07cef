"""What the plateau rule would have cost each raced search (experiments/2026-12-17_strategies/strategy_race.py's curves).

Usage: python experiments/2026-12-17_plateau_cost/plateau_cost.py [experiments/2026-12-17_strategies/strategies_curves_2026-12-17.npz] [--n 20] [--tol 0.01]

For each search run to its ceiling, the generation where stopping.plateau's rule (no gain above `tol`
over `n` generations) would have stopped it, the best there against the best at the ceiling, and
the seconds saved. Prints a Markdown table.
"""

from __future__ import annotations

import argparse

import numpy as np


def stop_at(best: np.ndarray, n: int, tol: float) -> int:
    """The last generation run under the rule (as stopping.plateau: gain over the last n <= tol)."""
    for g in range(n, len(best)):
        if best[g] - best[g - n] <= tol:
            return g
    return len(best) - 1


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "curves", nargs="?", default="experiments/2026-12-17_strategies/strategies_curves_2026-12-17.npz"
    )
    ap.add_argument("--n", type=int, default=20)
    ap.add_argument("--tol", type=float, default=0.01)
    a = ap.parse_args(argv)
    z = np.load(a.curves)
    print("| search | stops at generation | best there | best at the ceiling | lost (m/s) | seconds saved |")
    print("|---|---|---|---|---|---|")
    for k in sorted(z.files):
        best, secs = z[k][:, 0], z[k][:, 1]
        g = stop_at(best, a.n, a.tol)
        print(
            f"| {k} | {g} of {len(best) - 1} | {best[g]:.3f} | {best[-1]:.3f} | {best[-1] - best[g]:.3f} "
            f"| {secs[-1] - secs[g]:.0f} |"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
