"""When a search stops: its budget, the plateau rule (no gain above a tolerance over N generations)
or the strategy's own convergence tests (Hansen's for CMA-ES, the population's spread for the GA),
and the line that says which."""

from __future__ import annotations

from .. import config


def stopped_by(kern, state, hists: list[list]) -> list[str | None]:
    """What ends each of the kernel's searches (kernel.py) after this generation: the strategy's
    own test (`strategies.Strategy.stops`, the first that holds), else the plateau rule, else None;
    `hists` holds each search's history."""
    opt = kern.prob.cfg.optimiser
    return [
        t or ("plateau" if plateau(h, opt) is not None else None) for t, h in zip(kern.stops(state), hists)
    ]


def stop_line(name: str, generation: int, gens: int, hist: list, opt: config.Optimiser) -> str:
    if name == "plateau":
        return plateau_line(generation, gens, plateau(hist, opt), opt)
    return f"converged: the strategy's test {name} holds (strategies.py): stopping after generation {generation} of {gens}"


def stalled(best: list[float], n: int, tol: float) -> float | None:
    """The plateau rule on a best-so-far series (one entry a generation): its gain over the last `n`
    generations where that is no more than `tol`, else None (`n` 0: off; fewer than n + 1 entries:
    not yet met). The run's plateau and the polish's patience both read it."""
    if n <= 0 or len(best) <= n:
        return None
    gain = best[-1] - best[-1 - n]
    return gain if gain <= tol else None


def plateau(hist: list[list[float]], opt: config.Optimiser) -> float | None:
    """The best's gain over the last `plateau_generations` generations where that is no more than
    `plateau_tolerance` (the search has converged), else None (the rule is off or not yet met)."""
    n = int(opt.plateau_generations)
    return stalled([row[1] for row in hist[-1 - n :]], n, opt.plateau_tolerance)


def plateau_line(generation: int, gens: int, gain: float, opt: config.Optimiser) -> str:
    return (
        f"converged: the best gained {gain:.4g} over the last {opt.plateau_generations} generations "
        f"(optimiser.plateau_tolerance {opt.plateau_tolerance:g}): stopping after generation {generation} of {gens}"
    )
