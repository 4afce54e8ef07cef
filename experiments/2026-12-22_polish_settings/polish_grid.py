"""The polish of a search's end (polish.local_cmaes) at several settings, from each end in a file of
search results, so that the settings can be compared on the same starts.

Usage: python polish_grid.py STARTS.jsonl [CONFIG] --setting SIGMA:MEMBERS:GENERATIONS ...
           [--set section.key=value ...] > polished.jsonl
  e.g. python polish_grid.py ../2026-12-22_best_known/ga_seeds_rk4_05ms.jsonl \\
           --setting 0.1:16:100 --setting 0.1:32:100

STARTS.jsonl has one search per line with its `genes` (a name -> value map) and `seed`, as
experiments/2026-12-22_best_known/ga_seeds_rk4_05ms.jsonl. Each start is polished with its own seed
(as `optimise` polishes with `optimiser.seed`). One JSON line per start and setting: the start's
line number, seed and tag, the setting, the start's fitness and the polished one (the config's
search step, on the C engine), the evaluations, the seconds and the polished genes.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from swing_mjx import config
from swing_mjx.search import polish, problem


def setting(text: str) -> tuple[float, int, int]:
    """'SIGMA:MEMBERS:GENERATIONS' -> (sigma, members, generations)."""
    try:
        sigma, members, generations = text.split(":")
        return float(sigma), int(members), int(generations)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"'{text}': give SIGMA:MEMBERS:GENERATIONS, e.g. 0.1:32:100"
        ) from None


def polished_line(prob: problem.Problem, start: dict, index: int, chosen: tuple[float, int, int]) -> dict:
    sigma, members, generations = chosen
    x0 = np.array([start["genes"][name] for name in prob.names], float)
    seed = int(start.get("seed", 0))
    t0 = time.time()
    out = polish.local_cmaes(prob, x0, generations, sigma, members, seed, log=lambda s: None)
    return {
        "start": index,
        "seed": seed,
        "tag": start.get("tag", ""),
        "sigma": sigma,
        "members": members,
        "generations": generations,
        "start_fitness": round(out["ga_fitness"], 4),
        "polished_fitness": round(out["fitness"], 4),
        "evaluations": 1 + members * generations,
        "seconds": round(time.time() - t0, 1),
        "genes": dict(zip(prob.names, np.round(out["x"], 6).tolist())),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("starts", help="a JSON-lines file of search results, each with `genes` and `seed`")
    ap.add_argument("config", nargs="?", default="configs/paper.toml")
    ap.add_argument(
        "--setting", action="append", type=setting, required=True, metavar="SIGMA:MEMBERS:GENERATIONS"
    )
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args(argv)
    prob = problem.make_problem(config.load(args.config, args.set))
    with open(args.starts) as f:
        starts = [json.loads(line) for line in f if line.strip()]
    for chosen in args.setting:
        for index, start in enumerate(starts):
            print(json.dumps(polished_line(prob, start, index, chosen)), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
