"""Replay stopping rules on the traces of trace.py: for each rule and seed, the generation it stops
after, the best at that generation against the whole budget's and the best known, and the time it
saves. A rule reads only the past, so its stop on a traced run is the stop a run with it makes.

    python experiments/2026-12-25_stop_rule/replay.py runs/stop_trace [--json replay.json]

Rules (each with the config's `restart_agree_tol`, 0.02 m/s, as the tolerance `tol`):
- `agree k`: k side-by-side searches ended within `tol` of the best (restarts.py's Agreement);
- `stood m`: m searches that began after the best last rose by more than `tol` have ended
  without raising it (the best has stood through m fresh independent searches);
- `plateau G`: the best rose by no more than `tol` over the last G generations (stopping.py).

The traces also give each converged search's end, so the chance that one fresh search lands within
0.1 m/s of the best known is measured, and with it the chance that `stood m` stops on a worse
optimum, were the searches independent: (1 - p)^m.
"""

from __future__ import annotations

import argparse
import gzip
import json
from pathlib import Path

import numpy as np

TOL = 0.02
WITHIN = 0.1  # m/s: "the answer", within 0.1 of the best known (which the 18/24 basin, 0.09-0.10 below it, can meet)
BASIN = 0.02  # m/s: the best known's own basin


def load(path: Path) -> list[dict]:
    """A trace, `seed_S.jsonl` or its compacted `seed_S.jsonl.gz` (trace.py)."""
    with gzip.open(path, "rt") if path.suffix == ".gz" else path.open() as fh:
        return [json.loads(line) for line in fh]


def seed_of(path: Path) -> int:
    return int(path.name.split(".")[0].split("_")[1])


def ends(trace: list[dict]) -> list[tuple[int, int, float]]:
    """Each converged search's (generation it ended after, generation it began at, its best), read
    from the groups' ages: a group whose age fell has restarted, its last best is the end."""
    out = []
    for a, b in zip(trace, trace[1:]):
        for k, (age0, age1) in enumerate(zip(a["age"], b["age"])):
            if age1 <= age0:
                out.append((b["gen"], a["gen"] - age0 + 1, a["search_best_f"][k]))
    return out


def stood_stop(trace: list[dict], m: int, tol: float = TOL) -> int | None:
    """The generation after which `stood m` holds, or None."""
    by_gen = {}
    for g, start, f in ends(trace):
        by_gen.setdefault(g, []).append((start, f))
    ref, rise, count = -np.inf, 0, 0
    for line in trace:
        g, best = line["gen"], line["best_f"]
        if best > ref + tol:
            ref, rise, count = best, g, 0
        count += sum(1 for start, _ in by_gen.get(g, []) if start > rise)
        if count >= m:
            return g
    return None


def agree_stop(trace: list[dict], k: int, tol: float = TOL) -> int | None:
    for line in trace:
        if np.isfinite(line["best_f"]) and sum(f >= line["best_f"] - tol for f in line["finals"]) >= k:
            return line["gen"]
    return None


def plateau_stop(trace: list[dict], n: int, tol: float = TOL) -> int | None:
    for a, b in zip(trace, trace[n:]):
        if b["best_f"] - a["best_f"] <= tol:
            return b["gen"]
    return None


RULES = {
    **{f"agree {k}": (lambda k: lambda t: agree_stop(t, k))(k) for k in (2, 3, 4)},
    **{f"stood {m}": (lambda m: lambda t: stood_stop(t, m))(m) for m in (4, 6, 8, 10, 12, 16)},
    **{f"plateau {n}": (lambda n: lambda t: plateau_stop(t, n))(n) for n in (100, 200, 300, 400)},
}


def replay(traces: dict[int, list[dict]], known: float) -> dict:
    rows = {}
    for name, rule in RULES.items():
        per = []
        for seed, tr in traces.items():
            g = rule(tr)
            at = tr[-1] if g is None else tr[g]
            per.append(
                {
                    "seed": seed,
                    "stop_gen": None if g is None else g,
                    "best_at_stop": at["best_f"],
                    "best_at_end": tr[-1]["best_f"],
                    "lost": tr[-1]["best_f"] - at["best_f"],
                    "answer": at["best_f"] >= known - WITHIN,
                    "basin": at["best_f"] >= known - BASIN,
                    "t_stop": at["t"],
                    "t_end": tr[-1]["t"],
                }
            )
        rows[name] = per
    return rows


def answer_gen(tr: list[dict], known: float, within: float = WITHIN) -> int | None:
    for line in tr:
        if line["best_f"] >= known - within:
            return line["gen"]
    return None


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("traces", type=Path, help="trace.py's --out folder")
    ap.add_argument(
        "--known", type=float, default=None, help="the best known's search fitness (default: the file's)"
    )
    ap.add_argument("--json", type=Path, help="write the replay here")
    a = ap.parse_args(argv)
    if a.known is None:
        from swing_mjx.studies import best_known

        a.known = float(best_known.load().search_fitness)
    traces = {seed_of(p): load(p) for p in sorted(a.traces.glob("seed_*.jsonl*"), key=seed_of)}
    traces = {s: t for s, t in traces.items() if t}
    all_ends = [f for tr in traces.values() for _, _, f in ends(tr)]
    p = float(np.mean([f >= a.known - WITHIN for f in all_ends])) if all_ends else float("nan")
    q = float(np.mean([f >= a.known - BASIN for f in all_ends])) if all_ends else float("nan")
    print(
        f"best known {a.known:.4f}; {len(traces)} seeds; {len(all_ends)} converged searches, "
        f"{p:.1%} of them within {WITHIN} of it, {q:.1%} within {BASIN}"
    )
    for s, tr in traces.items():
        g, b = answer_gen(tr, a.known), answer_gen(tr, a.known, BASIN)
        first = "never" if g is None else f"gen {g} ({tr[g]['t']:.0f} s of {tr[-1]['t']:.0f})"
        print(
            f"  seed {s}: {len(tr) - 1} generations, best {tr[-1]['best_f']:.4f}, within {WITHIN} first at "
            f"{first}, within {BASIN} {'never' if b is None else f'at gen {b}'}"
        )
    rows = replay(traces, a.known)
    print(
        f"\n{'rule':12s} {'seeds lost':>10s} {'answer':>7s} {'basin':>6s} {'median stop':>11s} "
        f"{'time saved':>10s}  stop gens"
    )
    for name, per in rows.items():
        lost = sum(r["lost"] > TOL for r in per)
        ans = sum(r["answer"] for r in per)
        basin = sum(r["basin"] for r in per)
        stops = [r["stop_gen"] if r["stop_gen"] is not None else len(traces[r["seed"]]) - 1 for r in per]
        saved = sum(r["t_end"] - r["t_stop"] for r in per) / max(sum(r["t_end"] for r in per), 1e-9)
        risk = f"  (1-p)^m {(1 - p) ** int(name.split()[1]):.2g}" if name.startswith("stood") else ""
        print(
            f"{name:12s} {lost:10d} {ans:4d}/{len(per):<2d} {basin:3d}/{len(per):<2d} {int(np.median(stops)):11d} {saved:10.0%}  {stops}{risk}"
        )
    if a.json:
        a.json.write_text(
            json.dumps({"known": a.known, "p_search_answer": p, "p_search_basin": q, "rules": rows}, indent=1)
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
