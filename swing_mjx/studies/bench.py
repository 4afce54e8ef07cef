"""Benchmark: the MJX batched fitness evaluation against MuJoCo's C engine, same model and swings.

Both sides run the full downswing with the muscle law on the model the config generates, at the
config's time step and horizon:

* MJX: `problem.batch_evaluate` of the config's problem (through the CPU lowering where it is on), i.e. the scan with the muscle law, impact detection and the
  speed fitness, `vmap`ped over the population and sharded over one XLA host device per core;
* native: `mujoco.rollout` stepping the whole population one step at a time on all cores (a
  persistent thread pool), the muscle law in numpy between steps (it needs each member's joint
  speeds every step). A single-threaded `mj_step` loop is timed too, for scale.

Also: the cold compile time and the warm start from JAX's persistent compilation cache (each in a
fresh process), peak memory (max RSS) and how the cost grows with population and horizon.
"""

from __future__ import annotations

import dataclasses
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable

import jax
import jax.numpy as jnp
import mujoco
import numpy as np

from .. import config, runtime
from ..physics import controls, native
from ..search import ga, kernel, problem


def _pop(key: jax.Array, prob: problem.Problem, n: int) -> jax.Array:
    lo, hi = jnp.asarray(prob.lo), jnp.asarray(prob.hi)
    return lo + jax.random.uniform(key, (n, lo.shape[0])) * (hi - lo)


REPEATS = 5  # every timed figure is the median of this many runs, with their spread


def _times(f: Callable[[], object], repeats: int) -> dict:
    """`f` timed `repeats` times: the median (`seconds`), the spread (largest minus smallest) and
    every time, so one noisy sample does not decide a figure."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return {"seconds": float(np.median(times)), "spread_s": float(np.ptp(times)), "seconds_each": times}


def ratio(mjx: dict, c_engine: dict) -> float | None:
    """MJX's steps per second over the C engine's on the same swings, from the medians; None where
    the two medians differ by less than the larger spread (the difference is within the noise)."""
    difference = abs(mjx["seconds"] / mjx["population"] - c_engine["seconds"] / c_engine["population"])
    noise = max(mjx["spread_s"] / mjx["population"], c_engine["spread_s"] / c_engine["population"])
    return None if difference < noise else mjx["steps_per_s"] / c_engine["steps_per_s"]


def mjx_eval(
    prob: problem.Problem, pop: int, repeats: int = REPEATS, log: Callable[[str], None] = lambda s: None
) -> dict:
    shard = problem.population_sharding(pop)
    x = _pop(jax.random.PRNGKey(pop), prob, pop)
    if shard is not None:
        x = jax.device_put(x, shard)
    f = jax.jit(problem.batch_evaluate(prob, pop))
    base = prob.default_params
    t0 = time.perf_counter()
    with runtime.heartbeat(log, f"compiling MJX's evaluation at P={pop}"):
        jax.block_until_ready(f(x, base))
    first = time.perf_counter() - t0
    with runtime.heartbeat(log, f"timing MJX at P={pop} ({repeats} runs)"):
        timed = _times(lambda: jax.block_until_ready(f(x, base)), repeats)
    sec, steps = timed["seconds"], prob.setup.n_steps
    return {
        "population": pop,
        **timed,
        "first_call_s": first,
        "swings_per_s": pop / sec,
        "steps_per_s": pop * steps / sec,
        "devices": len(jax.devices()) if shard is not None else 1,
        "lowering": problem.lowered(prob.cfg.sim, pop),
    }


def native_eval(
    prob: problem.Problem, pop: int, repeats: int = REPEATS, log: Callable[[str], None] = lambda s: None
) -> dict:
    """The same population on the C engine (`mujoco.rollout`, all cores)."""
    x = np.asarray(_pop(jax.random.PRNGKey(pop), prob, pop))
    c = controls.unravel(prob.objective.controls, x)
    few = controls.unravel(prob.objective.controls, x[: min(pop, 8)])
    built, cfg, n_steps = prob.setup.built, prob.cfg, prob.setup.n_steps
    threads, stop = os.cpu_count() or 1, cfg.sim.stop_at_impact
    native.population_rollout(built, cfg, few, 5, threads)  # warm the pool
    ran = []
    with runtime.heartbeat(log, f"timing the C engine at P={pop} ({repeats} runs)"):
        timed = _times(
            lambda: ran.append(native.population_rollout(built, cfg, c, n_steps, threads, stop)[1]), repeats
        )
    sec = timed["seconds"]
    return {
        "steps_run": ran[-1],
        "population": pop,
        **timed,
        "swings_per_s": pop / sec,
        "steps_per_s": pop * n_steps / sec,
        "threads": threads,
    }


def ga_overhead(prob: problem.Problem, pop: int) -> dict:
    """Time of one GA ask + tell (selection, crossover, mutation, elitism) without the evaluation."""
    opt = dataclasses.replace(prob.cfg.optimiser, strategy="ga")
    gp = kernel.strategy_of(opt).make_params(opt, prob.lo, prob.hi)
    key = jax.random.PRNGKey(0)
    st = ga.init(key, gp, pop)
    st = ga.tell(st, st.pop, jnp.arange(pop, dtype=float))

    @jax.jit
    def ga_step(k, st):
        x = ga.ask(k, st, gp)
        return ga.tell(st, x, jnp.sum(x, axis=1))

    jax.block_until_ready(ga_step(key, st))
    return {"population": pop, **_times(lambda: jax.block_until_ready(ga_step(key, st)), 20)}


def native_single(prob: problem.Problem, n_steps: int) -> dict:
    built = prob.setup.built
    m = built.mj
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = built.qpos_init, built.qvel_init
    t0 = time.perf_counter()
    for _ in range(n_steps):
        mujoco.mj_step(m, d)
    sec = time.perf_counter() - t0
    return {"steps_per_s": n_steps / sec, "note": "one thread, C step only, no muscle law"}


_COMPILE_SNIPPET = r"""
import json, sys, time, os
t0 = time.perf_counter()
import jax
jax.config.update("jax_compilation_cache_dir", sys.argv[1])
jax.config.update("jax_persistent_cache_min_compile_time_secs", 0.0)
jax.config.update("jax_persistent_cache_min_entry_size_bytes", -1)
from swing_mjx import config
from swing_mjx.search import problem
cfg = config.load(sys.argv[4] or None, json.loads(sys.argv[2]))
prob = problem.make_problem(cfg)
x = jax.numpy.tile(jax.numpy.asarray((prob.lo + prob.hi) / 2), (int(sys.argv[3]), 1))
t1 = time.perf_counter()
jax.block_until_ready(jax.jit(problem.batch_evaluate(prob, x.shape[0]))(x, prob.default_params))
t2 = time.perf_counter()
import resource
print(json.dumps({"import_build_s": t1 - t0, "compile_and_run_s": t2 - t1,
                  "max_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def compile_times(path: str | None, overrides: list[str], pop: int) -> dict:
    """Cold compile, then warm start from the persistent cache, each in a fresh process, of the
    config at `path` (None: the defaults) with `overrides`."""
    with tempfile.TemporaryDirectory() as cache:
        res = {}
        for name in ("cold", "warm"):
            out = subprocess.run(
                [sys.executable, "-c", _COMPILE_SNIPPET, cache, json.dumps(overrides), str(pop), path or ""],
                capture_output=True,
                text=True,
                check=True,
            )
            res[name] = json.loads(out.stdout.strip().splitlines()[-1])
    return res


def _header(prob: problem.Problem) -> dict:
    sim = prob.cfg.sim
    return {
        "machine": {
            "platform": platform.platform(),
            "processor": platform.processor() or platform.machine(),
            "cpus": os.cpu_count(),
            "jax_devices": [str(d) for d in jax.devices()],
        },
        "versions": {
            "jax": jax.__version__,
            "jaxlib": jax.lib.__version__ if hasattr(jax.lib, "__version__") else "",
            "mujoco": mujoco.__version__,
            "python": platform.python_version(),
        },
        "date": time.strftime("%Y-%m-%d"),
        "model": {
            "nq": prob.setup.built.mj.nq,
            "dt": prob.setup.dt,
            "horizon_s": sim.horizon,
            "n_steps": prob.setup.n_steps,
            "integrator": sim.integrator,
        },
        "mjx": [],
        "native": [],
    }


def _line(side: str, r: dict) -> str:
    return (
        f"{side:7s} P={r['population']:5d}: {r['seconds']:.3f} s (spread {r['spread_s']:.3f})  "
        f"{r['swings_per_s']:9.1f} swings/s  {r['steps_per_s']:12.0f} steps/s"
    )


def _ratio_text(value: float | None) -> str:
    return "within noise" if value is None else f"{value:.2f}"


def _horizons(cfg: config.Config, horizons: list[float], log: Callable[[str], None]) -> list[dict]:
    """How the MJX evaluation's cost grows with the horizon (P = 256, every generator on at 0)."""
    out = []
    for h in horizons:
        c2 = config.merge(cfg, {"sim": {"horizon": h}, "timing": {"onset": [0.0, 0.0, 0.0, 0.0]}})
        r = mjx_eval(problem.make_problem(c2), 256, repeats=1)
        r["horizon_s"] = h
        log(f"mjx horizon {h:.2f} s P=256: {r['seconds']:.3f} s")
        out.append(r)
    return out


def engine_choice(res: dict, population: int) -> dict:
    """Which engine steps `population` members (the config's own) faster on this machine, per
    generation once compiled, and the smallest measured population at which MJX is faster than the
    C engine (None: at none measured). `ratio_by_population` is MJX's steps per second over the C
    engine's; None where the two are within the noise."""
    ratios = {int(p): r for p, r in res["ratio_by_population"].items()}
    r = ratios.get(population)
    faster = None if r is None else ("mjx" if r > 1 else "native")
    overtakes = min((p for p, x in ratios.items() if x is not None and x > 1), default=None)
    return {
        "population": population,
        "faster": faster,  # None: within the noise, or that population not measured
        "ratio_mjx_over_native": r,
        "mjx_faster_from_population": overtakes,
        "populations_measured": sorted(ratios),
    }


def _choice_text(c: dict) -> str:
    r = c["ratio_mjx_over_native"]
    if c["faster"] is None:
        at = "within the noise" if c["population"] in c["populations_measured"] else "not measured"
    elif c["faster"] == "native":
        at = f"the C engine, {1 / r:.2f}x MJX's steps/s"
    else:
        at = f"MJX, {r:.2f}x the C engine's steps/s"
    over = c["mjx_faster_from_population"]
    later = f"MJX is faster from P = {over}" if over else "MJX is faster at none of them"
    sizes = ", ".join(map(str, c["populations_measured"]))
    return f"at the config's population ({c['population']}): {at}; of P = {sizes}, {later} (per generation, once compiled)"


def run_bench(
    cfg: config.Config,
    quick: bool = False,
    log: Callable[[str], None] = print,
    path: str | None = None,
    overrides: list[str] | None = None,
    pops: list[int] | None = None,
    native_max: int | None = None,
) -> dict:
    """The benchmark of the config (loaded from `path` with `overrides`, which the compile-time
    subprocesses load again), at the populations `pops` (default 64, 256, 1024 and 4096; `quick`:
    64 and 1024, and no horizon scaling); the C engine only up to `native_max` members (an
    accelerator's populations would take the host's cores minutes each)."""
    # each population is one MJX compile (a minute or more at the default's RK4 step), so the quick
    # form measures two, and leaves the horizon's scaling (two more) to the full bench
    pops = pops or ([64, 1024] if quick else [64, 256, 1024, 4096])
    prob = problem.make_problem(cfg)
    res = _header(prob)
    for p in pops:
        res["mjx"].append(mjx_eval(prob, p, log=log))
        log(_line("mjx", res["mjx"][-1]))
        if native_max is None or p <= native_max:
            res["native"].append(native_eval(prob, p, log=log))
            log(_line("native", res["native"][-1]))
    res["native_single_thread_c_step"] = native_single(prob, 20000)
    res["ga_overhead"] = ga_overhead(prob, pops[-1])
    res["ga_overhead"]["fraction_of_evaluation"] = res["ga_overhead"]["seconds"] / res["mjx"][-1]["seconds"]
    big_n = res["native"][-1]  # the largest population both engines ran
    big_m = next(m for m in res["mjx"] if m["population"] == big_n["population"])
    res["ratio_mjx_over_native"] = ratio(big_m, big_n)  # None: within the noise
    res["ratio_by_population"] = {
        str(a["population"]): ratio(a, b) for a, b in zip(res["mjx"], res["native"])
    }
    res["repeats"] = REPEATS
    res["engine_choice"] = engine_choice(res, int(cfg.optimiser.population))
    res["horizon_scaling"] = [] if quick else _horizons(cfg, [0.1, 0.2, 0.4], log)
    log("compile: cold and warm (persistent cache), fresh processes ...")
    with runtime.heartbeat(log, "the compile's fresh processes"):
        res["compile"] = compile_times(path, overrides or [], 64)
    res["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return res


def format_table(res: dict) -> str:
    lines = [
        f"swing_mjx benchmark, {res['date']}, {res['machine']['processor']}, {res['machine']['cpus']} cpus, "
        f"jax {res['versions']['jax']}, mujoco {res['versions']['mujoco']}",
        f"model nq={res['model']['nq']}, dt={res['model']['dt']} s, horizon {res['model']['horizon_s']} s "
        f"({res['model']['n_steps']} steps), {res['model']['integrator']}",
        "",
        f"{'P':>6} {'MJX swings/s':>14} {'MJX steps/s':>14} {'native swings/s':>16} {'native steps/s':>15} {'ratio':>12}",
    ]
    for a, b in zip(res["mjx"], res["native"]):
        lines.append(
            f"{a['population']:>6} {a['swings_per_s']:>14.1f} {a['steps_per_s']:>14.0f} {b['swings_per_s']:>16.1f} "
            f"{b['steps_per_s']:>15.0f} {_ratio_text(ratio(a, b)):>12}"
        )
    for a in res["mjx"][len(res["native"]) :]:  # beyond --native-max
        lines.append(
            f"{a['population']:>6} {a['swings_per_s']:>14.1f} {a['steps_per_s']:>14.0f} {'-':>16} {'-':>15} {'-':>12}"
        )
    lines.append(
        f"ratio MJX/native at the largest population both ran (medians of {res.get('repeats', 1)} runs): "
        f"{_ratio_text(res['ratio_mjx_over_native'])}"
    )
    if "engine_choice" in res:
        lines.append(_choice_text(res["engine_choice"]))
    lines.append(
        f"single-thread C mj_step (no muscle law): {res['native_single_thread_c_step']['steps_per_s']:.0f} steps/s"
    )
    for h in res["horizon_scaling"]:
        lines.append(f"horizon {h['horizon_s']:.2f} s, P={h['population']}: {h['seconds']:.3f} s")
    c = res["compile"]
    lines.append(
        f"compile+first run P=64: cold {c['cold']['compile_and_run_s']:.1f} s, warm (persistent cache) "
        f"{c['warm']['compile_and_run_s']:.1f} s; max RSS {max(c['cold']['max_rss_mb'], res['peak_rss_mb']):.0f} MB"
    )
    return "\n".join(lines)
