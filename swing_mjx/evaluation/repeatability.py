"""How repeatable a swing is (beyond the paper): its fitness with one onset or duration moved by a
millisecond, each in turn, earlier and later.

No golfer repeats a swing's timing to the millisecond, and the paper's objective scores one
swing, so a search can end on a knife edge: an optimum of an earlier default lost 27 m/s of
fitness to `M_Wrist`'s onset moved by 1 ms (experiments/2026-12-23_timing_tolerance). Every report says so
in `timing_sensitivity`: the loss of fitness at the search's own step, on MuJoCo's C engine (what
the search ranks), of each searched onset and duration moved by `SHIFT_MS` either way (a move out
of the gene's search range left out), the worst of them and their median. It reads the swing
itself, whatever `optimiser.timing_jitter_ms` says.
"""

from __future__ import annotations

import numpy as np

from ..search import jitter, native_search, problem

SHIFT_MS = 1.0


def moved(prob: problem.Problem, member: np.ndarray, shift_ms: float) -> tuple[np.ndarray, list[tuple]]:
    """The member's copies with one searched timed gene moved by -shift_ms and +shift_ms each
    (M, n), and each copy's (gene, shift in ms)."""
    copies, labels = [], []
    for i in np.flatnonzero(jitter.timed_searched(prob.names, prob.lo, prob.hi)):
        name = prob.names[i]
        for shift in (-shift_ms, shift_ms):
            x = np.array(member, float)
            x[i] += shift / 1000.0
            if prob.lo[i] <= x[i] <= prob.hi[i]:
                copies.append(x)
                labels.append((name, shift))
    return np.asarray(copies).reshape(len(copies), len(member)), labels


def losses(fitness: float, moved_fitness: np.ndarray, labels: list[tuple], shift_ms: float) -> dict | None:
    """The report's `timing_sensitivity` from the swing's fitness and its moved copies'."""
    if not labels:
        return None
    loss = fitness - np.asarray(moved_fitness, float)
    worst = int(np.argmax(loss))
    return {
        "shift_ms": shift_ms,
        "fitness": float(fitness),
        "worst_loss": float(loss[worst]),
        "worst_gene": labels[worst][0],
        "worst_shift_ms": float(labels[worst][1]),
        "median_loss": float(np.median(loss)),
        "losses": {f"{g} {s:+g} ms": float(v) for (g, s), v in zip(labels, loss)},
    }


def timing_sensitivity(prob: problem.Problem, member: np.ndarray, shift_ms: float = SHIFT_MS) -> dict | None:
    """The report's `timing_sensitivity` of `member` (None where no timed gene is searched)."""
    copies, labels = moved(prob, member, shift_ms)
    if not labels:
        return None
    fitness = native_search.evaluate_each(prob, np.vstack([np.asarray(member, float)[None], copies]))[0]
    return losses(float(fitness[0]), fitness[1:], labels, shift_ms)
