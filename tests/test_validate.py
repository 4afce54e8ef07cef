"""The validation objective on the shipped synthetic golfer: the true controls fit, others do not."""

import sys

import jax
import jax.numpy as jnp
import numpy as np

from swing_mjx import config, run

sys.path.insert(0, "experiments")
from make_example_golfer import TRUE  # noqa: E402


def test_true_controls_fit_the_synthetic_golfer_and_perturbed_ones_do_not():
    cfg = config.load("configs/validate.toml")
    prob = run.make_problem(cfg)
    assert np.all(prob.golfer.r2 > 0.99)
    true = np.array(TRUE["onset"] + TRUE["duration"] + [TRUE["tm_scale"], TRUE["omega_scale"]])
    late = true.copy()
    late[1] += 0.03  # shoulder on 30 ms later
    weak = true.copy()
    weak[8] = 0.8  # 20 % weaker muscles
    f, _, _ = jax.jit(prob.evaluate)(jnp.asarray(np.stack([true, late, weak])), prob.sim.default_params)
    rmse = -np.asarray(f)
    assert rmse[0] < 1.0  # the noise (0.5 deg) and the 6th-degree fit
    assert rmse[1] > 2 * rmse[0] and rmse[2] > 2 * rmse[0]
