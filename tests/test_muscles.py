"""Muscle law (Table 1, eqs. 1-3) on values checked by hand."""

import numpy as np
import pytest

from swing_mjx import muscles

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
