"""XLA's cost analysis of one batched `mjx.step` of the generated model (a lead for performance work).

Prints flops and bytes accessed per batched step and per member, and counts of fusions, dots and
gathers in the compiled step. Usage: python experiments/2026-12-12_step_cost/step_cost.py [P]
"""

import argparse
import re

import jax
import jax.numpy as jnp
from mujoco import mjx

from swing_mjx import config
from swing_mjx.physics import model


def main(p: int = 1024) -> None:
    cfg = config.load()
    b = model.build(cfg)
    mx = mjx.put_model(b.mj)
    d0 = mjx.make_data(mx).replace(qpos=jnp.asarray(b.qpos_init), qvel=jnp.asarray(b.qvel_init))
    batch = jax.tree_util.tree_map(
        lambda x: jnp.broadcast_to(x, (p,) + x.shape) if hasattr(x, "shape") else x, d0
    )
    compiled = jax.jit(jax.vmap(lambda d: mjx.step(mx, d))).lower(batch).compile()
    ca = compiled.cost_analysis()
    ca = ca[0] if isinstance(ca, list) else ca
    flops, nbytes = ca.get("flops", float("nan")), ca.get("bytes accessed", float("nan"))
    txt = compiled.as_text()
    print(
        f"P={p}: {flops / 1e6:.1f} MFLOP, {nbytes / 1e6:.1f} MB accessed per batched step; "
        f"{flops / p / 1e3:.1f} kFLOP and {nbytes / p / 1e3:.1f} KB per member-step"
    )
    fusions = len(re.findall(r"= \S+ fusion\(", txt))
    dots = len(re.findall(r" dot\(", txt))
    print(
        f"fusions {fusions}, dots {dots}, gathers {txt.count(' gather(')}, scatters {txt.count(' scatter(')}"
    )


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("population", nargs="?", type=int, default=1024, help="members P")
    main(parser.parse_args().population)
