"""Which search step ranks swings as the report's RK4 does.

Usage: python experiments/2026-12-16_step_ranking/step_ranking.py [CONFIG] [--members 128] [--sigma 0.005] [--seed 0]
           [--out experiments/2026-12-16_step_ranking/step_ranking_2026-12-16.csv]   (prints a Markdown table)

The reports are re-simulated with RK4 on MuJoCo's C engine, so the search's step only has to *rank*
swings as that reference does. Two populations of the speed objective's genes: `random` (uniform in
the bounds: most miss the ball, so the no-impact and miss penalties order them) and `near` (the
config's timing, the default geometry's optimum, each gene moved by N(0, sigma), clipped to the
bounds: the region the search ends in). Every member is simulated on the C engine (float64; the MJX
search computes the same step in float32, equal to the C step within 0.05 deg over a swing:
tests/physics/test_physics.py) at each candidate step and at the reference (RK4, `sim.report_dt`), scored
with the config's objective, and compared: Spearman's rank correlation, how many of the reference's
top 10 are the candidate's top 10, the largest |dGx| over members that hit the ball, members that
diverged, and the regret: the reference fitness of the candidate's best member below the reference's
best. `seconds` is the C engine's wall time for the population (one thread), so the ratios between
rows are the steps' cost ratios. The stability limit of each integrator is the first step in a scan
on which the config's own swing goes non-finite.
"""

from __future__ import annotations

import argparse
import contextlib
import csv
import sys
import time

import numpy as np
from scipy.stats import spearmanr

with contextlib.redirect_stdout(sys.stderr):
    import jax
    import jax.numpy as jnp

    from swing_mjx import config
    from swing_mjx.measures import objectives
    from swing_mjx.physics import controls, model, native, simulate
    from swing_mjx.search import problem

CANDIDATES = [("euler", dt) for dt in (0.0002, 0.0004, 0.0005, 0.0008, 0.001)] + [
    ("rk4", 0.0005),
    ("rk4", 0.001),
]
SCAN = (0.0005, 0.001, 0.0015, 0.002, 0.0025, 0.003, 0.004)

_rows_summary = jax.jit(simulate.summary_of_rows)


def fitness(
    cfg: config.Config, integrator: str, dt: float, xs: np.ndarray
) -> tuple[np.ndarray, np.ndarray, float]:
    """Fitness and Gx (nan without impact) of each member at one step, and the wall time (s)."""
    c = config.merge(cfg, {"sim": {"integrator": integrator, "dt": dt}})
    b = model.build(c)
    g = simulate.GeometryParams.from_built(b)
    obj = objectives.get(c.optimiser.objective)
    f, gx = np.zeros(len(xs)), np.full(len(xs), np.nan)
    t0 = time.perf_counter()
    for i, x in enumerate(xs):
        rows, _, _ = native.trajectory(b, c, controls.unravel(obj.controls, x), c.sim.n_steps)
        s = _rows_summary(rows, g, simulate.Ref.none())
        f[i] = float(objectives.score(obj, s, jnp.asarray(b.ball), c.penalty))
        if bool(s.impact) and bool(s.finite):
            gx[i] = float(s.at_impact[simulate.COL["v_x"]])
    return f, gx, time.perf_counter() - t0


def populations(cfg: config.Config, n: int, sigma: float, seed: int) -> dict[str, np.ndarray]:
    prob = problem.make_problem(cfg)
    rng = np.random.default_rng(seed)
    lo, hi = prob.lo, prob.hi
    x0 = np.asarray(controls.ravel(controls.from_config(prob.objective.controls, cfg.timing), xp=np))
    near = np.clip(x0 + rng.normal(0.0, sigma, (n, len(x0))), lo, hi)
    near[0] = x0
    return {"random": lo + rng.random((n, len(x0))) * (hi - lo), "near": near}


def stability(cfg: config.Config) -> dict[str, float]:
    """The first step of `SCAN` on which the config's own swing goes non-finite, per integrator."""
    return {
        i: next((dt for dt in SCAN if native.diverges(cfg, i, dt)), float("inf")) for i in ("euler", "rk4")
    }


def top(f: np.ndarray, k: int = 10) -> set[int]:
    return set(np.argsort(-f)[:k].tolist())


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("config", nargs="?", default="configs/paper.toml")
    ap.add_argument("--members", type=int, default=128)
    ap.add_argument("--sigma", type=float, default=0.005, help="s: the spread of the near population")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default="experiments/2026-12-16_step_ranking/step_ranking_2026-12-16.csv")
    a = ap.parse_args()
    cfg = config.load(a.config)
    ref_step = (cfg.sim.report_integrator, cfg.sim.report_dt)
    rows = []
    for name, xs in populations(cfg, a.members, a.sigma, a.seed).items():
        f_ref, gx_ref, t_ref = fitness(cfg, *ref_step, xs)
        print(f"{name}: reference {ref_step} in {t_ref:.1f} s", file=sys.stderr, flush=True)
        for integrator, dt in CANDIDATES:
            f, gx, t = fitness(cfg, integrator, dt, xs)
            both = np.isfinite(gx) & np.isfinite(gx_ref)
            rows.append(
                {
                    "population": name,
                    "integrator": integrator,
                    "dt_ms": 1000 * dt,
                    "spearman": float(spearmanr(f, f_ref).statistic),
                    "top10_overlap": len(top(f) & top(f_ref)) / 10,
                    "max_abs_dgx_mps": float(np.max(np.abs(gx[both] - gx_ref[both])))
                    if both.any()
                    else np.nan,
                    "diverged": int(np.sum(f <= objectives.WORST)),
                    "regret_mps": float(f_ref.max() - f_ref[int(np.argmax(f))]),
                    "seconds": t,
                    "seconds_ref": t_ref,
                }
            )
            print(f"  {integrator} {1000 * dt:g} ms: {rows[-1]}", file=sys.stderr, flush=True)
    lim = stability(cfg)
    with open(a.out, "w", newline="") as fh:
        w = csv.DictWriter(fh, list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(
        "| population | step | Spearman | top-10 overlap | max abs dGx (m/s) | diverged | regret (m/s) | C time / RK4 0.2 ms |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(
            f"| {r['population']} | {r['integrator']} {r['dt_ms']:g} ms | {r['spearman']:.4f} | {r['top10_overlap']:.1f} | "
            f"{r['max_abs_dgx_mps']:.3f} | {r['diverged']} | {r['regret_mps']:.3f} | {r['seconds'] / r['seconds_ref']:.2f} |"
        )
    print(
        f"\nStability (the config's own swing, first non-finite step of {', '.join(f'{1000 * d:g}' for d in SCAN)} ms): "
        + ", ".join(f"{k} {1000 * v:g} ms" for k, v in lim.items())
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
