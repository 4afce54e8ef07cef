"""Make configs/golfer_example.csv: a SYNTHETIC golfer for the validation run (not a live golfer).

The paper's live-golfer data (2D video at 500 fps) are not public. This file is the model's own
swing with known "true" controls (configs/golfer_example_truth.toml), seen by the paper's camera (5.1 m away, 5.5 m up),
sampled at 500 Hz from the top of the backswing to impact, with Gaussian noise (0.5 deg, seed 0)
added to each angle to stand in for digitising error. The validation run should recover it: the
RMSE of the fitted model against the filtered, polynomial-fitted curves should be well under 1 deg.

Usage: python scripts/make_example_golfer.py [OUT.csv]
"""

import argparse
import dataclasses

import jax.numpy as jnp
import numpy as np

from swing_mjx import config
from swing_mjx.measures import kinematics
from swing_mjx.physics import controls, simulate
from swing_mjx.search import problem

TRUTH = "configs/golfer_example_truth.toml"  # the true controls (near the default's speed optimum)
NOISE_DEG = 0.5
FPS = 500


def main(out: str = "configs/golfer_example.csv") -> None:
    cfg = config.load(TRUTH)
    prob = problem.make_problem(config.merge(cfg, {"optimiser": {"objective": "speed"}}))
    timing, scales = controls.split(controls.from_config(controls.ScaledTiming, cfg.timing))
    p = dataclasses.replace(prob.default_params, **{k: jnp.asarray(v) for k, v in scales.items()})
    s = problem.summary_jit(prob.setup, timing, p, simulate.Ref.none())
    assert bool(s.impact), "the true controls must reach impact"
    t_imp = float(s.at_impact[simulate.COL["t"]])
    rows, _, _ = problem.trajectory_jit(prob.setup, timing, p)
    rows = np.asarray(rows)
    c = simulate.COL
    every = int(round(1.0 / FPS / prob.setup.dt))
    keep = rows[::every]
    keep = keep[keep[:, c["t"]] <= t_imp]
    ang = np.unwrap(np.deg2rad(keep[:, [c["ang_torso"], c["ang_arm"], c["ang_club"]]]), axis=0) * 180 / np.pi
    rng = np.random.default_rng(0)
    noisy = ang + rng.normal(0.0, NOISE_DEG, ang.shape)
    t = cfg.timing
    comment = (
        "SYNTHETIC golfer, made by scripts/make_example_golfer.py: the model's own swing with\n"
        f"onset {list(t.onset)} s, duration {list(t.duration)} s, Tm scale {t.tm_scale}, "
        f"omega_max scale {t.omega_scale} ({TRUTH}),\n"
        f"seen by the paper's camera, {FPS} Hz, top of backswing to impact ({t_imp:.3f} s), "
        f"Gaussian noise {NOISE_DEG} deg (seed 0) on each angle."
    )
    kinematics.write_csv(out, keep[:, c["t"]], noisy, comment)
    print(f"wrote {out}: {len(keep)} samples to impact at {t_imp:.3f} s")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="configs/golfer_example.csv", help="the CSV to write")
    main(parser.parse_args().out)
