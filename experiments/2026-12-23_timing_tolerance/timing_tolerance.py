"""How sharp is an optimum in time? Each gene of a swing moved by a few milliseconds, one at a time.

Usage: python timing_tolerance.py [--config CONFIG] [--genes GENES.jsonl] [--set KEY=VALUE ...]
           [--shifts-ms -5,-2,-1,1,2,5] [--tag T]

The swing is the config's own `[timing]`, or the `genes` of the first line of GENES.jsonl. Each
onset and duration is moved by each shift, the others held, and the swing re-simulated at the
search's own step on MuJoCo's C engine (what the search ranks). One JSON line per shifted swing:
the gene, the shift (ms), the fitness and its change, `Gx` and its change, the face angle at impact
(deg, open +) and the largest penalty; the first line is the unshifted swing. A shift that takes
a gene outside the search's range (a negative onset, say) is left out.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

from swing_mjx import config
from swing_mjx.evaluation import analysis
from swing_mjx.physics import controls
from swing_mjx.search import problem


def _genes(path: str | None) -> dict | None:
    if path is None:
        return None
    with open(path) as f:
        return json.loads(f.readline())["genes"]


def evaluate(prob: problem.Problem, member: np.ndarray) -> dict:
    """The member's fitness, `Gx`, face angle and largest penalty at the search's step."""
    genes = controls.unravel(prob.objective.controls, np.asarray(member))
    rep, fitness, _ = analysis.native_swing(prob, genes, prob.cfg, prob.setup.built)
    pen = rep.get("penalties") or {}
    worst = max(pen, key=pen.get) if pen else None
    hit = bool(rep.get("impact"))
    return {
        "fitness": float(fitness),
        "gx_mps": float(rep["clubhead_velocity_mps"][0]) if hit else None,
        "face_angle_deg": float(rep["face_angle_deg"]) if hit else None,
        "largest_penalty": worst,
        "largest_penalty_mps": float(pen[worst]) if worst else 0.0,
    }


def shifted(prob: problem.Problem, x0: np.ndarray, shifts_ms: list[float], tag: str):
    """Yield the unshifted swing's line, then one line per gene and shift."""
    base = evaluate(prob, x0)
    yield {"tag": tag, "gene": None, "shift_ms": 0.0} | base
    for i, name in enumerate(prob.names):
        for shift in shifts_ms:
            x = x0.copy()
            x[i] += shift / 1000.0
            if not prob.lo[i] <= x[i] <= prob.hi[i]:
                continue  # outside the search's own range: not a swing it could pick
            out = evaluate(prob, x)
            gain = {"fitness_change": out["fitness"] - base["fitness"]}
            if out["gx_mps"] is not None and base["gx_mps"] is not None:
                gain["gx_change"] = out["gx_mps"] - base["gx_mps"]
            yield {"tag": tag, "gene": name, "shift_ms": shift} | out | gain


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="configs/paper.toml")
    ap.add_argument("--genes", help="a JSON-lines file whose first line has `genes`")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--shifts-ms", default="-5,-2,-1,1,2,5", help="comma-separated shifts (ms)")
    ap.add_argument("--tag", default="")
    args = ap.parse_args(argv)
    prob = problem.make_problem(config.load(args.config, args.set))
    genes = _genes(args.genes)
    x0 = analysis.config_member(prob) if genes is None else np.array([float(genes[n]) for n in prob.names])
    for line in shifted(prob, x0, [float(s) for s in args.shifts_ms.split(",")], args.tag):
        print(json.dumps(line), flush=True)


if __name__ == "__main__":
    main()
