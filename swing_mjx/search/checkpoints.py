"""Checkpoints: one format and one resume rule for every search, a run's and a sweep group's.

A checkpoint is one `.npz`, written atomically: the strategy state's fields by name (a sweep's
with a leading axis of points), `hist` (the history), `config` (the TOML it was saved under) and
any extra arrays (a sweep's point labels). It resumes under a config that differs from its own
only in `RESUMABLE_KEYS` (`resume_differences`: the one resume rule). A restored state is
`placed` as a fresh one would be, so a resumed run compiles once.
"""

from __future__ import annotations

import csv
import dataclasses
from pathlib import Path
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .. import config, rundir
from ..measures import objectives
from ..physics import controls
from . import problem, strategies

HIST_COLS = ("generation", "best", "mean", "worst", "best_penalty", "best_gx", "elapsed_s")


CHECKPOINT = rundir.CHECKPOINT


class CheckpointError(config.OneLineError):
    """A checkpoint that does not belong to this run or is damaged; the message is one line."""


# keys a resumed run may change: the generation count (to extend a finished run), how often it
# checkpoints and when it counts as converged; every other key changes the search, so the
# checkpoint would not be its state
RESUMABLE_KEYS = (
    "optimiser.generations",
    "optimiser.checkpoint_every",
    "optimiser.plateau_generations",
    "optimiser.plateau_tolerance",
    "optimiser.restart_agree",  # the restarts' own tests read their state, which counts whatever
    "optimiser.restart_stood",  # these say (restarts.py)
)


def resume_differences(saved: config.Config, now: config.Config) -> list[str]:
    """The resume rule: the keys in which a checkpoint's config `saved` differs from this run's
    `now`, but for `RESUMABLE_KEYS`. Empty: the checkpoint is this run's state."""
    return [k for k in config.diff(saved, now) if k not in RESUMABLE_KEYS]


def save(path: Path, state, hist, cfg: config.Config, **extra: np.ndarray) -> None:
    """`state`'s fields by name, the history `hist`, the config as TOML and the `extra` arrays."""

    def write(tmp: Path) -> None:
        with open(tmp, "wb") as f:
            np.savez(
                f,
                **{k: np.asarray(v) for k, v in dataclasses.asdict(state).items()},
                hist=np.asarray(hist, float),
                config=np.asarray(config.to_toml(cfg)),
                **{k: np.asarray(v) for k, v in extra.items()},
            )

    rundir.write_atomic(path, write)


def read(path: Path, names: list[str], error: type[Exception] = CheckpointError, what: str = "checkpoint"):
    """The arrays `names` (and `hist`, `config`) of the checkpoint at `path`, with the config it was
    saved under; `error` naming the file if it is unreadable or lacks one of them."""
    names = [*names, "hist", "config"]
    try:
        with np.load(path, allow_pickle=False) as z:
            missing = [k for k in names if k not in z.files]
            if missing:
                raise error(f"{what} '{path}': no {', '.join(missing)} in it")
            arrays = {k: z[k] for k in names}
    except error:
        raise
    except Exception as e:  # a truncated, empty or damaged file: zip, CRC or format errors
        raise error(f"{what} '{path}': unreadable ({type(e).__name__}: {e})") from None
    try:
        saved = config.loads(str(arrays["config"]), f"{path}:config")
    except config.ConfigError as e:
        raise error(f"{what} '{path}': its config is unreadable ({e})") from None
    return arrays, saved


def load(path: Path, cfg: config.Config, strat: strategies.Strategy) -> tuple[Any, list[list[float]]]:
    """The strategy's state and history saved at `path`, verified against the run's config: readable,
    every field present with the population's shape, finite members within the bounds, a finite
    best at least the stored generation's best, at most `optimiser.generations` + 1 generations run, the
    history one row per generation, and the config it was saved under equal to `cfg` except for
    `RESUMABLE_KEYS`. Raises CheckpointError naming what differs. `strat`: the run's strategy."""
    a, saved = read(path, [f.name for f in dataclasses.fields(strat.state_type)])

    def bad(why: str) -> CheckpointError:
        return CheckpointError(f"checkpoint '{path}': {why}")

    differ = resume_differences(saved, cfg)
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


def placed(kern, state):
    """A restored state as the search's own steps return one: each field in the dtype the strategy's
    `init` gives it, replicated over the devices the population is sharded on. So a resumed run
    compiles its evaluation once, as a fresh run does, not again on the second generation."""
    opt = kern.prob.cfg.optimiser
    fresh = kern.fresh()
    sh = problem.population_sharding(int(opt.population), opt.devices)
    if sh is None or kern.points is not None:
        return jax.tree.map(lambda value, like: jnp.asarray(value, like.dtype), state, fresh)
    everywhere = jax.sharding.NamedSharding(sh.mesh, jax.sharding.PartitionSpec())

    def put(value, like):  # every process holds the checkpoint: each device takes the whole value
        value = np.asarray(value, like.dtype)
        return jax.make_array_from_callback(value.shape, everywhere, lambda index: value[index])

    return jax.tree.map(put, state, fresh)


class GroupCheckpointError(CheckpointError):
    """A group's checkpoint that does not belong to this group; the message is one line."""


def load_group(path: Path, kern) -> tuple[Any, list[list[list[float]]]]:
    """The state and each point's history saved at `path` by a group's search, checked against the
    kernel's config (the one resume rule, `resume_differences`), points and state's shapes."""
    labels = list(kern.points.labels)
    names = [f.name for f in dataclasses.fields(kern.strategy.state_type)]
    a, saved = read(path, [*names, "labels"], GroupCheckpointError, "sweep checkpoint")
    differ = resume_differences(saved, kern.prob.cfg)
    if differ or list(a["labels"]) != labels:
        why = f"{', '.join(differ)} differ" if differ else "its points differ"
        raise GroupCheckpointError(f"sweep checkpoint '{path}': saved under another sweep ({why})")
    fresh = kern.fresh()
    if any(a[k].shape != (len(labels), *getattr(fresh, k).shape) for k in names):
        raise GroupCheckpointError(f"sweep checkpoint '{path}': its state has other shapes than this group's")
    hist = a["hist"]  # (generations, points, columns), NaN where a point had stopped
    if hist.ndim != 3 or hist.shape[1:] != (len(labels), len(HIST_COLS)):
        raise GroupCheckpointError(
            f"sweep checkpoint '{path}': its history is not this version's (rerun the group)"
        )
    hists = [[list(row) for row in hist[:, r] if not np.isnan(row[0])] for r in range(len(labels))]
    return kern.strategy.state_type(**{k: jnp.asarray(a[k]) for k in names}), hists


def resume(path: Path, kern) -> tuple[Any, list[list[list[float]]]]:
    """The kernel's state, placed, and each search's history from the checkpoint at `path`."""
    if kern.points is None:
        state, hist = load(path, kern.prob.cfg, kern.strategy)
        hists = [hist]
    else:
        state, hists = load_group(path, kern)
    return placed(kern, state), hists


def save_search(path: Path, kern, state, hists: list[list]) -> None:
    """The kernel's checkpoint in the one format: a group's with its points' labels and its
    histories as (generations, points, columns), NaN after a point stopped."""
    if kern.points is None:
        save(path, state, hists[0], kern.prob.cfg)
        return
    rows = max(len(h) for h in hists)
    hist = np.full((rows, len(hists), len(HIST_COLS)), np.nan)
    for r, h in enumerate(hists):
        hist[: len(h), r] = h
    save(path, state, hist, kern.prob.cfg, labels=np.asarray(kern.points.labels))


def write_history(path: Path, hist: np.ndarray) -> None:
    def w(tmp: Path) -> None:
        with open(tmp, "w", newline="") as f:
            wr = csv.writer(f)
            wr.writerow(HIST_COLS)
            for r in hist:
                wr.writerow([int(r[0])] + [f"{x:.6g}" for x in r[1:]])

    rundir.write_atomic(path, w)
