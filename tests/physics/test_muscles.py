"""Muscle law (Table 1, eqs. 1-3) on values checked by hand."""

import jax
import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.physics import muscles

TA, TD = 0.02, 0.04


def act(t, on, dur):
    return float(muscles.activation(t, on, dur, TA, TD, xp=np))


def test_activation_and_deactivation():
    assert act(0.05, 0.1, 0.1) == 0.0
    assert act(0.1 + TA, 0.1, 1.0) == pytest.approx(1 - np.exp(-1))
    # eq. 2 at t' = tau_deact after a switch-off at t = 0.1 s (onset 0)
    expect = (1 - np.exp(-(0.1 + TD) / TA)) - (1 - np.exp(-1))
    assert act(0.1 + TD, 0.0, 0.1) == pytest.approx(expect)
    assert act(5.0, 0.0, 0.1) == pytest.approx(0.0, abs=1e-12)
    t = np.linspace(0, 0.5, 501)
    a = muscles.activation(t, 0.05, 0.1, TA, TD, xp=np)
    assert np.all(a >= 0) and np.all(a <= 1)


def test_the_mixed_form_rises_after_a_short_switch_on_and_the_decay_form_does_not():
    """Eq. 2 with tau_deact in its second term only: a generator of zero duration still gives
    Tm (exp(-t/tau_deact) - exp(-t/tau_act)), 0.25 at t = 2 tau_act ln 2 (Table 1's constants);
    the decay form gives nothing, is continuous at switch-off and falls after it, and with
    tau_deact = tau_act it is eq. 2 as printed."""
    t = np.linspace(0.0, 0.3, 3001)
    mixed = muscles.activation(t, 0.0, 0.0, TA, TD, xp=np)
    assert mixed.max() == pytest.approx(0.25, abs=1e-4) and t[np.argmax(mixed)] == pytest.approx(
        2 * TA * np.log(2), abs=1e-4
    )
    assert np.all(muscles.activation(t, 0.0, 0.0, TA, TD, decay=1.0, xp=np) == 0.0)
    d = 0.005  # on for 5 ms: the mixed form climbs after it, the decay form falls from its level
    mix = muscles.activation(t, 0.0, d, TA, TD, xp=np)
    dec = muscles.activation(t, 0.0, d, TA, TD, decay=1.0, xp=np)
    after = t > d
    assert mix[after].max() > mix[t <= d].max() + 0.05  # 0.32 against 0.22
    level = 1 - np.exp(-d / TA)
    assert dec[after][0] == pytest.approx(level, rel=1e-2) and np.all(np.diff(dec[after]) <= 0)
    assert np.allclose(dec[t <= d], mix[t <= d])  # the same while on
    printed = (1 - np.exp(-t / TA)) - (1 - np.exp(-np.maximum(t - 0.1, 0) / TA))  # eq. 2 as printed
    assert np.allclose(muscles.activation(t, 0.0, 0.1, TA, TA, decay=1.0, xp=np), printed, atol=1e-12)


def test_force_velocity():
    wm, g, e = 30.0, 3.0, 1.5

    def fv(w):
        return float(muscles.force_velocity(w, wm, g, e, xp=np))

    assert fv(0.0) == pytest.approx(1.0)
    assert fv(10.0) == pytest.approx((30 - 10) / (30 + 30))
    assert fv(wm) == pytest.approx(0.0)
    assert fv(2 * wm) == 0.0
    assert fv(-1e6) == pytest.approx(e, rel=1e-3)
    h = 1e-5  # slope continuous at 0
    assert (fv(h) - fv(0)) / h == pytest.approx((fv(0) - fv(-h)) / h, rel=1e-3)
    w = np.linspace(-200, 100, 3001)
    f = muscles.force_velocity(w, wm, g, e, xp=np)
    assert np.all(np.isfinite(f)) and f.min() >= 0 and f.max() <= e
    assert np.all(np.diff(f) <= 1e-12)  # monotone: faster shortening, less torque


def test_torque_scales(cfg):
    p = muscles.numpy_params(muscles.MuscleParams.from_config(cfg.muscles))
    on, dur = np.zeros(4), np.ones(4)
    full = muscles.torque(1.0, np.zeros(4), on, dur, p, xp=np)
    assert np.allclose(full, [200, 160, 60, 90], rtol=1e-6)
    half = muscles.torque(1.0, np.zeros(4), on, dur, p, tm_scale=0.5, xp=np)
    assert np.allclose(half, full / 2)
    slow = muscles.torque(1.0, np.full(4, 15.0), on, dur, p, omega_scale=2.0, xp=np)
    assert slow[0] == pytest.approx(200 * (60 - 15) / (60 + 45), rel=1e-6)


def test_force_velocity_printed_and_no_gain():
    """Eq. 3 as printed below omega = 0 (muscles.eccentric_form = "printed"), clipped at the cap and
    held there past its singularity at -omega_max/Gamma; a cap of 1 is no eccentric gain."""
    wm, g = 30.0, 3.0

    def fv(w, e, printed):
        return float(muscles.force_velocity(w, wm, g, e, printed, xp=np))

    assert fv(-2.0, 1.5, 1.0) == pytest.approx(32.0 / 24.0)
    assert fv(-5.0, 1.5, 1.0) == pytest.approx(1.5)  # 35/15 = 2.33, capped
    assert fv(-9.0, 10.0, 1.0) == pytest.approx(10.0)  # 39/3 = 13, capped
    assert fv(-8.0, 10.0, 1.0) == pytest.approx(38.0 / 6.0)
    assert fv(-50.0, 10.0, 1.0) == pytest.approx(10.0)  # past the singularity
    assert fv(10.0, 10.0, 1.0) == pytest.approx(fv(10.0, 1.5, 0.0))  # concentric unchanged
    w = np.linspace(-200, 100, 3001)
    for printed in (0.0, 1.0):
        f = muscles.force_velocity(w, wm, g, 1.0, printed, xp=np)
        assert np.all(np.isfinite(f)) and np.allclose(f[w < 0], 1.0)
    grad = jax.grad(lambda x: muscles.force_velocity(x, wm, g, 1.0, 0.0))(0.0)
    assert np.isfinite(grad)


def test_eccentric_form_from_config():
    p = muscles.MuscleParams.from_config(config.load(overrides=["muscles.eccentric_form='printed'"]).muscles)
    assert float(p.eccentric_printed) == 1.0
    assert float(muscles.MuscleParams.from_config(config.load().muscles).eccentric_printed) == 0.0
    with pytest.raises(config.ConfigError, match="eccentric_form"):
        config.load(overrides=["muscles.eccentric_form='cubic'"])


def test_wrist_stops_on_both_sides_by_hand():
    lo, hi = np.deg2rad(60.0), np.deg2rad(180.0)
    stop = dict(
        q_min=lo, stiffness=100.0, damping=10.0, q_max=hi, stiffness_max=5000.0, damping_max=30.0, xp=np
    )
    # between the stops: nothing, whatever the speed
    assert muscles.wrist_stop(np.deg2rad(120.0), 20.0, **stop) == 0.0
    # 1 deg past the radial stop, cocking at 2 rad/s: 100 * 1 deg + 10 * 2, uncocking
    assert muscles.wrist_stop(lo - np.deg2rad(1.0), -2.0, **stop) == pytest.approx(
        100 * np.deg2rad(1.0) + 20.0
    )
    # 2 deg past the ulnar stop, uncocking at 10 rad/s: -(5000 * 2 deg + 30 * 10), cocking
    assert muscles.wrist_stop(hi + np.deg2rad(2.0), 10.0, **stop) == pytest.approx(
        -(5000 * np.deg2rad(2.0) + 300.0)
    )
    # leaving the stop (cocking back), only the spring pushes
    assert muscles.wrist_stop(hi + np.deg2rad(2.0), -10.0, **stop) == pytest.approx(-5000 * np.deg2rad(2.0))
    # the defaults: both on, the radial end at the top's 70 deg (3000 N m/rad, 20 N m s/rad), the
    # ulnar end at 181.5 deg (300, 2), nothing between
    p = muscles.stop_params(config.load().passive)
    assert muscles.wrist_stop(np.deg2rad(120.0), 30.0, *p, xp=np) == 0.0
    assert muscles.wrist_stop(np.deg2rad(191.5), 30.0, *p, xp=np) == pytest.approx(
        -(300 * np.deg2rad(10.0) + 2 * 30.0)
    )
    assert muscles.wrist_stop(np.deg2rad(65.0), -3.0, *p, xp=np) == pytest.approx(
        3000 * np.deg2rad(5.0) + 60.0
    )
