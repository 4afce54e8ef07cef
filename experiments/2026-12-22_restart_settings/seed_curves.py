"""The restart strategy's curve, seed by seed: after every generation the best seen, the ends of
the searches that have converged (`finals`) and the seconds, so that stopping rules can be replayed
on the curves afterwards without running the searches again.

Usage: python seed_curves.py TAG SEEDS [CONFIG] [--set section.key=value ...] >> curves.jsonl
  e.g. python seed_curves.py K4x16 0,1,2,3,4 --set optimiser.generations=300

One JSON line per seed: the settings, the search's best and genes, and `curve`, one row per
generation: [generation, seconds since the start, best seen, the FINALS highest converged ends].
The run never stops on `Agreement` here (`optimiser.restart_agree` is set past any count), so
the budget is `optimiser.generations`; `replay.py` applies the stopping rules to the curves.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np

from swing_mjx import config
from swing_mjx.search import kernel, problem, restarts, run

BASE = [
    'optimiser.strategy="restarts"',
    'optimiser.engine="native"',
    "optimiser.population=64",
    "optimiser.generations=300",
    "optimiser.plateau_generations=0",
    f"optimiser.restart_agree={restarts.FINALS + 1}",
    'sim.integrator="rk4"',
    "sim.dt=0.001",
]


def recorded(kern, t0: float, rows: list):
    """The kernel `kern`, its steps appending each generation's row to `rows`."""
    first, step = kern.first, kern.step

    def note(out):
        st = out[0]
        finals = np.asarray(st.finals)
        rows.append(
            [int(st.gen), round(time.time() - t0, 2), round(float(st.best_f), 4)]
            + [round(float(v), 4) for v in finals[np.isfinite(finals)][::-1][:6]]
        )
        return out

    return dataclasses.replace(kern, first=lambda *a: note(first(*a)), step=lambda *a: note(step(*a)))


def one_seed(cfg: config.Config) -> dict:
    t0 = time.time()
    prob = problem.make_problem(cfg)
    rows: list = []
    steps = recorded(kernel.build(prob), t0, rows)
    res = run.optimise(prob, kern=steps, log=lambda s: None)
    return {
        "seed": int(cfg.optimiser.seed),
        "search_fitness": round(float(res.best_f), 4),
        "search_s": round(time.time() - t0, 1),
        "restarts": np.asarray(res.state.restarts).tolist(),
        "genes": dict(zip(prob.names, np.round(np.asarray(res.best_x, float), 5).tolist())),
        "curve": rows,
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
        line = {"tag": args.tag, "settings": args.set, **one_seed(cfg)}
        print(json.dumps(line), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
