"""One search for many sweep points: every point's population side by side, in the run's own loop.

A group of points (points.py) differs only in settings the engine can take per point: on MJX the
traced settings, each point's `simulate.Params` (one compiled evaluation for the group's R x P
members); on the C engine each point's own model. The group is one kernel (search/kernel.py) with
a leading axis of points, searched by the run loop that `optimise` uses (search/run.py), so every
strategy stops the same way in a sweep as in a run: each point on its own tests or the plateau
rule, frozen while the others go on, the group ending when every point has stopped or at the
budget. Every point draws the same random numbers (common random numbers): point i's search is
the one `optimise` would run on its config with the same seed and engine, and a point's result
does not depend on which other points share its group. The group's state and histories are
checkpointed every `optimiser.checkpoint_every` generations, so a killed sweep resumes inside a
group as well as between groups.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from ...physics import simulate
from ...search import kernel, problem, run


def group_kernel(
    prob: problem.Problem,
    bases: simulate.Params,
    labels: list[str],
    problems: tuple[problem.Problem, ...] = (),
    engine: str | None = None,
) -> kernel.Kernel:
    """The kernel of a group of `prob`'s points: `bases`, Params with a leading axis of R points
    (read by MJX), and `problems`, each point's own problem (read by the C engine)."""
    return kernel.build(prob, kernel.Points(tuple(labels), bases, tuple(problems)), engine)


def optimise_group(
    kern: kernel.Kernel, ckpt: Path | None = None, log: Callable[[str], None] = print
) -> list[run.SearchResult]:
    """Search every point of the group's kernel at once, resuming from `ckpt` where it exists;
    one result per point."""
    return run.search(kern, ckpt, resume=ckpt is not None and ckpt.exists(), log=log)
