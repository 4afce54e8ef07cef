"""Is there a swing near the optimum that passes the paper's checks?

Usage: python experiments/2026-12-17_open_elements/checks_near_optimum.py [CONFIG] [--slack 1.0] [--best F] [--x0 G,G,...]
           [--sigma 0.05] [--pop 16] [--gens 40] [--seed 0] [--weight 10] [--workers 2] [--out CSV]
           [--set KEY=VALUE ...] [--step rk4:0.001] [--speed --only CHECK ...]

The speed objective ranks swings by Gx less their penalties; the paper's checks (checks.py) are not
in it, and several swings of nearly equal fitness pass different checks (experiments/2026-12-17_open_elements/README.md,
"The default's optima found by CMA-ES"). This script asks the converse question: searching the same
eight genes (the four onsets and durations) by CMA-ES (swing_mjx/search/cmaes.py) from the config's
[timing] (the default: `make run`'s optimum) or `--x0`, it minimises the checks' summed shortfall
(`checks.score`, 0 = every check passes) plus `weight` per m/s of fitness below the best-known
fitness less `slack` (`--only`: the shortfall of the named checks alone; `--speed`: the fitness
less `weight` per unit of shortfall, i.e. the fastest swing that meets those checks). If some
swing within `slack` m/s of the optimum passes every check, the model can make the paper's swing
and the speed objective is what passes it by; if none comes near, the model cannot, under this
geometry.

Each member is simulated on MuJoCo's C engine with RK4 at 1 ms (within 0.08-0.17 m/s of the
report's RK4 0.2 ms on the optima measured: docs/performance.md), in `workers` processes; the
best member found is re-simulated at the report's step (analysis.analyse) and its checks printed.
Every member goes to the CSV (genes, fitness, score, checks passed, each check's value). Not in the paper: a
diagnostic of the model, not a search any command runs.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import dataclasses
import multiprocessing as mp
import sys
import time
from pathlib import Path

import numpy as np

with contextlib.redirect_stdout(sys.stderr):
    from swing_mjx import runtime

    runtime.host_devices()
    import jax
    import jax.numpy as jnp

    from swing_mjx import config
    from swing_mjx.evaluation import analysis
    from swing_mjx.measures import checks, contributions
    from swing_mjx.physics import controls, model
    from swing_mjx.search import cmaes, problem
    from swing_mjx.studies import best_known

STEP = "rk4:0.001"  # the members' integrator and step (--step)
_W: dict = {}


def _setup(path: str, sets: list[str] | None = None, step: str = STEP) -> None:
    """Each worker's problem and its model at `step` ("integrator:dt", built once a process), with
    `--set` overrides."""
    cfg = config.load(path, sets)
    prob = problem.make_problem(cfg)
    integrator, dt = step.split(":")
    rcfg = config.merge(cfg, {"sim": {"integrator": integrator, "dt": float(dt)}})
    _W.update(prob=prob, rcfg=rcfg, rb=model.build(rcfg))


def member(x: np.ndarray) -> tuple[float, dict, int]:
    """(fitness, each check's result, checks passed) of one gene vector at the workers' step."""
    prob, rcfg, rb = _W["prob"], _W["rcfg"], _W["rb"]
    genes = controls.unravel(prob.objective.controls, np.asarray(x))
    rep, f, traj = analysis.native_swing(prob, genes, rcfg, rb)  # as a report's swing
    rep.update(contributions.report(traj))
    res = checks.report(traj, rep, np.asarray(genes.onset))["checks"]
    return float(f), res, sum(c["pass"] for c in res.values())


def score_of(res: dict, only: list[str] | None) -> float:
    """The summed shortfall of every check, or of the checks named in `only`."""
    short = checks.shortfall(res)
    return float(sum(v for k, v in short.items() if only is None or k in only))


def objective(f: float, score: float, target: float, weight: float, speed: bool) -> float:
    """What the search maximises: minus the checks' shortfall and `weight` per m/s of fitness below
    `target`; with `speed`, the fitness less `weight` per unit of shortfall."""
    if not np.isfinite(f):
        return -1e9
    return f - weight * score if speed else -(score + weight * max(target - f, 0.0))


def start(prob: problem.Problem, x0: np.ndarray, sigma: float, pop: int) -> tuple:
    """A CMA-ES state centred on `x0` with step `sigma` (a fraction of each gene's range)."""
    p = cmaes.params(prob.lo, prob.hi, sigma, pop)
    st = cmaes.init(jax.random.PRNGKey(0), p, pop)
    mean = cmaes.to_box(jnp.asarray(x0, st.mean.dtype), p)
    return p, dataclasses.replace(st, mean=mean, gen=jnp.ones((), jnp.int32))


def _args() -> argparse.Namespace:
    ap = argparse.ArgumentParser()
    ap.add_argument("config", nargs="?", default="configs/paper.toml")
    ap.add_argument("--slack", type=float, default=1.0, help="m/s below the best-known fitness allowed")
    ap.add_argument(
        "--best",
        type=float,
        default=None,
        help="the best-known fitness (default: the stored one where the problem and step are its, else x0's)",
    )
    ap.add_argument(
        "--x0", default=None, help="comma-separated genes to start from (default: the config's [timing])"
    )
    ap.add_argument("--sigma", type=float, default=0.05)
    ap.add_argument("--pop", type=int, default=16)
    ap.add_argument("--gens", type=int, default=40)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--weight", type=float, default=10.0, help="score per m/s of fitness below the target")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--only", nargs="+", default=None, help="score only these checks (checks.CHECKS names)")
    ap.add_argument("--step", default=STEP, help="the members' integrator:dt (RK4's damping is explicit)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a config override")
    ap.add_argument("--speed", action="store_true", help="maximise fitness less weight x shortfall instead")
    ap.add_argument("--out", default="runs/checks_near_optimum.csv")
    return ap.parse_args()


def main() -> int:
    a = _args()
    _setup(a.config, a.set, a.step)
    prob = _W["prob"]
    x0 = analysis.config_member(prob) if a.x0 is None else np.asarray([float(v) for v in a.x0.split(",")])
    if x0.shape != np.shape(prob.lo):
        raise SystemExit(f"--x0: {x0.size} genes given, the objective has {np.size(prob.lo)}")
    names = [c.name for c in checks.CHECKS]
    if a.only and set(a.only) - set(names):
        raise SystemExit(
            f"--only: unknown checks {sorted(set(a.only) - set(names))} (known: {', '.join(names)})"
        )
    f0, r0, k0 = member(x0)
    s0 = score_of(r0, a.only)
    stored = best_known.search_fitness_at(prob.cfg)  # the file's, where the problem and step are its
    target = (a.best if a.best is not None else stored if stored is not None else f0) - a.slack
    print(
        f"x0: fitness {f0:.3f} ({a.step}), score {s0:.2f}, {k0}/{len(checks.CHECKS)} checks; target {target:.2f}"
    )
    p, st = start(prob, x0, a.sigma, a.pop)
    ask, tell = jax.jit(cmaes.ask), jax.jit(cmaes.tell)
    key = jax.random.PRNGKey(a.seed)
    best = (objective(f0, s0, target, a.weight, a.speed), x0, f0, s0, k0)
    t0 = time.time()
    Path(a.out).parent.mkdir(parents=True, exist_ok=True)
    with (
        open(a.out, "w", newline="") as fh,
        mp.get_context("spawn").Pool(a.workers, _setup, (a.config, a.set, a.step)) as pool,
    ):
        w = csv.writer(fh)
        w.writerow(["gen", *[f"x{i}" for i in range(len(x0))], "fitness", "score", "passed", *names])
        for g in range(a.gens):
            xs = np.asarray(ask(jax.random.fold_in(key, g), st, p))
            out = [(f, score_of(r, a.only), k, r) for f, r, k in pool.map(member, list(xs))]
            obj = np.asarray([objective(f, s, target, a.weight, a.speed) for f, s, _, _ in out])
            st = tell(st, jnp.asarray(xs, st.pop.dtype), jnp.asarray(obj, st.pop.dtype), p)
            for x, (f, s, k, r), o in zip(xs, out, obj):
                w.writerow([g, *x, f, s, k, *[r[n]["value"] for n in names]])
                if o > best[0]:
                    best = (o, x, f, s, k)
            fh.flush()
            print(
                f"gen {g:3d}  best objective {best[0]:8.2f}  its fitness {best[2]:7.3f}  score {best[3]:6.2f}"
                f"  {best[4]}/{len(names)}  gen's most checks {max(k for _, _, k, _ in out)}  {time.time() - t0:5.0f} s",
                flush=True,
            )
    rep, _ = analysis.analyse(prob, best[1])
    res = rep["checks"]
    print(f"best member {np.round(best[1], 4).tolist()} at the report's step: fitness {rep['fitness']:.3f}")
    print("\n".join(checks.format_checks(res)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
