"""`swing-mjx bench --solve`: the time to the answer, side by side.

What a user waits for is the optimum, not steps per second. Three searches of the config's
objective from the same seed, each timed from its start (compiles included) generation by
generation:

* `fast`: this project's pipeline, the config as it is (its `optimiser.engine`, the C engine by
  default; `sim.dt`, the plateau rule);
* `paper_native`: the paper's GA on MuJoCo's C engine at the settings a user following the paper
  would run (`PAPER`: the GA, Euler at 0.2 ms, every generation of the default budget,
  `optimiser.population` x `optimiser.generations` = 64 x 800, whatever `fast` uses;
  native_search.py);
* `same_native`: `fast`'s strategy and step on the C engine, so the engine's own share shows
  (where `fast` is on the C engine already, it is `fast`'s own search, run once).

The searches' own fitness is not comparable across steps, so the best member of every generation
is re-simulated as the reports are (`sim.report_integrator` at `sim.report_dt`, C engine). The
best-known optimum is the best of those (or `best_known`); a search has answered at the first
generation whose re-simulated best is within `tol` (0.1 m/s) of it. `ratio_time_to_solution` =
paper_native's time over fast's, `ratio_same_strategy` = same_native's over fast's; None where a
search never answered (the searches can settle on different optima). Where fast answered and the
paper's GA never did within its whole budget, `ratio_time_to_solution_at_least` is the GA's wall
time over fast's time: a lower bound.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable

import numpy as np

from .. import config
from ..search import kernel, native_search, problem, run
from . import best_known as known

PAPER = {
    "sim": {"dt": 0.0002, "integrator": "euler"},
    "optimiser": {"plateau_generations": 0, "strategy": "ga"},
}
PAPER_BUDGET = (config.Optimiser().population, config.Optimiser().generations)  # the default budget


def paper_config(cfg: config.Config, budget: tuple[int, int] = PAPER_BUDGET) -> config.Config:
    """The paper's search of `cfg`'s problem: the GA at `budget` (population, generations)."""
    opt = {**PAPER["optimiser"], "population": budget[0], "generations": budget[1]}
    return config.merge(cfg, {**PAPER, "optimiser": opt})


def _recording(kern: kernel.Kernel, seen: list) -> kernel.Kernel:
    """The kernel, its steps keeping each generation's best member (the history's rows)."""

    def f(*args):
        out = kern.first(*args)
        seen.append(np.asarray(out[0].best_x))
        return out

    def s(*args):
        out = kern.step(*args)
        seen.append(np.asarray(out[0].best_x))
        return out

    return dataclasses.replace(kern, first=f, step=s)


def search(cfg: config.Config, engine: str, log: Callable[[str], None]) -> dict:
    """One search, timed from its start; each generation's best and the seconds to it."""
    t0 = time.time()
    prob = problem.make_problem(cfg)
    seen: list = []
    res = run.optimise(prob, kern=_recording(kernel.build(prob, engine=engine), seen), log=lambda _s: None)
    hist = res.history  # its elapsed column counts from optimise's start (compiles included)
    build = time.time() - t0 - hist[-1, -1]  # making the problem before it
    log(f"  {engine}: {len(hist)} generations in {time.time() - t0:.1f} s, search best {res.best_f:.3f}")
    return {
        "engine": engine,
        "best_x": np.stack(seen),
        "elapsed_s": hist[:, -1] + build,
        "search_best": hist[:, 1],
    }


def resimulated(cfg: config.Config, members: np.ndarray) -> np.ndarray:
    """The report's fitness (its integrator and step, C engine) of `members` (K, n)."""
    sim = cfg.sim
    rep = config.merge(cfg, {"sim": {"integrator": sim.report_integrator, "dt": sim.report_dt}})
    uniq, inv = np.unique(members, axis=0, return_inverse=True)
    f = native_search.evaluate(problem.make_problem(rep), uniq)[0]
    return f[np.asarray(inv).ravel()]


def answered(run: dict, target: float, tol: float) -> float | None:
    hit = np.nonzero(run["answer"] >= target - tol)[0]
    return float(run["elapsed_s"][hit[0]]) if len(hit) else None


QUICK_BUDGET = (64, 15)  # population, generations of both searches with --quick


def quick_budget(cfg: config.Config) -> tuple[config.Config, tuple[int, int]]:
    """`--quick`: both searches at `QUICK_BUDGET` (the config's and the paper's), a look at the
    pipeline, not its answer."""
    pop, gens = QUICK_BUDGET
    return config.merge(cfg, {"optimiser": {"population": pop, "generations": gens}}), QUICK_BUDGET


def _target(cfg: config.Config, best_known: float | None, out: dict) -> float:
    """The answer every search is timed to: `best_known` where given; else the best-known file's
    report fitness where `cfg`'s problem is the file's (best_known.py); else the best any search
    here found."""
    if best_known is not None:
        return float(best_known)
    stored = known.of(cfg)
    if stored is not None:
        return stored.report_fitness
    return max(float(r["answer"].max()) for r in out.values())


def _answers(cfg: config.Config, out: dict) -> None:
    """Every search's bests re-simulated in one batch (one model, one compile), as `answer`."""
    answers = resimulated(cfg, np.concatenate([r["best_x"] for r in out.values()]))
    ends = np.cumsum([len(r["best_x"]) for r in out.values()])[:-1]
    for r, a in zip(out.values(), np.split(answers, ends)):
        r["answer"] = a


def solve(
    cfg: config.Config,
    quick: bool,
    log: Callable[[str], None],
    tol: float = 0.1,
    best_known=None,
    paper_budget: tuple[int, int] = PAPER_BUDGET,
) -> dict:
    cfg, paper_budget = quick_budget(cfg) if quick else (cfg, paper_budget)
    runs = {
        "fast": (cfg, cfg.optimiser.engine),
        "paper_native": (paper_config(cfg, paper_budget), "native"),
        "same_native": (cfg, "native"),
    }
    if cfg.optimiser.engine == "native":  # the same search as fast's: run once
        del runs["same_native"]
    out = {}
    for name, (c, engine) in runs.items():
        log(f"{name}: {c.optimiser.strategy}, {c.sim.integrator} {1000 * c.sim.dt:g} ms, {engine} ...")
        out[name] = search(c, engine, log)
    _answers(cfg, out)
    out.setdefault("same_native", out["fast"])
    target = _target(cfg, best_known, out)
    res = {
        "best_known": target,
        "tol": tol,
        "population": cfg.optimiser.population,
        "strategy": cfg.optimiser.strategy,
        "paper_budget": list(paper_budget),
        "seed": cfg.optimiser.seed,
    }
    for name, r in out.items():
        res[name] = {
            "engine": r["engine"],
            "generations": len(r["answer"]),
            "wall_s": float(r["elapsed_s"][-1]),
            "answer": float(r["answer"][-1]),
            "seconds_to_answer": answered(r, target, tol),
        }
    t = {k: res[k]["seconds_to_answer"] for k in out}
    res["ratio_time_to_solution"] = t["paper_native"] / t["fast"] if t["fast"] and t["paper_native"] else None
    res["ratio_same_strategy"] = t["same_native"] / t["fast"] if t["fast"] and t["same_native"] else None
    # the paper's GA never answered within its whole budget: its time to the answer is at least its
    # wall time, so the ratio is at least that over fast's
    never = t["fast"] and t["paper_native"] is None
    res["ratio_time_to_solution_at_least"] = res["paper_native"]["wall_s"] / t["fast"] if never else None
    return res


def format_solve(res: dict) -> str:
    lines = [
        f"time to within {res['tol']} m/s of the best known ({res['best_known']:.3f}, report's re-simulation)"
    ]
    lines.append(f"{'search':>14} {'engine':>7} {'gens':>5} {'wall s':>8} {'answer':>8} {'s to answer':>12}")
    for k in ("fast", "paper_native", "same_native"):
        r = res[k]
        s = "never" if r["seconds_to_answer"] is None else f"{r['seconds_to_answer']:.1f}"
        lines.append(
            f"{k:>14} {r['engine']:>7} {r['generations']:>5} {r['wall_s']:>8.1f} {r['answer']:>8.3f} {s:>12}"
        )
    for k in ("ratio_time_to_solution", "ratio_time_to_solution_at_least", "ratio_same_strategy"):
        v = res[k]
        lines.append(f"{k}: {'-' if v is None else f'{v:.2f}'}")
    return "\n".join(lines)


PIPELINES = ("fast", "paper_native")


def pipeline_summary(runs: list[dict], target: float, tol: float) -> dict:
    """One pipeline over its seeds: the seconds each took to the answer (None: never), how many
    answered, and the median with a seed that never answered counted as its whole wall time."""
    seconds = [answered(r, target, tol) for r in runs]
    charged = [s if s is not None else float(r["elapsed_s"][-1]) for s, r in zip(seconds, runs)]
    return {
        "engine": runs[0]["engine"],
        "seconds_to_answer": seconds,
        "wall_s": [float(r["elapsed_s"][-1]) for r in runs],
        "answer": [float(r["answer"][-1]) for r in runs],
        "seeds_answered": sum(s is not None for s in seconds),
        "median_s_to_answer": float(np.median(charged)),
    }


def solve_seeds(
    cfg: config.Config,
    seeds: list[int],
    log: Callable[[str], None],
    tol: float = 0.1,
    best_known=None,
    paper_budget: tuple[int, int] = PAPER_BUDGET,
    quick: bool = False,
) -> dict:
    """`fast` (the config's pipeline) and `paper_native` (the paper's GA on the C engine) from every
    seed of `seeds`: for each, how many seeds answered (came within `tol` of the best known) and
    the median time to the answer, a seed that never answered counting as its whole budget's wall
    time; `ratio_of_medians` = paper_native's median over fast's."""
    cfg, paper_budget = quick_budget(cfg) if quick else (cfg, paper_budget)
    runs: dict[str, list[dict]] = {k: [] for k in PIPELINES}
    for seed in seeds:
        seeded = config.merge(cfg, {"optimiser": {"seed": seed}})
        pipelines = {
            "fast": (seeded, seeded.optimiser.engine),
            "paper_native": (paper_config(seeded, paper_budget), "native"),
        }
        for name, (c, engine) in pipelines.items():
            log(
                f"seed {seed}, {name}: {c.optimiser.strategy}, {c.sim.integrator} {1000 * c.sim.dt:g} ms, {engine} ..."
            )
            runs[name].append(search(c, engine, log))
    flat = {f"{k}{i}": r for k, rs in runs.items() for i, r in enumerate(rs)}
    _answers(cfg, flat)
    target = _target(cfg, best_known, flat)
    res = {"best_known": target, "tol": tol, "seeds": list(seeds), "strategy": cfg.optimiser.strategy}
    res.update({k: pipeline_summary(rs, target, tol) for k, rs in runs.items()})
    res["paper_budget"] = list(paper_budget)
    res["ratio_of_medians"] = res["paper_native"]["median_s_to_answer"] / res["fast"]["median_s_to_answer"]
    return res


def format_solve_seeds(res: dict) -> str:
    lines = [
        f"time to within {res['tol']} m/s of the best known ({res['best_known']:.3f}, report's re-simulation), "
        f"seeds {', '.join(map(str, res['seeds']))}; a seed that never answered counts as its whole wall time"
    ]
    for k in PIPELINES:
        r = res[k]
        each = ", ".join("never" if s is None else f"{s:.1f}" for s in r["seconds_to_answer"])
        lines.append(
            f"{k:>14} {r['engine']:>7}: answered {r['seeds_answered']}/{len(res['seeds'])}, "
            f"median {r['median_s_to_answer']:.1f} s (each: {each})"
        )
    lines.append(f"ratio_of_medians: {res['ratio_of_medians']:.2f}")
    return "\n".join(lines)
