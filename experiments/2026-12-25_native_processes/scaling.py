"""Members per second of the default search on MuJoCo's C engine with one and two local processes.

    python experiments/2026-12-25_native_processes/scaling.py [--population 64] [--generations 6]

The default config's own work (configs/paper.toml: the restarts, P = 64, RK4 at 0.5 ms, the C
engine), three set-ups one after the other: one process stepping the population on all the host's
cores (`mujoco.rollout` threads = cores), one process on one core, and two processes on one core
each, every process stepping its own block of the members and the fitnesses gathered with JAX's
collectives (gloo on localhost; distributed.shared). Each times `--generations` generations after
the first (which builds the scorer) and prints one JSON line per set-up (process 0's clock); the
last lines are the table.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import socket
import subprocess
import sys
import time


def worker(args: argparse.Namespace) -> None:
    os.environ["XLA_FLAGS"] = "--xla_force_host_platform_device_count=1"
    with contextlib.redirect_stdout(sys.stderr):
        import jax

        from swing_mjx import config, distributed
        from swing_mjx.search import native_search, problem

    if args.processes > 1:
        distributed.initialize(distributed.Cluster(f"127.0.0.1:{args.port}", args.processes, args.process_id))
    cfg = config.load("configs/paper.toml", [f"optimiser.population={args.population}"])
    prob = problem.make_problem(cfg)
    first, step = native_search.make_steps(prob, threads=args.threads)
    key = jax.random.PRNGKey(0)
    state, f, *_ = first(key, prob.default_params)  # builds the scorer
    t0 = time.perf_counter()
    for g in range(1, 1 + args.generations):
        state, f, *_ = step(jax.random.fold_in(key, g), state, prob.default_params)
    dt = (time.perf_counter() - t0) / args.generations
    if distributed.writer():
        rec = {
            "processes": args.processes,
            "threads_each": args.threads,
            "population": args.population,
            "s_per_generation": round(dt, 3),
            "members_per_s": round(args.population / dt, 1),
            "best": float(state.best_f),
        }
        print(json.dumps(rec), flush=True)


def launch(n: int, threads: int, args: argparse.Namespace) -> dict:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    cmd = [sys.executable, __file__, "--worker", "--processes", str(n), "--threads", str(threads)]
    cmd += ["--population", str(args.population), "--generations", str(args.generations), "--port", str(port)]
    procs = [
        subprocess.Popen(cmd + ["--process-id", str(i)], stdout=subprocess.PIPE, text=True) for i in range(n)
    ]
    outs = [p.communicate()[0] for p in procs]
    if any(p.returncode for p in procs):
        raise SystemExit(f"a worker failed: {[p.returncode for p in procs]}")
    rec = json.loads(outs[0].strip().splitlines()[-1])
    print(json.dumps(rec), flush=True)
    return rec


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--population", type=int, default=64)
    ap.add_argument("--generations", type=int, default=6)
    ap.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--processes", type=int, default=1, help=argparse.SUPPRESS)
    ap.add_argument("--threads", type=int, default=1, help=argparse.SUPPRESS)
    ap.add_argument("--process-id", type=int, default=0, help=argparse.SUPPRESS)
    ap.add_argument("--port", type=int, default=0, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        return worker(args)
    cores = os.cpu_count() or 1
    rows = [launch(1, cores, args), launch(1, 1, args), launch(2, 1, args)]
    print("| processes x threads each | members/s | s a generation | best after the generations |")
    print("|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['processes']} x {r['threads_each']} | {r['members_per_s']} | {r['s_per_generation']} | {r['best']:.3f} |"
        )


if __name__ == "__main__":
    main()
