"""The validation objective on the shipped synthetic golfer: the true controls fit, others do not."""

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.measures import kinematics
from swing_mjx.physics import controls
from swing_mjx.physics.simulate import COL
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
    # per angle, the true controls miss the fitted curves by little more than the fit misses the
    # data itself (the 0.5 deg noise, and the 6th-degree polynomial): both downswings start at their
    # torso's first turn toward the target, the golfer's found at its 2 ms samples, the model's at its
    # steps, 0.6 ms apart here, which the club's fast release near impact feels most (on the golfer of
    # 2026-12-24, whose downswing is 0.21 s from its start: 0.41, 0.64, 1.66 deg against the fit's
    # own 0.58, 0.56, 1.31)
    timing, p = problem.member(prob, jnp.asarray(true), prob.default_params)
    s = problem.summary_jit(prob.setup, timing, p, prob.ref)
    per_angle = np.sqrt(np.asarray(s.sse) / int(s.n_ref))
    fit = np.sqrt(np.mean((np.stack([np.polyval(c, g.t) for c in g.coef], axis=1) - g.raw) ** 2, axis=0))
    assert np.all(per_angle <= fit + 0.4), (per_angle, fit)
    assert per_angle[0] < 0.7 and per_angle[1] < 1.0 and per_angle[2] < 1.8
    assert float(s.ref_short) == 0.0  # the whole of the golfer's downswing was compared


def test_the_model_and_the_golfer_start_their_downswing_by_one_rule():
    """The swing's stream finds its start where kinematics.downswing_start finds it on its rows (the
    sample before the 2D torso angle first rises: the paper's -5 rad/s backswing turn ends there),
    and compares the golfer's downswing from there: one sample per step up to the golfer's end."""
    from conftest import MJX_STEP

    prob = problem.make_problem(config.merge(config.load("configs/validate.toml"), MJX_STEP))
    truth = config.load("configs/golfer_example_truth.toml").timing
    true = np.asarray(controls.ravel(controls.from_config(controls.ScaledTiming, truth), xp=np))
    timing, p = problem.member(prob, jnp.asarray(true), prob.default_params)
    s = problem.summary_jit(prob.setup, timing, p, prob.ref)
    rows = np.asarray(problem.trajectory_jit(prob.setup, timing, p)[0])
    k = kinematics.downswing_start(rows[:, COL["ang_torso"]])
    assert k > 0 and np.all(np.diff(rows[: k + 1, COL["ang_torso"]]) < 0)  # the torso first turns back
    assert float(s.t_start) == pytest.approx(rows[k, COL["t"]])
    # one sample per step over the golfer's downswing (MJX's float32 clock may drop the last one or two)
    assert int(s.n_ref) == pytest.approx(prob.golfer.t_end / prob.setup.dt + 1, abs=2.5)


def test_the_stream_compares_a_golfer_from_the_models_own_start_by_hand():
    """Samples by hand at 10 ms: the torso turns back to its lowest at 0.02 s, then forward. A
    golfer whose angles are constant (torso -100, arm 90, club 0) over 0.03 s of downswing is
    compared at 0.02, 0.03, 0.04 and 0.05 s, each sample off by 1, 2 and 3 deg; in the file's own
    time (from_torso False) the comparison runs from 0 s instead."""
    from swing_mjx.physics import simulate

    prob = problem.make_problem(config.load("configs/validate.toml"))
    t = np.arange(8) * 0.01
    rows = np.zeros((len(t), simulate.NS))
    rows[:, COL["t"]] = t
    rows[:, COL["ang_torso"]] = [-97.0, -98.0, -99.0, -98.0, -97.0, -96.0, -95.0, -94.0]
    rows[:, COL["ang_arm"]], rows[:, COL["ang_club"]] = 92.0, 3.0
    coef = np.zeros((3, 7))
    coef[:, -1] = [-100.0, 90.0, 0.0]
    geometry = simulate.geometry_of(prob.setup, prob.default_params)
    for from_torso, start, torso_sq in ((True, 0.02, 1 + 4 + 9 + 16), (False, 0.0, 9 + 4 + 1 + 4)):
        ref = simulate.Ref(
            coef=jnp.asarray(coef), t_end=jnp.asarray(0.03 + 1e-6), from_torso=jnp.asarray(from_torso)
        )
        s = jax.jit(simulate.summary_of_rows)(jnp.asarray(rows), geometry, ref)
        assert float(s.t_start) == pytest.approx(start)
        assert int(s.n_ref) == 4 and float(s.ref_short) == 0.0
        np.testing.assert_allclose(np.asarray(s.sse), [torso_sq, 16.0, 36.0], rtol=1e-6)
    short = simulate.Ref(coef=jnp.asarray(coef), t_end=jnp.asarray(0.1), from_torso=jnp.asarray(True))
    s = jax.jit(simulate.summary_of_rows)(jnp.asarray(rows), geometry, short)
    assert float(s.ref_short) == pytest.approx(0.1 - 0.05, abs=1e-6)  # the rows end 0.05 s into it


def test_both_engines_compare_a_golfer_whose_downswing_runs_past_the_swings_impact():
    """A stronger golfer (Tm x 1.2) reaches the ball 21 ms before the golfer's downswing ends: the
    C engine streams on past its impact, as MJX does, and scores it as MJX does; so do the true
    controls. A torso turning 60 ms late leaves the golfer's last 48 ms unreached past the horizon,
    charged at 100 deg per s (objectives.SHORT_DEG_PER_S) on both engines."""
    from swing_mjx.search import native_search

    prob = problem.make_problem(config.load("configs/validate.toml"))
    truth = config.load("configs/golfer_example_truth.toml").timing
    true = np.asarray(controls.ravel(controls.from_config(controls.ScaledTiming, truth), xp=np))
    strong, late = true.copy(), true.copy()
    strong[8], late[0] = 1.2, late[0] + 0.06
    x = np.stack([true, strong, late])
    f_mjx, _, _ = jax.jit(problem.evaluate, static_argnums=0)(prob, jnp.asarray(x), prob.default_params)
    f_c, _, _ = native_search.evaluate(prob, x)
    np.testing.assert_allclose(np.asarray(f_mjx), f_c, atol=0.05)
    assert -f_c[0] < 1.2 and -f_c[1] > 5 * -f_c[0] and -f_c[2] > 40.0
