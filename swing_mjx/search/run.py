"""Optimisation runs: the GA over the batched simulation, with history, checkpoints and results.

A `Problem` binds the registered objective (objectives.py: the paper's speed run, sec. 2.6, or its
validation run, sec. 2.5) to the simulation setup: its genes, bounds and golfer reference.
`evaluate(prob, x, base)` scores a whole population (vectors `x`, one row per member); callers
`jit` it with the problem static. `optimise` runs the search strategy (strategies.py: the paper's
GA by default) generation by generation (one compiled
step), prints one line per generation, checkpoints atomically every N generations and can resume
from a checkpoint to the same result as an uninterrupted run (each generation's key is
`fold_in(seed, generation)`).
"""

from __future__ import annotations

import csv
import dataclasses
import functools
import os
import signal
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .. import config, distributed
from ..measures import kinematics, objectives
from ..outputs import report
from ..physics import controls, lowering, model, simulate
from . import optimiser, strategies


@dataclass(frozen=True, eq=False)
class Problem:
    """What a run optimises; hashed by identity, so it is a static argument of jitted functions."""

    cfg: config.Config
    setup: simulate.Setup
    objective: objectives.Objective
    names: tuple[str, ...]
    lo: np.ndarray
    hi: np.ndarray
    ref: simulate.Ref
    golfer: kinematics.GolferFit | None
    default_params: simulate.Params


def make_problem(cfg: config.Config, su: simulate.Setup | None = None) -> Problem:
    obj = objectives.get(cfg.optimiser.objective)
    su = su or simulate.setup(model.build(cfg), cfg)
    golfer = kinematics.from_config(cfg.golfer) if obj.uses_golfer else None
    ref = simulate.Ref.none(cfg.golfer.poly_degree)
    if golfer is not None:
        ref = simulate.Ref(coef=jnp.asarray(golfer.coef), t_end=jnp.asarray(golfer.t_end))
    lo, hi = controls.bounds(obj.controls, cfg.optimiser)
    return Problem(
        cfg=cfg,
        setup=su,
        objective=obj,
        names=controls.names(obj.controls),
        lo=lo,
        hi=hi,
        ref=ref,
        golfer=golfer,
        default_params=simulate.default_params(su.built, cfg.timing),
    )


def member(prob: Problem, x: jax.Array, base: simulate.Params) -> tuple[controls.Timing, simulate.Params]:
    """The muscles' timing and per-member Params of vectors `x` (..., n); genes that name a Params
    field (the validation scales) override `base`, the rest of `base` (shaft, geometry) is shared."""
    timing, overrides = controls.split(controls.unravel(prob.objective.controls, x))
    return timing, dataclasses.replace(simulate.broadcast(base, x.shape[:-1]), **overrides)


def evaluate(prob: Problem, x: jax.Array, base: simulate.Params) -> tuple[jax.Array, jax.Array, jax.Array]:
    """Fitness, total penalty (m/s) and Gx (m/s) of a population `x` (P, n) sharing `base`: the
    shared model's constants are computed once for the population, not once per member."""
    return jax.vmap(functools.partial(evaluate_one, prob), in_axes=(0, None))(x, base)


def evaluate_members(
    prob: Problem, x: jax.Array, base: simulate.Params
) -> tuple[jax.Array, jax.Array, jax.Array]:
    """`evaluate` with a Params per member (`base` with the leading P of `x`): the populations of
    many sweep points flattened into one (sweeps/search.py)."""
    return jax.vmap(functools.partial(evaluate_one, prob))(x, base)


def evaluate_one(
    prob: Problem, x: jax.Array, base: simulate.Params
) -> tuple[jax.Array, jax.Array, jax.Array]:
    """Fitness, total penalty and Gx of one member `x` (n,) with Params `base`."""
    timing, p = member(prob, x, base)
    s = simulate.summary(prob.setup, timing, p, prob.ref)
    return scored_summary(prob, s, simulate.ball_of(prob.setup, p))


def scored_summary(prob: Problem, s: simulate.Summary, ball: jax.Array) -> tuple[jax.Array, ...]:
    """Fitness, total penalty (m/s) and Gx (m/s) of one swing's summary (either engine's)."""
    pen = prob.cfg.penalty
    total = sum(objectives.penalties(s, ball, pen).values())
    return objectives.score(prob.objective, s, ball, pen, prob.cfg.ball), total, objectives.gx(s)


# "auto": the whole evaluation measured 0.88x as fast with it at 128 members per device (fixed
# scan), the GA step at 256 per device 1.02x against the old scan (1.2x against the stop rule's
# loop without it), 1.29x at 512 per device (docs/performance.md)
LOWERING_MIN_PER_DEVICE = 256


def lowered(sim: config.Sim, pop: int, devices: int = 0) -> bool:
    """Whether the batched evaluation of `pop` members runs through the CPU lowering (config
    `sim.lowering`; "auto": on CPU, with enough members per device for it to pay)."""
    if sim.lowering != "auto":
        return sim.lowering == "on"
    per_device = pop / max(len(jax.devices()[: devices or None]), 1)
    return lowering.lowering_enabled() and per_device >= LOWERING_MIN_PER_DEVICE


def batch_evaluate(prob: Problem, pop: int, devices: int = 0) -> Callable:
    """`evaluate` of `prob` as a function of (x, base) for `pop` members: the population sharded
    over the host's devices where it divides evenly, through the CPU lowering where it is on.
    Callers jit it."""

    def scored(x, base):
        s = population_sharding(x.shape[0], devices)
        if s is not None:
            x = jax.lax.with_sharding_constraint(x, s)
        return evaluate(prob, x, base)

    return lowering.rewrite(scored) if lowered(prob.cfg.sim, pop, devices) else scored


summary_jit = jax.jit(simulate.summary, static_argnums=0)
trajectory_jit = jax.jit(simulate.trajectory, static_argnums=0)


def ga_params(prob: Problem) -> optimiser.GAParams:
    """The paper's GA's parameters for this problem (the geometry search and the bench use the GA)."""
    return strategies.STRATEGIES["ga"].make_params(prob.cfg.optimiser, prob.lo, prob.hi)


def population_sharding(pop: int, devices: int = 0):
    """Shard the population over the devices (one per core of every process of a distributed run;
    the first `devices` if > 0) when it divides evenly."""
    devs = jax.devices()[: devices or None]
    if len(devs) < 2 or pop % len(devs):
        return None
    mesh = jax.sharding.Mesh(np.array(devs), ("pop",))
    return jax.sharding.NamedSharding(mesh, jax.sharding.PartitionSpec("pop"))


def make_steps(prob: Problem, evaluate: Callable | None = None) -> tuple[Callable, Callable]:
    """The strategy's (`optimiser.strategy`) first evaluation and its generation step:
    `first(key, base)`, `step(key, state, base)`. On MJX (`evaluate` None) both end in the same
    jit-compiled evaluate-and-tell (the simulation compiles once); a host `evaluate(x) -> (fitness,
    penalty, Gx)` (native_search.py: the C engine) is called between the jitted strategy's steps
    instead, and `base` is not read. Drawing the first population and asking for the next are
    small functions of their own."""
    opt = prob.cfg.optimiser
    pop = int(opt.population)
    strat = strategies.get(opt.strategy)
    gp = strat.make_params(opt, prob.lo, prob.hi)
    sh = population_sharding(pop, opt.devices)
    # results replicated to every device: every process (distributed.py) holds the whole GA state
    rep = None if sh is None else jax.sharding.NamedSharding(sh.mesh, jax.sharding.PartitionSpec())

    if evaluate is None:
        scored = batch_evaluate(prob, pop, opt.devices)

        @functools.partial(jax.jit, out_shardings=rep)
        def evaluate_tell(st, x, base):
            f, pen, gx = scored(x, base)
            return strat.tell(st, x, f, gp), f, pen, gx

    else:
        tell = jax.jit(lambda st, x, f: strat.tell(st, x, f, gp), out_shardings=rep)

        def evaluate_tell(st, x, _base):
            f, pen, gx = evaluate(np.asarray(x))
            return tell(st, x, jnp.asarray(f, x.dtype)), f, pen, gx

    init = jax.jit(lambda key: strat.init(key, gp, pop), out_shardings=rep)
    ask = jax.jit(lambda key, st: strat.ask(key, st, gp), out_shardings=rep)

    def first(key, base):
        st = init(key)
        return evaluate_tell(st, st.pop, base)

    def step(key, st, base):
        return evaluate_tell(st, ask(key, st), base)

    return first, step


HIST_COLS = ("generation", "best", "mean", "worst", "best_penalty", "best_gx", "elapsed_s")


class WriteError(Exception):
    """A run's file that could not be written (a full disk, a lost mount): one line; the file as it
    was before the write is intact."""


EXIT_WRITE_FAILED = 74  # sysexits' EX_IOERR: the run stopped because a file could not be written


def write_atomic(path: Path, write: Callable[[Path], None]) -> None:
    """`write(tmp)` then `tmp` renamed onto `path`, so `path` is the old file or the new one, never
    half of one. A failed write leaves `path` as it was and raises WriteError."""
    tmp = path.with_name(path.name + ".tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise WriteError(f"cannot write '{path}' ({e.strerror or e})") from None


CHECKPOINT = "checkpoint.npz"
# XLA's buffers for one member's batched evaluation: 11.4 KB (compiled memory analysis of the
# evaluation at P = 64 and 256 on CPU, 2026-12-16), rounded up
BYTES_PER_MEMBER = 12_000


class ResourceError(ValueError):
    """A run this machine cannot hold; the message is one line with the estimate."""


def available_memory() -> int:
    """Bytes the evaluation can use: the accelerators' memory, or the host's available memory."""
    dev = jax.local_devices()
    stats = dev[0].memory_stats() if dev[0].platform != "cpu" else None
    if stats and "bytes_limit" in stats:
        return int(stats["bytes_limit"]) * len(dev)
    try:
        with open("/proc/meminfo") as f:
            info = dict(line.split(":", 1) for line in f)
        return int(info["MemAvailable"].split()[0]) * 1024
    except (OSError, KeyError, ValueError):
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def check_memory(pop: int, available: int | None = None) -> int:
    """The estimated bytes for a population of `pop`; ResourceError if more than is available."""
    need = pop * BYTES_PER_MEMBER // jax.process_count()  # each process holds its shard
    have = available_memory() if available is None else available
    if need > have:
        raise ResourceError(
            f"population {pop}: needs about {need / 2**30:.1f} GiB ({BYTES_PER_MEMBER // 1000} KB a member), "
            f"{have / 2**30:.1f} GiB available"
        )
    return need


class CheckpointError(ValueError):
    """A checkpoint that does not belong to this run or is damaged; the message is one line."""


# keys a resumed run may change: the generation count (to extend a finished run), how often it
# checkpoints and when it counts as converged; every other key changes the search, so the
# checkpoint would not be its state
RESUMABLE_KEYS = (
    "optimiser.generations",
    "optimiser.checkpoint_every",
    "optimiser.plateau_generations",
    "optimiser.plateau_tolerance",
)


def _save_checkpoint(path: Path, state, hist: list[list[float]], cfg: config.Config) -> None:
    def w(tmp: Path) -> None:
        with open(tmp, "wb") as f:
            np.savez(
                f,
                **{k: np.asarray(v) for k, v in dataclasses.asdict(state).items()},
                hist=np.asarray(hist, float),
                config=np.asarray(config.to_toml(cfg)),
            )

    write_atomic(path, w)


def load_checkpoint(path: Path, cfg: config.Config) -> tuple[Any, list[list[float]]]:
    """The strategy's state and history saved at `path`, verified against the run's config: readable,
    every field present with the population's shape, finite members within the bounds, a finite
    best at least the stored generation's best, at most `optimiser.generations` + 1 generations run, the
    history one row per generation, and the config it was saved under equal to `cfg` except for
    `RESUMABLE_KEYS`. Raises CheckpointError naming what differs."""
    strat = strategies.get(cfg.optimiser.strategy)
    names = [f.name for f in dataclasses.fields(strat.state_type)] + ["hist", "config"]
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in names if k not in z.files]
            if missing:
                raise CheckpointError(f"checkpoint '{path}': no {', '.join(missing)} in it")
            a = {k: z[k] for k in names}
    except CheckpointError:
        raise
    except Exception as e:  # a truncated, empty or damaged file: zip, CRC or format errors
        raise CheckpointError(f"checkpoint '{path}': unreadable ({type(e).__name__}: {e})") from None

    def bad(why: str) -> CheckpointError:
        return CheckpointError(f"checkpoint '{path}': {why}")

    try:
        saved = config.loads(str(a["config"]), f"{path}:config")
    except config.ConfigError as e:
        raise bad(f"its config is unreadable ({e})") from None
    differ = [k for k in config.diff(saved, cfg) if k not in RESUMABLE_KEYS]
    if differ:
        raise bad(f"saved under a different config: {', '.join(differ)} differ")
    obj = objectives.get(cfg.optimiser.objective)
    lo, hi = controls.bounds(obj.controls, cfg.optimiser)
    n = len(lo)
    shapes = strat.shapes(cfg.optimiser, n)
    for k, shape in shapes.items():
        if a[k].shape != shape:
            raise bad(f"'{k}' has shape {a[k].shape}, this run needs {shape}")
    gen, gens = a["gen"], int(cfg.optimiser.generations)
    if gen.dtype.kind not in "iu" or not 1 <= int(gen) <= gens + 1:
        raise bad(f"it has run {gen} generations, outside 1..{gens + 1} (optimiser.generations {gens})")
    tol = 1e-6 * (hi - lo)
    for k in ("pop", "best_x"):
        x = a[k]
        if not np.all(np.isfinite(x)) or np.any(x < lo - tol) or np.any(x > hi + tol):
            raise bad(f"'{k}' holds non-finite values or values outside the bounds")
    fit, best_f = a["fit"], a["best_f"]
    if np.any(np.isnan(fit) | (fit == np.inf)) or not np.isfinite(best_f) or best_f < fit.max():
        raise bad(f"fitness values are non-finite or the best ({best_f}) is below a member's ({fit.max()})")
    hist = a["hist"]
    if hist.shape != (int(gen), len(HIST_COLS)):
        raise bad(
            f"history has shape {hist.shape}, {int(gen)} generations need ({int(gen)}, {len(HIST_COLS)})"
        )
    for k in set(shapes) - {"pop", "fit", "best_x", "best_f", "gen"}:
        # -inf: "none yet" (a CMA-ES's history before it has one)
        if np.any(np.isnan(a[k]) | (a[k] == np.inf)):
            raise bad(f"'{k}' holds NaN or +inf values")
    state = strat.state_type(**{k: jnp.asarray(a[k]) for k in shapes})
    return state, [list(r) for r in hist]


def _history_row(g: int, state, f, pen, gx, elapsed: float) -> list[float]:
    f = np.asarray(f)
    ok = f > objectives.WORST / 2
    i = int(np.argmax(f))
    return [
        g,
        float(state.best_f),
        float(f[ok].mean()) if ok.any() else np.nan,
        float(f[ok].min()) if ok.any() else np.nan,
        float(np.asarray(pen)[i]),
        float(np.asarray(gx)[i]),
        elapsed,
    ]


@dataclass
class _Loop:
    """What every generation of one `optimise` call shares."""

    prob: Problem
    gens: int
    g0: int
    key: jax.Array
    base: simulate.Params
    first: Callable
    step: Callable
    cold: bool  # the functions compile in this call
    t0: float
    log: Callable[[str], None]
    hist: list
    timed: list  # durations of generations that compiled nothing (for time left)


def stop_test(prob: Problem) -> Callable[[Any], str | None]:
    """The name of the first of the strategy's own convergence tests (`strategies.Strategy.stops`)
    that holds for a state, or None."""
    opt = prob.cfg.optimiser
    strat = strategies.get(opt.strategy)
    gp = strat.make_params(opt, prob.lo, prob.hi)
    fired = jax.jit(lambda st: strat.stops(st, gp))

    def first(state) -> str | None:
        hits = np.asarray(fired(state))
        return strat.tests[int(np.argmax(hits))] if hits.any() else None

    return first


def _stopped_by(prob: Problem, test: Callable, state, hist: list) -> str | None:
    """What ends the run after this generation: the strategy's own test, else the plateau rule."""
    return test(state) or ("plateau" if plateau(hist, prob.cfg.optimiser) is not None else None)


def _stop_line(name: str, g: int, gens: int, hist: list, opt: config.Optimiser) -> str:
    if name == "plateau":
        return _plateau_line(g, gens, plateau(hist, opt), opt)
    return f"converged: the strategy's test {name} holds (strategies.py): stopping after generation {g} of {gens}"


def _start(prob: Problem, ckpt: Path | None, log: Callable[[str], None], test: Callable) -> tuple:
    """The state, history and first generation to run: afresh, or from the checkpoint `ckpt`
    (past the last generation where it has run them all or has converged by `test`,
    `stop_test`'s)."""
    if ckpt is None or not ckpt.exists():
        return None, [], 0
    opt = prob.cfg.optimiser
    gens = int(opt.generations)
    state, hist = load_checkpoint(ckpt, prob.cfg)
    state = placed(prob, state)
    log(f"resuming from {ckpt} at generation {int(state.gen)}")
    g0 = int(state.gen)
    if g0 > gens:
        log(f"the checkpoint has run all {gens} generations: nothing left to run")
    elif (name := _stopped_by(prob, test, state, hist)) is not None:
        log(_stop_line(name, g0 - 1, gens, hist, opt) + ": nothing left to run")
        g0 = gens + 1
    return state, hist, g0


def placed(prob: Problem, state):
    """A restored state as the search's own steps return one: each field in the dtype the strategy's
    `init` gives it, replicated over the devices the population is sharded on. So a resumed run
    compiles its evaluation once, as a fresh run does, not again on the second generation."""
    opt = prob.cfg.optimiser
    strat = strategies.get(opt.strategy)
    gp = strat.make_params(opt, prob.lo, prob.hi)
    fresh = jax.eval_shape(lambda key: strat.init(key, gp, int(opt.population)), jax.random.PRNGKey(0))
    sh = population_sharding(int(opt.population), opt.devices)
    if sh is None:
        return jax.tree.map(lambda value, like: jnp.asarray(value, like.dtype), state, fresh)
    everywhere = jax.sharding.NamedSharding(sh.mesh, jax.sharding.PartitionSpec())

    def put(value, like):  # every process holds the checkpoint: each device takes the whole value
        value = np.asarray(value, like.dtype)
        return jax.make_array_from_callback(value.shape, everywhere, lambda index: value[index])

    return jax.tree.map(put, state, fresh)


def _generation(lp: _Loop, g: int, state):
    """One generation: evaluate and tell (the first compiles), its history row and progress line."""
    key = jax.random.fold_in(lp.key, g)
    if g == lp.g0 and lp.cold:
        lp.log(f"gen {g:4d}/{lp.gens}  compiling the evaluation (once a run) ...")
    t_gen = time.time()
    state, f, pen, gx = lp.first(key, lp.base) if g == 0 else lp.step(key, state, lp.base)
    row = _history_row(g, state, f, pen, gx, time.time() - lp.t0)
    # the first generation of a (re)start compiles the evaluation, the second the GA's small steps
    # around it (a fresh run's first `step`): neither says how long the rest will take
    if not (lp.cold and g <= lp.g0 + 1):
        lp.timed.append(time.time() - t_gen)
    lp.hist.append(row)
    lp.log(_progress(g, lp.gens, row, lp.prob.objective.unit, lp.timed))
    return state


def plateau(hist: list[list[float]], opt: config.Optimiser) -> float | None:
    """The best's gain over the last `plateau_generations` generations where that is no more than
    `plateau_tolerance` (the search has converged), else None (the rule is off or not yet met)."""
    n = int(opt.plateau_generations)
    if n <= 0 or len(hist) <= n:
        return None
    gain = hist[-1][1] - hist[-1 - n][1]
    return gain if gain <= opt.plateau_tolerance else None


def _plateau_line(g: int, gens: int, gain: float, opt: config.Optimiser) -> str:
    return (
        f"converged: the best gained {gain:.4g} over the last {opt.plateau_generations} generations "
        f"(optimiser.plateau_tolerance {opt.plateau_tolerance:g}): stopping after generation {g} of {gens}"
    )


def _progress(g: int, gens: int, row: list[float], unit: str, timed: list[float]) -> str:
    """One generation's line; the time left from the generations that compiled nothing."""
    left = f"~{np.median(timed) * (gens - g):5.0f}s left" if timed else "time left after the next one"
    return (
        f"gen {g:4d}/{gens}  best {row[1]:8.3f} ({unit})  gen-best Gx {row[5]:6.2f}  "
        f"mean {row[2]:9.3f}  elapsed {row[-1]:6.1f}s  {left}"
    )


EXIT_INTERRUPTED = 75  # a run stopped by SIGTERM/SIGINT after checkpointing (sysexits' EX_TEMPFAIL)


class Interrupted(Exception):
    """A run stopped on a signal after its generation `gen` (`writing`: while its results were
    written, the search done), its checkpoint written."""

    def __init__(self, gen: int, signame: str, checkpoint: Path | None, writing: bool = False):
        self.when = f"while writing the results of generation {gen}" if writing else f"after generation {gen}"
        super().__init__(f"{signame} {self.when}")
        self.gen, self.signame, self.checkpoint = gen, signame, checkpoint


class Signals:
    """SIGTERM (a cluster's notice before it kills a job; SLURM: `--signal`) and SIGINT, caught for
    the life of a checkpointed run: the generation in hand finishes, then the run stops. With
    `writing` (the generation the search ended on), for the writing of its results: the signal
    raises `Interrupted` at once, so no file after it is written and `best.json` (written last)
    is not there to make the run look finished."""

    def __init__(self, active: bool, writing: int | None = None, checkpoint: Path | None = None):
        self.active = active and threading.current_thread() is threading.main_thread()
        self.got: str | None = None
        self.old: dict = {}
        self.writing, self.checkpoint = writing, checkpoint

    def __enter__(self) -> Signals:
        if self.active:
            for sig in (signal.SIGTERM, signal.SIGINT):
                self.old[sig] = signal.signal(sig, self._catch)
        return self

    def _catch(self, signum, _frame) -> None:
        self.got = self.got or signal.Signals(signum).name
        if self.writing is not None:
            raise Interrupted(self.writing, self.got, self.checkpoint, writing=True)

    def __exit__(self, *exc) -> None:
        for sig, h in self.old.items():
            signal.signal(sig, h)


def _generations(
    lp: _Loop, state, ckpt: Path | None, write: bool, stop_after: int | None, test: Callable
) -> tuple[Any, str]:
    """Generations `lp.g0`.. until the budget, a convergence test (`test`, `stop_test`'s) or
    `stop_after`, checkpointed to `ckpt` where `write`; the last state and what ended the run."""
    prob, gens, hist, log = lp.prob, lp.gens, lp.hist, lp.log
    opt = prob.cfg.optimiser
    with Signals(ckpt is not None) as sig:
        for g in range(lp.g0, gens + 1):
            state = _generation(lp, g, state)
            stop = not distributed.agree(sig.got is None)  # any process signalled: all stop here
            # the same state and history in every process: the same decision
            converged = _stopped_by(prob, test, state, hist)
            if converged is not None and g < gens:
                log(_stop_line(converged, g, gens, hist, opt))
            last = g == gens or converged is not None
            if ckpt is not None and write and (g % int(opt.checkpoint_every) == 0 or last or stop):
                _save_checkpoint(ckpt, state, hist, prob.cfg)
            if stop and not last:
                raise Interrupted(g, sig.got or "a signal to another process", ckpt)
            if converged is not None and g < gens:
                return state, converged
            if stop_after is not None and g >= stop_after:
                break
    if lp.g0 > gens and hist:  # resumed a finished run: what ended it then
        return state, _stopped_by(prob, test, state, hist) or "generations"
    return state, "generations"


def optimise(
    prob: Problem,
    out: Path | None = None,
    resume: bool = False,
    log: Callable[[str], None] | None = None,
    stop_after: int | None = None,
    base: simulate.Params | None = None,
    step_fns: tuple | None = None,
    write: bool = True,
    cold: bool | None = None,
) -> dict:
    """Run the search; returns {'best_x', 'best_f', 'history', 'names', 'state', 'stopped'}
    ('stopped': "generations", "plateau" or the name of the strategy's test that ended it).

    Checkpoints go under `out` (resume reads them; `write=False`: read, never written, as in every
    process of a distributed run but the first). `base` sets the shaft (traced: a new shaft does
    not recompile); `step_fns` reuses the compiled functions of an earlier call (`make_steps`), or
    gives another engine's (engines.py; `cold`: they compile in this call, as MJX's do without).
    With `out`, SIGTERM or SIGINT ends the run after the generation in hand, checkpointed, with
    `Interrupted`; in a distributed run every process stops after the same generation when any
    of them got the signal.
    """
    log = log or (lambda s: print(s, file=sys.stderr, flush=True))
    opt = prob.cfg.optimiser
    gens = int(opt.generations)
    base = prob.default_params if base is None else base
    first, step = step_fns or make_steps(prob)
    base_key = jax.random.PRNGKey(int(opt.seed))
    ckpt = out / CHECKPOINT if out is not None else None
    if out is not None and write:
        out.mkdir(parents=True, exist_ok=True)
    test = stop_test(prob)
    state, hist, g0 = _start(prob, ckpt if resume else None, log, test)
    t0 = time.time() - (hist[-1][-1] if hist else 0.0)
    cold = step_fns is None if cold is None else cold
    lp = _Loop(prob, gens, g0, base_key, base, first, step, cold, t0, log, hist, [])
    state, stopped = _generations(lp, state, ckpt, write, stop_after, test)
    return {
        "best_x": np.asarray(state.best_x),
        "best_f": float(state.best_f),
        "history": np.asarray(hist),
        "names": prob.names,
        "state": state,
        "stopped": stopped,
    }


def write_history(path: Path, hist: np.ndarray) -> None:
    def w(tmp: Path) -> None:
        with open(tmp, "w", newline="") as f:
            wr = csv.writer(f)
            wr.writerow(HIST_COLS)
            for r in hist:
                wr.writerow([int(r[0])] + [f"{x:.6g}" for x in r[1:]])

    write_atomic(path, w)


def summary_report(
    obj: objectives.Objective,
    pen: config.Penalty,
    s: simulate.Summary,
    ball: jax.Array,
    bc: config.Ball | None = None,
) -> tuple[dict, float]:
    """The report dict and the objective's fitness of one streamed summary (`bc`: the ball's
    settings, for an objective of its flight)."""
    f = float(objectives.score(obj, s, ball, pen, bc))
    pens = {k: float(v) for k, v in objectives.penalties(s, ball, pen).items()} if obj.penalised else None
    r = report.swing_report(s, f, pens, np.asarray(ball), pen.miss_tolerance)
    r["objective"] = obj.name
    if obj.extra is not None:
        r.update(obj.extra(s, bc))
    return r, f


def evaluate_member(
    prob: Problem, x: np.ndarray, base: simulate.Params | None = None
) -> tuple[simulate.Summary, dict, float]:
    """Full report of one member (its summary, report dict and fitness)."""
    timing, p = member(prob, jnp.asarray(x), prob.default_params if base is None else base)
    s = summary_jit(prob.setup, timing, p, prob.ref)
    r, f = summary_report(prob.objective, prob.cfg.penalty, s, simulate.ball_of(prob.setup, p), prob.cfg.ball)
    return s, r, f


def save_json(path: Path, obj: dict) -> None:
    write_atomic(path, lambda tmp: tmp.write_text(report.to_json(obj, indent=2)))
