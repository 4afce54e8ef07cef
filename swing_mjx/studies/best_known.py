"""The best-known optimum of the default problem, read from `best_known.json` beside this module.

A search "reaches the optimum" only against a value that was earned: the file keeps the genes of
the best swing any search here has found on `configs/paper.toml`'s problem, their fitness at the
search's step (`search_step`) and by the report (`sim.report_integrator` at `sim.report_dt`, C
engine), how the value was found and what it cost (`found`, `evaluations`, `date`, `commit`).
Both fitness values are those of the genes as stored (rounded), so anyone can re-evaluate them.

The file also keeps the keys that define the problem (`problem`: every config key but the
search's own settings, `PROBLEM_EXCLUDED`), so that a config whose physics, objective, penalties
or genes' bounds differ is never compared with it: `of(cfg)` is None there. A change of the
default's model therefore needs the optimum earned again (experiments/2026-12-22_best_known/), and
tests/studies/test_best_known.py fails until it is.

Not in MacKenzie & Sprigings (2009), who report one GA run's optimum.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .. import config
from ..measures import objectives

PATH = Path(__file__).with_name("best_known.json")

# what a search may change without changing the problem it solves
PROBLEM_EXCLUDED_SECTIONS = ("camera", "sweep", "timing")
PROBLEM_EXCLUDED_KEYS = ("sim.dt", "sim.integrator", "sim.stop_at_impact", "sim.chunk_steps", "sim.lowering")
PROBLEM_OPTIMISER_KEYS = (
    "objective",
    "onset_bounds",
    "onset_fixed",
    "duration_bounds",
    "duration_fixed",
    "tm_scale_bounds",
    "omega_scale_bounds",
)


@dataclass(frozen=True)
class BestKnown:
    config: str  # the config file whose problem this is the optimum of (repository path)
    search_step: dict[str, Any]  # {"integrator", "dt", "engine"}: the step `search_fitness` is at
    genes: dict[str, float]  # by gene name (problem.Problem.names)
    search_fitness: float  # m/s for the speed objective, at `search_step`
    report_fitness: float  # the report's re-simulation (RK4 at sim.report_dt, C engine)
    problem: dict[str, Any]  # dotted key -> value: the keys that define the problem
    found: str  # how it was found
    evaluations: int  # swings evaluated in all to find it
    date: str
    commit: str

    def genes_of(self, names: tuple[str, ...]) -> np.ndarray:
        """The genes in the order `names` (a problem's), a one-line ConfigError where one is missing."""
        missing = [n for n in names if n not in self.genes]
        if missing:
            raise config.ConfigError(f"the best-known optimum has no gene {', '.join(missing)}")
        return np.array([self.genes[n] for n in names], float)


def _plain(value: Any) -> Any:
    return [_plain(v) for v in value] if isinstance(value, (tuple, list)) else value


def problem_keys(cfg: config.Config) -> dict[str, Any]:
    """Every key of `cfg` that defines its problem (the model, the objective, the penalties, the
    report's step, the genes' bounds; the ball's only where the objective flies it, the golfer's
    only where it fits one), by dotted name, as JSON would hold it."""
    obj = objectives.get(cfg.optimiser.objective)
    excluded = (
        PROBLEM_EXCLUDED_SECTIONS
        + (() if obj.flight else ("ball",))
        + (() if obj.uses_golfer else ("golfer",))
    )
    out = {}
    for name, sec in config.sections(cfg).items():
        if name.split(".")[0] in excluded:
            continue
        for key in config.keys(sec):
            dotted = f"{name}.{key}"
            if dotted in PROBLEM_EXCLUDED_KEYS or (name == "optimiser" and key not in PROBLEM_OPTIMISER_KEYS):
                continue
            out[dotted] = _plain(getattr(sec, key))
    return out


def load(path: Path = PATH) -> BestKnown:
    """The best-known optimum stored at `path`."""
    try:
        raw = json.loads(Path(path).read_text())
        return BestKnown(**raw)
    except (OSError, ValueError, TypeError) as e:
        raise config.ConfigError(f"best-known optimum '{path}': cannot read ({e})") from None


def differences(cfg: config.Config, best: BestKnown) -> list[str]:
    """The problem's keys where `cfg` and the best-known optimum's problem differ."""
    mine = problem_keys(cfg)
    keys = sorted(set(mine) | set(best.problem))
    return [k for k in keys if mine.get(k) != best.problem.get(k)]


def of(cfg: config.Config, path: Path = PATH) -> BestKnown | None:
    """The best-known optimum of `cfg`'s problem, or None where its problem is another."""
    best = load(path)
    return None if differences(cfg, best) else best


def at_search_step(cfg: config.Config, path: Path = PATH) -> BestKnown | None:
    """The best-known optimum to compare `cfg`'s searches with: the file's where `cfg`'s problem is
    the file's and its step (`sim.integrator`, `sim.dt`) the file's search step (either engine:
    they agree to about 0.002 m/s); else None (another step ranks and scores otherwise)."""
    best = of(cfg, path)
    if best is None:
        return None
    same_step = (cfg.sim.integrator, cfg.sim.dt) == (best.search_step["integrator"], best.search_step["dt"])
    return best if same_step else None


def search_fitness_at(cfg: config.Config, path: Path = PATH) -> float | None:
    """`at_search_step`'s search fitness, or None."""
    best = at_search_step(cfg, path)
    return None if best is None else best.search_fitness


def standing(cfg: config.Config, fitness: float, path: Path = PATH) -> dict | None:
    """How a run's optimum (`fitness` at the search's step) stands against the best-known optimum
    of its problem, so that a run that ended in another basin says so (best.json's `best_known`):
    the file's search and report fitness, its date, and how far the run is `below` it. None where
    `at_search_step` has none, or where the fitness is a jittered mean (not the file's score)."""
    best = at_search_step(cfg, path)
    if best is None or cfg.optimiser.timing_jitter_ms > 0:
        return None
    return {
        "search_fitness": best.search_fitness,
        "report_fitness": best.report_fitness,
        "date": best.date,
        "below": best.search_fitness - fitness,
    }
