"""Trace `make run`'s search (configs/paper.toml) generation by generation: the best, every
side-by-side search's best since its restart and its age, so a stopping rule can be replayed on
the trace afterwards (replay.py). A stop rule reads only the past, so a run stopped by it is a
prefix of the traced run: one whole-budget run a seed answers every rule.

    python experiments/2026-12-25_stop_rule/trace.py --seeds 0-9 --out runs/stop_trace

One file per seed, `seed_S.jsonl`, a line a generation; a seed whose file has every generation is
skipped, a partial one is run again (resumable by seed). `--compact DIR` writes each finished trace
to DIR as `seed_S.jsonl.gz` with the best member's genes on its last line only (what the record
keeps; replay.py and polish_trace.py read either form).
"""

from __future__ import annotations

import argparse
import dataclasses
import gzip
import json
import time
from pathlib import Path

import numpy as np

from swing_mjx import cli, config
from swing_mjx.search import kernel, problem, run


def trace(cfg_path: str, seed: int, out: Path, sets: list[str]) -> None:
    cfg = config.load(cfg_path, [f"optimiser.seed={seed}", *sets])
    gens = int(cfg.optimiser.generations)
    path = out / f"seed_{seed}.jsonl"
    if path.exists() and sum(1 for _ in path.open()) == gens + 1:
        print(f"seed {seed}: traced already ({path})", flush=True)
        return
    prob = problem.make_problem(cfg)
    kern = kernel.build(prob)
    first, step = kern.first, kern.step
    t0 = time.time()
    fh = path.open("w")

    def record(res):
        st = res[0]
        fh.write(
            json.dumps(
                {
                    "gen": int(st.gen) - 1,
                    "t": round(time.time() - t0, 3),
                    "best_f": float(st.best_f),
                    "best_x": np.asarray(st.best_x).round(7).tolist(),
                    "search_best_f": np.asarray(st.search_best_f).round(5).tolist(),
                    "age": np.asarray(st.age).tolist(),
                    "finals": [round(float(v), 5) for v in np.asarray(st.finals) if np.isfinite(v)],
                }
            )
            + "\n"
        )
        fh.flush()
        return res

    def first_r(*args):
        return record(first(*args))

    def step_r(*args):
        return record(step(*args))

    every = max(gens // 10, 1)
    res = run.optimise(
        prob,
        kern=dataclasses.replace(kern, first=first_r, step=step_r, cold=False),
        log=lambda s: (
            s.startswith(tuple(f"gen {g:4d}" for g in range(0, gens + 1, every)))
            and print(f"seed {seed}: {s}", flush=True)
        ),
    )
    fh.close()
    print(f"seed {seed}: best {res.best_f:.4f} in {time.time() - t0:.0f} s", flush=True)


def compact(src: Path, dst: Path) -> None:
    """Each finished trace in `src` to `dst` as gzip, the genes on the last line only."""
    dst.mkdir(parents=True, exist_ok=True)
    for path in sorted(src.glob("seed_*.jsonl")):
        lines = [json.loads(line) for line in path.open()]
        for line in lines[:-1]:
            line.pop("best_x", None)
        with gzip.open(dst / f"{path.name}.gz", "wt") as fh:
            fh.writelines(json.dumps(line) + "\n" for line in lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", default="configs/paper.toml")
    ap.add_argument("--seeds", type=cli.seed_list, default="0-9", help="seeds like 0-9 or 0,2,5")
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--set", action="append", default=[], help="a config override, KEY=VALUE (TOML)")
    ap.add_argument("--compact", type=Path, help="write --out's traces here, compacted, and run nothing")
    a = ap.parse_args(argv)
    if a.compact:
        compact(a.out, a.compact)
        return 0
    a.out.mkdir(parents=True, exist_ok=True)
    for s in a.seeds:
        trace(a.config, s, a.out, a.set)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
