"""What the polish gains from each traced search's end (trace.py), with and without its stopping
rule: `polish.local_cmaes` at the config's settings from the trace's last best, once for the whole
budget with no test read, once with the config's stopping (`polish_tests`: Hansen's tests at
`cma_tol_fun`; `polish_patience`). Both use the run's seed, so the stopped polish is a prefix of the whole one.

    python experiments/2026-12-25_stop_rule/polish_trace.py runs/stop_trace --seeds 0-9 \\
        [--set optimiser.polish_patience=25] >> polish.jsonl

One JSON line a seed: the start, the whole polish's best and the stopped one's, with its
generations and what stopped it, and the seconds of each.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import replay  # beside this file

from swing_mjx import cli, config
from swing_mjx.search import polish, problem


def last_best(folder: Path, seed: int) -> np.ndarray | None:
    """The last best member of seed `seed`'s trace in `folder` (either form), or None."""
    path = next(iter(sorted(folder.glob(f"seed_{seed}.jsonl*"))), None)
    return None if path is None else np.asarray(replay.load(path)[-1]["best_x"], float)


def one(cfg: config.Config, prob: problem.Problem, seed: int, x0: np.ndarray) -> dict:
    settings = {**polish.config_args(cfg.optimiser), "seed": seed, "log": lambda s: None}
    t0 = time.time()
    whole = polish.local_cmaes(prob, x0, **{**settings, "tests": False, "patience": 0})
    t1 = time.time()
    stopped = polish.local_cmaes(prob, x0, **settings)
    t2 = time.time()
    return {
        "seed": seed,
        "start": whole["ga_fitness"],
        "whole_best": whole["fitness"],
        "whole_generations": whole["generations_run"],
        "whole_history": [round(v, 4) for v in whole["history"]],
        "whole_s": round(t1 - t0, 1),
        "stopped_best": stopped["fitness"],
        "stopped_generations": stopped["generations_run"],
        "stopped_by": stopped["stopped"],
        "stopped_s": round(t2 - t1, 1),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("traces", type=Path, help="trace.py's --out folder")
    ap.add_argument("--config", default="configs/paper.toml")
    ap.add_argument("--seeds", type=cli.seed_list, default="0-9", help="seeds like 0-9 or 0,2,5")
    ap.add_argument("--set", action="append", default=[], help="a config override, KEY=VALUE (TOML)")
    a = ap.parse_args(argv)
    cfg = config.load(a.config, a.set)
    prob = problem.make_problem(cfg)
    for s in a.seeds:
        x0 = last_best(a.traces, s)
        if x0 is not None:
            print(json.dumps(one(cfg, prob, s, x0)), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
