"""Make configs/golfer_example.csv: a SYNTHETIC golfer for the validation run (not a live golfer).

The paper's live-golfer data (2D video at 500 fps) are not public. This file is the model's own
swing with known "true" controls (below), seen by the paper's camera (5.1 m away, 5.5 m up),
sampled at 500 Hz from the top of the backswing to impact, with Gaussian noise (0.5 deg, seed 0)
added to each angle to stand in for digitising error. The validation run should recover it: the
RMSE of the fitted model against the filtered, polynomial-fitted curves should be well under 1 deg.

Usage: python experiments/make_example_golfer.py [OUT.csv]
"""

import dataclasses
import sys

import jax.numpy as jnp
import numpy as np

from swing_mjx import config, kinematics, model, simulate

TRUE = {  # onset x4, duration x4 (s), then Tm and omega_max scales (near the default's speed optimum)
    "onset": [0.065, 0.105, 0.075, 0.185],
    "duration": [0.33, 0.29, 0.20, 0.20],
    "tm_scale": 0.95,
    "omega_scale": 1.05,
}
NOISE_DEG = 0.5
FPS = 500


def main(out: str = "configs/golfer_example.csv") -> None:
    cfg = config.load("configs/paper.toml")
    b = model.build(cfg)
    sim = simulate.make(b, cfg)
    x = jnp.asarray(TRUE["onset"] + TRUE["duration"])
    p = dataclasses.replace(
        sim.default_params,
        tm_scale=jnp.asarray(TRUE["tm_scale"]),
        omega_scale=jnp.asarray(TRUE["omega_scale"]),
    )
    s = sim.summary(x, p, simulate.Ref.none())
    assert bool(s.impact), "the true controls must reach impact"
    t_imp = float(s.at_impact[simulate.COL["t"]])
    rows, _, _ = sim.trajectory(x, p)
    rows = np.asarray(rows)
    c = simulate.COL
    every = int(round(1.0 / FPS / sim.dt))
    keep = rows[::every]
    keep = keep[keep[:, c["t"]] <= t_imp]
    ang = np.unwrap(np.deg2rad(keep[:, [c["ang_torso"], c["ang_arm"], c["ang_club"]]]), axis=0) * 180 / np.pi
    rng = np.random.default_rng(0)
    noisy = ang + rng.normal(0.0, NOISE_DEG, ang.shape)
    comment = (
        "SYNTHETIC golfer, made by experiments/make_example_golfer.py: the model's own swing with\n"
        f"onset {TRUE['onset']} s, duration {TRUE['duration']} s, Tm scale {TRUE['tm_scale']}, "
        f"omega_max scale {TRUE['omega_scale']},\n"
        f"seen by the paper's camera, {FPS} Hz, top of backswing to impact ({t_imp:.3f} s), "
        f"Gaussian noise {NOISE_DEG} deg (seed 0) on each angle."
    )
    kinematics.write_csv(out, keep[:, c["t"]], noisy, comment)
    print(f"wrote {out}: {len(keep)} samples to impact at {t_imp:.3f} s")


if __name__ == "__main__":
    main(*sys.argv[1:])
