"""Earn the best-known optimum of the default problem and write it to swing_mjx/studies/best_known.json.

Usage: python earn.py RUNS.jsonl [...] [--polish-generations 80] [--out PATH] [--config configs/paper.toml]

Every search line of the given files (restart_seeds.py's or seed_curves.py's: one JSON object per
search with its `genes`; a GA's run as a line with its `genes`, `population` and `generations_run`)
is a candidate. All candidates are evaluated again at the config's own search step
(`sim.integrator` at `sim.dt`) on the C engine, the best is polished by a local CMA-ES (16 members, 2 % of
each range, `--polish-generations`), and the best member seen, rounded to 6 decimals, is written
with its fitness at the search's step and by the report (RK4 0.2 ms, C engine), the keys that define
the problem, and the evaluations of every search that went into it.
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import json
import subprocess
import sys
from pathlib import Path

import numpy as np

from swing_mjx import config
from swing_mjx.evaluation import analysis
from swing_mjx.search import native_search, polish, problem
from swing_mjx.studies import best_known

POLISH_MEMBERS = 16
POLISH_SIGMA = 0.02  # of each gene's range


def searched(lines: list[dict], population: int = 64) -> int:
    """Swings evaluated by the searches of `lines`: a line's own `evaluations` where it gives them
    (a polish's, polish_grid.py), else one generation 0 and each generation after, of the line's
    own `population` where it gives one (a GA's run)."""
    return sum(
        d["evaluations"]
        if "evaluations" in d
        else d.get("population", population) * (len(d["curve"]) if "curve" in d else d["generations_run"] + 1)
        for d in lines
    )


def polished(
    prob: problem.Problem, x0: np.ndarray, generations: int, seed: int = 0
) -> tuple[np.ndarray, float, int]:
    """A local CMA-ES from `x0` (polish.local_cmaes): the best member seen, its fitness and the
    evaluations spent."""
    out = polish.local_cmaes(prob, x0, generations, POLISH_SIGMA, POLISH_MEMBERS, seed, log=lambda s: None)
    return out["x"], out["fitness"], 1 + generations * POLISH_MEMBERS


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", type=Path, help="JSON lines of searches, each with its genes")
    ap.add_argument("--config", default="configs/paper.toml")
    ap.add_argument("--polish-generations", type=int, default=80)
    ap.add_argument("--out", type=Path, default=best_known.PATH)
    args = ap.parse_args(argv)
    lines = [json.loads(s) for path in args.runs for s in path.read_text().splitlines() if s.strip()]
    cfg = config.load(args.config, ['optimiser.engine="native"'])
    step = {"integrator": cfg.sim.integrator, "dt": cfg.sim.dt, "engine": "native"}
    prob = problem.make_problem(cfg)
    candidates = np.array([[d["genes"][n] for n in prob.names] for d in lines], float)
    f = np.asarray(native_search.evaluate(prob, candidates)[0], float)
    i = int(np.argmax(f))
    print(f"{len(lines)} searches; the best candidate {f[i]:.4f} (line {i})", file=sys.stderr)
    x, fx, spent = polished(prob, candidates[i], args.polish_generations)
    x = np.round(x, 6)
    search_f = float(native_search.evaluate(prob, x[None])[0][0])
    rep, _ = analysis.analyse(prob, x)
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True
    ).stdout.strip()
    evaluations = searched(lines) + len(lines) + spent
    out = best_known.BestKnown(
        config=args.config,
        search_step=step,
        genes=dict(zip(prob.names, x.tolist())),
        search_fitness=round(search_f, 4),
        report_fitness=round(float(rep["fitness"]), 4),
        problem=best_known.problem_keys(cfg),
        found=(
            f"the best end of {len(lines)} searches ({', '.join(str(p) for p in args.runs)}), re-evaluated at "
            f"{step['integrator']} at {step['dt'] * 1e3:g} ms on the C engine and polished by a local CMA-ES of {POLISH_MEMBERS} members at "
            f"{POLISH_SIGMA} of each range for {args.polish_generations} generations "
            f"(experiments/2026-12-22_best_known/earn.py)"
        ),
        evaluations=int(evaluations),
        date=datetime.date.today().isoformat(),
        commit=commit,
    )
    args.out.write_text(json.dumps(dataclasses.asdict(out), indent=1) + "\n")
    print(
        f"wrote {args.out}: search {out.search_fitness}, report {out.report_fitness}, "
        f"{out.evaluations} evaluations, checks {rep.get('checks_passed')}",
        file=sys.stderr,
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
