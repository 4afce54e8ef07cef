"""Shaft calibration against the model's own clamped oscillation; sweeps without recompiling."""

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

from swing_mjx import config, shaft, simulate, sweep


def clamped_frequency_cpm(cfg: dict) -> float:
    """Pluck the butt-clamped club (C engine, no damping) and time its zero crossings."""
    m = mujoco.MjModel.from_xml_string(shaft.clamped_mjcf(cfg))
    k, _, _ = shaft.calibrate(cfg)
    m.jnt_stiffness[:] = k
    m.dof_damping[:] = 0.0
    m.opt.timestep = 1e-5
    m.opt.integrator = mujoco.mjtIntegrator.mjINT_RK4
    d = mujoco.MjData(m)
    # release from the static shape of a tip load in the lead/lag plane: mostly the first mode
    mujoco.mj_forward(m, d)
    full = np.zeros((m.nv, m.nv))
    mujoco.mj_fullM(m, full, d.qM)
    w2, vec = np.linalg.eig(np.linalg.solve(full, np.diag(k)))
    first = np.real(vec[:, np.argmin(np.real(w2))])
    d.qpos[:] = 0.05 * first / np.abs(first).max()
    z = []
    prev = None
    for _ in range(int(1.0 / m.opt.timestep)):
        mujoco.mj_step(m, d)
        y = d.qpos @ first
        if prev is not None and prev < 0 <= y:
            z.append(d.time)
        prev = y
    period = np.mean(np.diff(z))
    return 60.0 / period


@pytest.mark.parametrize("flex", ["L", "R", "X"])
def test_simulated_clamped_frequency_matches_requested_cpm(flex):
    cfg = config.load(overrides=[f"shaft.flex='{flex}'"])
    f = clamped_frequency_cpm(cfg)
    assert f == pytest.approx({"L": 220.0, "R": 250.0, "X": 280.0}[flex], rel=0.02)


def test_custom_cpm_and_profile():
    cfg = config.load(overrides=["shaft.flex='custom'", "shaft.cpm=300.0", "shaft.butt_tip_ratio=4.0"])
    k, c, f = shaft.calibrate(cfg)
    assert f == pytest.approx(300.0, rel=1e-9)
    assert k[0] / k[4] == pytest.approx(4.0) and k[0] == k[1]
    stiffer = shaft.calibrate(config.load(overrides=["shaft.flex='X'"]))[0]
    softer = shaft.calibrate(config.load(overrides=["shaft.flex='L'"]))[0]
    assert np.all(stiffer > softer)


def test_shafts_are_traced_no_recompilation(sim, cfg):
    """Several shafts in one batch and a second batch of others: one compilation only."""
    base = sim.default_params
    flexes = ["L", "A", "R", "S"]
    ps = [sweep.flex_params(cfg, f, base)[0] for f in flexes]
    timing = jnp.broadcast_to(jnp.asarray(simulate.timing_vector(cfg)), (2, 8))
    traces = []

    def counted(t, p, r):
        traces.append(1)
        return sim.summary_fn(t, p, r)

    f = jax.jit(jax.vmap(counted, in_axes=(0, 0, None)))
    stack = lambda a, b: jax.tree_util.tree_map(lambda *x: jnp.stack(x), a, b)  # noqa: E731
    s1 = f(timing, stack(ps[0], ps[1]), simulate.Ref.none())
    s2 = f(timing, stack(ps[2], ps[3]), simulate.Ref.none())
    assert len(traces) == 1
    assert f._cache_size() == 1
    lag = np.concatenate([np.asarray(s1.lead_min), np.asarray(s2.lead_min)])
    assert len(set(np.round(lag, 6))) == 4  # the shafts really differ
