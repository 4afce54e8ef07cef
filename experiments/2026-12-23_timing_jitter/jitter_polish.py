"""A swing polished under timing jitter, and what it passes: a local CMA-ES from a swing, scored as
the mean over perturbed timings (`optimiser.timing_jitter_ms`), then reported as `make run`
reports its optimum.

Usage: python jitter_polish.py [--config CONFIG] [--genes FILE] [--set KEY=VALUE ...]
           [--generations 200] [--members 32] [--sigma 0.05] [--tag T]

The start is the config's own `[timing]`, or the `variables` of a `best.json` (FILE ending .json),
or the `genes` of the first line of a JSON-lines FILE. Set the jitter with `--set
optimiser.timing_jitter_ms=1`. One JSON line: the start's and the end's jittered fitness, the
end's genes, and the end's report (the swing itself): fitness, checks passed and failed, Gx, Gy,
Gz, the penalties and its timing sensitivity.
"""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from swing_mjx import config
from swing_mjx.evaluation import analysis
from swing_mjx.search import polish, problem


def start_genes(path: str | None) -> dict | None:
    """The start's genes by name from a best.json or a JSON-lines file's first line; None: the config's."""
    if path is None:
        return None
    with open(path) as f:
        if path.endswith(".json"):
            return json.load(f)["variables"]
        return json.loads(f.readline())["genes"]


def summary(rep: dict) -> dict:
    """What the record keeps of a report."""
    sens = rep.get("timing_sensitivity") or {}
    return {
        "fitness": rep.get("fitness"),
        "checks_passed": rep.get("checks_passed"),
        "failed": sorted(k for k, c in rep.get("checks", {}).items() if not c["pass"]),
        "velocity_mps": rep.get("clubhead_velocity_mps"),
        "penalties": rep.get("penalties"),
        "impact_time_s": rep.get("impact_time_s"),
        "worst_1ms_loss": sens.get("worst_loss"),
        "worst_1ms_gene": f"{sens.get('worst_gene')} {sens.get('worst_shift_ms', 0):+g} ms" if sens else None,
        "median_1ms_loss": sens.get("median_loss"),
    }


def _log(s: str) -> None:
    print(s, file=sys.stderr, flush=True)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="configs/paper.toml")
    ap.add_argument("--genes", help="a best.json, or a JSON-lines file whose first line has `genes`")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--generations", type=int, default=200)
    ap.add_argument("--members", type=int, default=32)
    ap.add_argument("--sigma", type=float, default=0.05, help="fraction of each gene's range")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--tag", default="")
    args = ap.parse_args(argv)
    prob = problem.make_problem(config.load(args.config, args.set))
    genes = start_genes(args.genes)
    x0 = analysis.config_member(prob) if genes is None else np.array([float(genes[n]) for n in prob.names])
    out = polish.local_cmaes(prob, x0, args.generations, args.sigma, args.members, args.seed, log=_log)
    rep, _ = analysis.analyse(prob, out["x"], out["fitness"])
    line = {
        "tag": args.tag,
        "jitter_ms": prob.cfg.optimiser.timing_jitter_ms,
        "samples": prob.cfg.optimiser.timing_jitter_samples,
        "start_jittered_fitness": out["ga_fitness"],
        "end_jittered_fitness": out["fitness"],
        "genes": dict(zip(prob.names, map(float, out["x"]))),
        "report": summary(rep),
    }
    print(json.dumps(line), flush=True)


if __name__ == "__main__":
    main()
