"""Members evaluated per second by the GA step with 1 and N local processes (jax.distributed).

    python experiments/2026-12-16_distributed_scaling/distributed_scaling.py [--processes 2] [--population 256] [--generations 3]

Runs three set-ups one after the other, on the default config (`configs/paper.toml`): one process
with one device, one process with N host devices, and N processes with one device each (gloo
collectives, localhost). Each times `--generations` GA steps after the two compiling ones and
prints one JSON line per set-up (process 0's clock); the last line is the table.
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
    os.environ["XLA_FLAGS"] = f"--xla_force_host_platform_device_count={args.devices}"
    with contextlib.redirect_stdout(sys.stderr):
        import mujoco.mjx  # noqa: F401
    import jax

    from swing_mjx import config, distributed
    from swing_mjx.search import kernel, problem

    if args.processes > 1:
        distributed.initialize(distributed.Cluster(f"127.0.0.1:{args.port}", args.processes, args.process_id))
    cfg = config.load("configs/paper.toml", [f"optimiser.population={args.population}"])
    prob = problem.make_problem(cfg)
    kern = kernel.build(prob, engine="mjx")
    first, step = kern.first, kern.step
    key = jax.random.PRNGKey(0)
    state, *_ = first(key, prob.default_params)
    state, f, *_ = step(jax.random.fold_in(key, 1), state, prob.default_params)  # compiles
    f.block_until_ready()
    t0 = time.perf_counter()
    for g in range(2, 2 + args.generations):
        state, f, *_ = step(jax.random.fold_in(key, g), state, prob.default_params)
    f.block_until_ready()
    dt = (time.perf_counter() - t0) / args.generations
    if distributed.writer():
        rec = {
            "processes": args.processes,
            "devices": len(jax.devices()),
            "population": args.population,
            "lowered": problem.lowered(cfg.sim, args.population),
            "s_per_generation": round(dt, 3),
            "members_per_s": round(args.population / dt, 1),
        }
        print(json.dumps(rec), flush=True)


def launch(n: int, devices: int, args: argparse.Namespace) -> dict:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    cmd = [sys.executable, __file__, "--worker", "--processes", str(n), "--devices", str(devices)]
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
    ap = argparse.ArgumentParser()
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument("--population", type=int, default=256)
    ap.add_argument("--generations", type=int, default=3)
    ap.add_argument("--worker", action="store_true")
    ap.add_argument("--devices", type=int, default=1)
    ap.add_argument("--process-id", type=int, default=0)
    ap.add_argument("--port", type=int, default=0)
    args = ap.parse_args()
    if args.worker:
        return worker(args)
    n = args.processes
    rows = [launch(1, 1, args), launch(1, n, args), launch(n, 1, args)]
    print("| processes x devices | members/s | s/generation |")
    print("|---|---|---|")
    for r in rows:
        print(
            f"| {r['processes']} x {r['devices'] // r['processes']} | {r['members_per_s']} | {r['s_per_generation']} |"
        )


if __name__ == "__main__":
    main()
