"""One search per seed of a config, on the config's engine, each best re-simulated for its report:
which optimum each seed ends on, by the search's fitness and by the report's (RK4 0.2 ms, C engine).

Usage: python restart_seeds.py TAG SEEDS [CONFIG] [--set section.key=value ...]
  e.g. python restart_seeds.py K4 0,1,2,3,4 --set optimiser.cma_tol_fun=0.01 >> runs.jsonl

Prints one JSON line per seed: the search's and the report's fitness, the generations run, what
stopped the run, the search's seconds (model build, compiles and generations; not the report) and
the best genes. The settings of experiments/2026-12-17_strategies/README.md's restart table are `BASE`; `--set` adds to them.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from swing_mjx import config
from swing_mjx.evaluation import analysis
from swing_mjx.search import problem, run

BASE = [
    'optimiser.strategy="restarts"',
    'optimiser.engine="native"',
    "optimiser.population=64",
    "optimiser.generations=400",
    "optimiser.plateau_generations=0",
    'sim.integrator="rk4"',
    "sim.dt=0.001",
]


def one_seed(cfg: config.Config) -> dict:
    t0 = time.time()
    prob = problem.make_problem(cfg)
    res = run.optimise(prob, log=lambda s: None)
    searched = time.time() - t0
    rep, _ = analysis.analyse(prob, res.best_x, res.best_f)
    state = res.state
    return {
        "seed": int(cfg.optimiser.seed),
        "search_fitness": round(float(res.best_f), 4),
        "report_fitness": round(float(rep["fitness"]), 4),
        "generations_run": int(res.history[-1][0]),
        "stopped": res.stopped,
        "search_s": round(searched, 1),
        "restarts": np.asarray(getattr(state, "restarts", [])).tolist(),
        "genes": dict(zip(prob.names, np.round(np.asarray(res.best_x, float), 5).tolist())),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("tag", help="a name for this setting, copied into every line")
    ap.add_argument("seeds", help="comma-separated seeds, e.g. 0,1,2,3,4")
    ap.add_argument("config", nargs="?", default="configs/paper.toml")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args(argv)
    for seed in (int(s) for s in args.seeds.split(",")):
        cfg = config.load(args.config, BASE + args.set + [f"optimiser.seed={seed}"])
        print(json.dumps({"tag": args.tag, **one_seed(cfg)}), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
