"""The validation objective on the shipped synthetic golfer: the true controls fit, others do not."""

import jax
import jax.numpy as jnp
import numpy as np

from swing_mjx import config
from swing_mjx.physics import controls
from swing_mjx.search import problem


def test_true_controls_fit_the_synthetic_golfer_and_perturbed_ones_do_not():
    from conftest import MJX_STEP

    cfg = config.merge(config.load("configs/validate.toml"), MJX_STEP)
    prob = problem.make_problem(cfg)
    g = prob.golfer
    assert np.all(g.r2 > 0.99)
    truth = config.load("configs/golfer_example_truth.toml").timing  # the controls that made the file
    true = np.asarray(controls.ravel(controls.from_config(controls.ScaledTiming, truth), xp=np))
    late = true.copy()
    late[1] += 0.03  # shoulder on 30 ms later
    weak = true.copy()
    weak[8] = 0.8  # 20 % weaker muscles
    f, _, _ = jax.jit(problem.evaluate, static_argnums=0)(
        prob, jnp.asarray(np.stack([true, late, weak])), prob.default_params
    )
    rmse = -np.asarray(f)
    assert rmse[1] > 2 * rmse[0] and rmse[2] > 2 * rmse[0]
    # per angle, the true controls miss the fitted curves by no more than the fit misses the data
    # itself (the 0.5 deg noise, and the 6th-degree polynomial: the club's fast release near impact
    # is what it follows worst)
    timing, p = problem.member(prob, jnp.asarray(true), prob.default_params)
    s = problem.summary_jit(prob.setup, timing, p, prob.ref)
    per_angle = np.sqrt(np.asarray(s.sse) / int(s.n_ref))
    fit = np.sqrt(np.mean((np.stack([np.polyval(c, g.t) for c in g.coef], axis=1) - g.raw) ** 2, axis=0))
    assert np.all(per_angle <= fit + 0.1), (per_angle, fit)
    # the torso: the noise and the fit; the arm of the driver's address default (2026-12-22) turns
    # faster near impact than a 6th-degree polynomial follows, and the fit itself misses it by 1.7 deg
    assert per_angle[0] < 1.0 and per_angle[1] < 2.0
