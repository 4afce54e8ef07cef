"""Strategies raced to the same optimum: evaluations and wall time to within a
tolerance of the best-known fitness, over seeds; and what the gradient polish adds to each best.

Usage: python experiments/2026-12-17_strategies/strategy_race.py [CONFIG] [--seeds 5] [--entry ga:512:100 ...]
           [--tol 0.1] [--polish 20] [--best-known F] [--csv runs/strategies_DATE.csv]

Each `--entry STRATEGY:POP:GENS` compiles its search once (kernel.build) and runs it for every
seed with the plateau rule off, so each run goes to its ceiling; the history gives the best
fitness after each generation and the wall time to it. The best-known optimum is the stored one
(swing_mjx/studies/best_known.json) where the race's problem and step are its, else the best of all
runs (or `--best-known`); a run "reaches" it at the first generation whose
best is within `--tol` of it. Then `--polish N` Adam steps (polish.py) start from the best of each entry's first
`--polish-seeds` runs (each polish compiles the gradient once: minutes here).
Writes one CSV row per (entry, seed). Run on a quiet machine: the times are the figures.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import dataclasses
import datetime
import sys
import time

import numpy as np

with contextlib.redirect_stdout(sys.stderr):
    from swing_mjx import runtime

    runtime.host_devices()  # one XLA device per core, as `swing-mjx optimise` runs (before jax starts)
    from swing_mjx import config
    from swing_mjx.search import kernel, polish, problem, run
    from swing_mjx.studies import best_known


def race(cfg_path: str, sets: list[str], entry: str, seeds: list[int]) -> list[dict]:
    strat, pop, gens = entry.split(":")
    base = sets + [
        f"optimiser.strategy='{strat}'",
        f"optimiser.population={int(pop)}",
        f"optimiser.generations={int(gens)}",
        "optimiser.plateau_generations=0",
    ]
    prob = problem.make_problem(config.load(cfg_path, base))
    t0 = time.time()
    steps = kernel.build(prob, engine="mjx")
    rows = []
    for s in seeds:
        cfg = config.load(cfg_path, base + [f"optimiser.seed={s}"])
        p = dataclasses.replace(prob, cfg=cfg)  # the same compiled steps; only the key differs
        t = time.time()
        res = run.optimise(p, kern=steps, log=lambda _s: None)
        steps = steps.warm()
        wall = time.time() - t
        hist = res.history
        # per-generation wall time from the history's elapsed column, the first (compiling) one
        # measured as the median of the others so a cold start does not count against seed 0
        el = hist[:, -1]
        dts = np.diff(el, prepend=0.0)
        dts[0] = np.median(dts[1:])
        rows.append(
            {
                "entry": entry,
                "strategy": strat,
                "population": int(pop),
                "seed": s,
                "best": res.best_f,
                "best_x": res.best_x,
                "curve": hist[:, 1],
                "gen_s": dts,
                "wall_s": wall,
                "prob": p,
            }
        )
        print(f"{entry} seed {s}: best {res.best_f:.3f} in {wall:.0f} s", file=sys.stderr, flush=True)
    print(f"{entry}: compile and {len(seeds)} runs in {time.time() - t0:.0f} s", file=sys.stderr)
    return rows


def reach(row: dict, target: float, tol: float) -> tuple[float, float]:
    """Evaluations and seconds to the first generation within `tol` of `target` (nan if never)."""
    hit = np.nonzero(row["curve"] >= target - tol)[0]
    if len(hit) == 0:
        return float("nan"), float("nan")
    g = int(hit[0])
    return float((g + 1) * row["population"]), float(np.sum(row["gen_s"][: g + 1]))


def _stored_or_best(a: argparse.Namespace, rows: list[dict]) -> float:
    """The best-known file's search fitness where the race's problem and step are the file's
    (swing_mjx/studies/best_known.py), else the best of all runs."""
    stored = best_known.search_fitness_at(config.load(a.config, a.set))
    return stored if stored is not None else max(r["best"] for r in rows)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("config", nargs="?", default="configs/paper.toml")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--entry", action="append", default=None)
    ap.add_argument("--tol", type=float, default=0.1)
    ap.add_argument("--polish", type=int, default=20)
    ap.add_argument("--polish-seeds", type=int, default=1)
    ap.add_argument(
        "--best-known",
        type=float,
        default=None,
        help="the target (default: the best-known file's where the problem and step are its, else the best run's)",
    )
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--csv", default=f"runs/strategies_{datetime.date.today().isoformat()}.csv")
    a = ap.parse_args(argv)
    entries = a.entry or ["ga:512:100", "cmaes:64:400", "cmaes:512:100"]
    rows = [r for e in entries for r in race(a.config, a.set, e, list(range(a.seeds)))]
    target = a.best_known if a.best_known is not None else _stored_or_best(a, rows)
    for r in rows:
        r["evals_to_tol"], r["s_to_tol"] = reach(r, target, a.tol)
        r["polish_gain"] = r["polish_s"] = float("nan")
        if a.polish and r["seed"] < a.polish_seeds:
            t = time.time()
            pol = polish.polish(
                r["prob"], r["best_x"], a.polish, r["prob"].cfg.optimiser.polish_lr, log=lambda _s: None
            )
            r["polish_gain"], r["polish_s"] = pol["gain"], time.time() - t
    keys = ["entry", "strategy", "population", "seed", "best", "evals_to_tol", "s_to_tol", "wall_s"]
    keys += ["polish_gain", "polish_s"] if a.polish else []
    with open(a.csv, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys + ["best_known", "tol"])
        for r in rows:
            w.writerow(
                [r[k] if not isinstance(r[k], float) else f"{r[k]:.6g}" for k in keys] + [target, a.tol]
            )
    curves = {f"{r['entry']}/seed{r['seed']}": np.c_[r["curve"], np.cumsum(r["gen_s"])] for r in rows}
    np.savez_compressed(a.csv.replace(".csv", "_curves.npz"), **curves)  # best and seconds per generation
    print(f"best known {target:.4f}; wrote {a.csv} and its curves", file=sys.stderr)
    for e in entries:
        rs = [r for r in rows if r["entry"] == e]
        ok = [r for r in rs if np.isfinite(r["s_to_tol"])]
        med = np.median([r["s_to_tol"] for r in ok]) if ok else float("nan")
        evals = np.median([r["evals_to_tol"] for r in ok]) if ok else float("nan")
        bests = [r["best"] for r in rs]
        print(
            f"{e:16s} reached {len(ok)}/{len(rs)}  median {evals:8.0f} evals {med:6.1f} s  best {min(bests):.3f}..{max(bests):.3f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
