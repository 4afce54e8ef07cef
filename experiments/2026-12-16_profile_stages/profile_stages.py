"""Where the batched evaluation's time goes, stage by stage (docs/performance.md).

One scan of `STEPS` steps of the population (P members, one host device), built up stage by stage:
`mjx.step` alone (fixed controls), + the muscle law and wrist stop, + the outcome sample (clubhead
point and velocity, deflections, plane, face, 2D angles, the club's momentum and the radial force),
+ the bookkeeping (impact detection and interpolation, extremes, the reference error): the whole
`simulate.summary` body. Each plain and through the CPU lowering (lowering.py); the difference
between consecutive stages is that stage's cost. Usage: python experiments/2026-12-16_profile_stages/profile_stages.py [P]
"""

import argparse
import contextlib
import sys
import time

with contextlib.redirect_stdout(sys.stderr):
    from mujoco import mjx

import jax
import jax.numpy as jnp

from swing_mjx import config
from swing_mjx.names import PAPER_OFFSET
from swing_mjx.physics import lowering, muscles, simulate
from swing_mjx.search import problem

STEPS = 200


def bodies(su: simulate.Setup, mxp, timing, p, ref):
    g = simulate.geometry_of(su, p)

    def bare(c: simulate.Carry) -> simulate.Carry:
        return simulate.Carry(mjx.step(mxp, c.data), c.momentum, c.prev, c.acc)

    def law(c):
        d = c.data
        q, qd = d.qpos[:4] + PAPER_OFFSET, d.qvel[:4]
        tau = muscles.torque(d.time, qd, timing.onset, timing.duration, su.muscles, p.tm_scale, p.omega_scale)
        tau = tau.at[3].add(muscles.wrist_stop(q[3], qd[3], *su.wrist_stop))
        return simulate.Carry(mjx.step(mxp, d.replace(ctrl=tau)), c.momentum, c.prev, c.acc)

    def sample(c):
        d, mom, row, _ = simulate.step(su, mxp, timing, p, c.data, c.momentum)
        return simulate.Carry(d, mom, row, c.acc)

    def full(c):
        d, mom, row, q = simulate.step(su, mxp, timing, p, c.data, c.momentum)
        return simulate.Carry(d, mom, row, simulate.accumulate(c.acc, c.prev, row, q, g, ref))

    return {"mjx.step": bare, "+ muscle law": law, "+ outcome sample": sample, "+ bookkeeping": full}


def main(pop: int = 1024) -> None:
    cfg = config.load("configs/paper.toml", ["sim.stop_at_impact=false"])
    prob = problem.make_problem(cfg)
    su = prob.setup
    x = prob.lo + jax.random.uniform(jax.random.PRNGKey(0), (pop, len(prob.lo))) * (prob.hi - prob.lo)
    timing, p = problem.member(prob, x, prob.default_params)

    def runner(stage: str):
        def f(timing, p):
            def one(t1, p1):
                mxp = simulate.model_for(su, p1)
                d0, m0 = simulate.init(su, mxp)
                c0 = simulate.Carry(d0, m0, jnp.zeros(simulate.NS).at[0].set(-1.0), simulate.Summary.start())
                body = bodies(su, mxp, t1, p1, prob.ref)[stage]
                c = jax.lax.scan(lambda c, _: (body(c), None), c0, None, length=STEPS)[0]
                return c.data.qpos.sum() + c.prev.sum() + c.acc.toe_max  # all stages stay live

            return jax.vmap(one)(timing, p)

        return f

    print(f"P = {pop}, {STEPS} steps, one host device, {jax.devices()[0].platform}")
    prev = {}
    for stage in ("mjx.step", "+ muscle law", "+ outcome sample", "+ bookkeeping"):
        for name, fn in (("plain", runner(stage)), ("lowered", lowering.rewrite(runner(stage)))):
            f = jax.jit(fn)
            jax.block_until_ready(f(timing, p))
            t = min(_timed(f, timing, p) for _ in range(2)) / STEPS * 1e3
            delta = t - prev.get(name, 0.0)
            prev[name] = t
            print(
                f"{stage:18s} {name:8s} {t:6.2f} ms per batched step (this stage {delta:+6.2f} ms)",
                flush=True,
            )


def _timed(f, *a) -> float:
    t0 = time.perf_counter()
    jax.block_until_ready(f(*a))
    return time.perf_counter() - t0


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("population", nargs="?", type=int, default=1024, help="members P")
    main(parser.parse_args().population)
