"""Optimisation runs: the GA over the batched simulation, with history, checkpoints and results.

`Problem` binds an objective (the paper's speed run, sec. 2.6, or its validation run, sec. 2.5) to
the compiled simulator: variables, bounds and one jit-compiled `evaluate(x) -> (fitness, extras)`
over a whole population. `optimise` runs the GA generation by generation (one compiled step),
prints one line per generation, checkpoints atomically every N generations and can resume from a
checkpoint to the same result as an uninterrupted run (each generation's key is
`fold_in(seed, generation)`).
"""

from __future__ import annotations

import csv
import dataclasses
import json
import os
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np

from . import kinematics, model, objectives, optimiser, report, simulate


@dataclass(frozen=True)
class Problem:
    cfg: dict
    sim: simulate.Simulator
    names: tuple[str, ...]
    lo: np.ndarray
    hi: np.ndarray
    ref: simulate.Ref
    golfer: kinematics.GolferFit | None
    evaluate: Callable  # (x (P, n), shaft Params) -> (fitness (P,), penalty total (P,), gx (P,))
    member: Callable  # (x (n,) or (P, n), base Params) -> (timing, Params)


def _names(objective: str) -> tuple[str, ...]:
    base = tuple(f"onset_{j}" for j in model.ARM_JOINTS) + tuple(f"duration_{j}" for j in model.ARM_JOINTS)
    return base + (("tm_scale", "omega_scale") if objective == "validate" else ())


def make_problem(cfg: dict, sim: simulate.Simulator | None = None) -> Problem:
    if sim is None:
        sim = simulate.make(model.build(cfg), cfg)
    opt = cfg["optimiser"]
    objective = opt["objective"]
    names = _names(objective)
    lo = [opt["onset_bounds"][0]] * 4 + [opt["duration_bounds"][0]] * 4
    hi = [opt["onset_bounds"][1]] * 4 + [opt["duration_bounds"][1]] * 4
    if objective == "validate":
        lo += [opt["tm_scale_bounds"][0], opt["omega_scale_bounds"][0]]
        hi += [opt["tm_scale_bounds"][1], opt["omega_scale_bounds"][1]]
    golfer = None
    ref = simulate.Ref.none(cfg["golfer"]["poly_degree"])
    if objective == "validate":
        golfer = kinematics.from_config(cfg)
        ref = simulate.Ref(coef=jnp.asarray(golfer.coef), t_end=jnp.asarray(golfer.t_end))
    pen = cfg["penalty"]

    def member(x, base: simulate.Params):
        """Timing and per-member Params; the shaft (and, for speed runs, the scales) from `base`."""
        p = simulate.broadcast(base, x.shape[:-1])
        if objective == "validate":
            p = dataclasses.replace(p, tm_scale=x[..., 8], omega_scale=x[..., 9])
        return x[..., :8], p

    def fitness(s: simulate.Summary, ball: jax.Array):
        f_speed, pens = objectives.speed_fitness(s, ball, pen)
        gx = jnp.where(s.impact, s.at_impact[simulate.COL["v_x"]], 0.0)
        if objective == "validate":
            rmse = jnp.sqrt(jnp.sum(s.sse) / jnp.maximum(3 * s.n_ref, 1))
            f = jnp.where(s.finite & jnp.isfinite(rmse), -rmse, objectives.WORST)
            return f, sum(pens.values()), gx
        return f_speed, sum(pens.values()), gx

    def evaluate(x, base: simulate.Params):
        timing, p = member(x, base)
        s = jax.vmap(sim.summary_fn, in_axes=(0, 0, None))(timing, p, ref)
        return jax.vmap(fitness)(s, jax.vmap(sim.ball_of)(p))

    return Problem(
        cfg=cfg,
        sim=sim,
        names=names,
        lo=np.asarray(lo),
        hi=np.asarray(hi),
        ref=ref,
        golfer=golfer,
        evaluate=evaluate,
        member=member,
    )


def ga_params(cfg: dict, prob: Problem) -> optimiser.GAParams:
    opt = cfg["optimiser"]
    return optimiser.GAParams(
        lo=jnp.asarray(prob.lo),
        hi=jnp.asarray(prob.hi),
        crossover_rate=jnp.asarray(opt["crossover_rate"]),
        mutation_rate=jnp.asarray(opt["mutation_rate"]),
        mutation_decay=jnp.asarray(opt["mutation_decay"]),
        generations=jnp.asarray(float(opt["generations"])),
        elite=int(opt["elite"]),
        tournament=int(opt["tournament"]),
    )


def population_sharding(pop: int):
    """Shard the population over the host's devices (one per core) when it divides evenly."""
    devs = jax.devices()
    if len(devs) < 2 or pop % len(devs):
        return None
    mesh = jax.sharding.Mesh(np.array(devs), ("pop",))
    return jax.sharding.NamedSharding(mesh, jax.sharding.PartitionSpec("pop"))


def make_steps(cfg: dict, prob: Problem) -> tuple[Callable, Callable]:
    """The GA's first evaluation and its generation step, each one jit-compiled function."""
    pop = int(cfg["optimiser"]["population"])
    gp = ga_params(cfg, prob)
    shard = population_sharding(pop)

    def evaluate(x, base):
        if shard is not None:
            x = jax.lax.with_sharding_constraint(x, shard)
        return prob.evaluate(x, base)

    @jax.jit
    def first(key, base):
        st = optimiser.init(key, gp, pop)
        f, pen, gx = evaluate(st.pop, base)
        return optimiser.tell(st, st.pop, f), f, pen, gx

    @jax.jit
    def step(key, st, base):
        x = optimiser.ask(key, st, gp)
        f, pen, gx = evaluate(x, base)
        return optimiser.tell(st, x, f), f, pen, gx

    return first, step


HIST_COLS = ("generation", "best", "mean", "worst", "best_penalty", "best_gx", "elapsed_s")


def _write_atomic(path: Path, write: Callable[[Path], None]) -> None:
    tmp = path.with_name(path.name + ".tmp")
    write(tmp)
    os.replace(tmp, path)


def _save_checkpoint(path: Path, state: optimiser.GAState, hist: list[list[float]]) -> None:
    def w(tmp: Path) -> None:
        with open(tmp, "wb") as f:
            np.savez(
                f,
                pop=np.asarray(state.pop),
                fit=np.asarray(state.fit),
                best_x=np.asarray(state.best_x),
                best_f=np.asarray(state.best_f),
                gen=np.asarray(state.gen),
                hist=np.asarray(hist, float),
            )

    _write_atomic(path, w)


def _load_checkpoint(path: Path) -> tuple[optimiser.GAState, list[list[float]]]:
    z = np.load(path)
    st = optimiser.GAState(
        pop=jnp.asarray(z["pop"]),
        fit=jnp.asarray(z["fit"]),
        best_x=jnp.asarray(z["best_x"]),
        best_f=jnp.asarray(z["best_f"]),
        gen=jnp.asarray(z["gen"]),
    )
    return st, [list(r) for r in z["hist"]]


def optimise(
    cfg: dict,
    out: Path | None = None,
    resume: bool = False,
    prob: Problem | None = None,
    log: Callable[[str], None] | None = None,
    stop_after: int | None = None,
    base: simulate.Params | None = None,
    step_fns: tuple | None = None,
) -> dict:
    """Run the GA; returns {'best_x', 'best_f', 'history', 'names', 'state'}.

    Checkpoints go under `out`. `base` sets the shaft (traced: a new shaft does not recompile);
    `step_fns` reuses the compiled functions of an earlier call (`make_steps`).
    """
    log = log or (lambda s: print(s, file=sys.stderr, flush=True))
    prob = prob or make_problem(cfg)
    opt = cfg["optimiser"]
    gens = int(opt["generations"])
    base = prob.sim.default_params if base is None else base
    first, step = step_fns or make_steps(cfg, prob)
    base_key = jax.random.PRNGKey(int(opt["seed"]))

    ckpt = out / "checkpoint.npz" if out is not None else None
    if out is not None:
        out.mkdir(parents=True, exist_ok=True)
    hist: list[list[float]] = []
    state = None
    if resume and ckpt is not None and ckpt.exists():
        state, hist = _load_checkpoint(ckpt)
        log(f"resuming from {ckpt} at generation {int(state.gen)}")
    t0 = time.time() - (hist[-1][-1] if hist else 0.0)
    t_start = time.time()
    g0 = int(state.gen) if state is not None else 0
    for g in range(g0, gens + 1):
        key = jax.random.fold_in(base_key, g)
        if g == 0:
            state, f, pen, gx = first(key, base)
        else:
            state, f, pen, gx = step(key, state, base)
        f = np.asarray(f)
        ok = f > objectives.WORST / 2
        i = int(np.argmax(f))
        best = float(state.best_f)
        row = [
            g,
            best,
            float(f[ok].mean()) if ok.any() else np.nan,
            float(f[ok].min()) if ok.any() else np.nan,
            float(np.asarray(pen)[i]),
            float(np.asarray(gx)[i]),
            time.time() - t0,
        ]
        hist.append(row)
        done = g - g0 + 1
        left = (time.time() - t_start) / done * (gens - g)
        unit = "m/s" if opt["objective"] == "speed" else "(-RMSE deg)"
        log(
            f"gen {g:4d}/{gens}  best {best:8.3f} {unit}  gen-best Gx {row[5]:6.2f}  mean {row[2]:9.3f}  "
            f"elapsed {row[-1]:6.1f}s  ~{left:5.0f}s left"
        )
        if ckpt is not None and (g % int(opt["checkpoint_every"]) == 0 or g == gens):
            _save_checkpoint(ckpt, state, hist)
        if stop_after is not None and g >= stop_after:
            break
    return {
        "best_x": np.asarray(state.best_x),
        "best_f": float(state.best_f),
        "history": np.asarray(hist),
        "names": prob.names,
        "state": state,
    }


def write_history(path: Path, hist: np.ndarray) -> None:
    def w(tmp: Path) -> None:
        with open(tmp, "w", newline="") as f:
            wr = csv.writer(f)
            wr.writerow(HIST_COLS)
            for r in hist:
                wr.writerow([int(r[0])] + [f"{x:.6g}" for x in r[1:]])

    _write_atomic(path, w)


def evaluate_member(
    prob: Problem, x: np.ndarray, base: simulate.Params | None = None
) -> tuple[simulate.Summary, dict, float]:
    """Full report of one member (its summary, report dict and fitness)."""
    timing, p = prob.member(jnp.asarray(x), prob.sim.default_params if base is None else base)
    s = prob.sim.summary(timing, p, prob.ref)
    r, f = summary_report(prob.cfg, s, prob.sim.ball_of(p))
    return s, r, f


def summary_report(cfg: dict, s: simulate.Summary, ball) -> tuple[dict, float]:
    """The report dict and speed fitness of one streamed summary (plus RMSE for validation)."""
    f, pens = objectives.speed_fitness(s, ball, cfg["penalty"])
    r = report.swing_report(s, float(f), {k: float(v) for k, v in pens.items()})
    if cfg["optimiser"]["objective"] == "validate":
        rmse = np.sqrt(np.asarray(s.sse) / max(int(s.n_ref), 1))
        r["rmse_deg"] = {"torso": float(rmse[0]), "arm": float(rmse[1]), "club": float(rmse[2])}
    return r, float(f)


def save_json(path: Path, obj: dict) -> None:
    _write_atomic(path, lambda tmp: tmp.write_text(json.dumps(obj, indent=2, default=float)))
