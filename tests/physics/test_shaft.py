"""Shaft calibration against the model's own clamped oscillation; sweeps without recompiling."""

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.physics import shaft, simulate
from swing_mjx.studies.sweeps import flexes as flex_sweep
from swing_mjx.studies.sweeps import study


def clamped_frequency_cpm(cfg: config.Config) -> float:
    """Pluck the butt-clamped club (C engine, no damping) and time its zero crossings."""
    m = mujoco.MjModel.from_xml_string(shaft.clamped_mjcf(cfg.segments))
    k, _, _ = shaft.calibrate(cfg.shaft, cfg.segments)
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
    f = clamped_frequency_cpm(cfg) / shaft.clamp_factor(cfg.shaft, cfg.segments)  # at the fitter's clamp
    assert f == pytest.approx({"L": 220.0, "R": 250.0, "X": 280.0}[flex], rel=0.02)


def test_custom_cpm_and_profile():
    cfg = config.load(overrides=["shaft.flex='custom'", "shaft.cpm=300.0", "shaft.butt_tip_ratio=4.0"])
    k, c, f = shaft.calibrate(cfg.shaft, cfg.segments)
    assert f == pytest.approx(300.0 * shaft.clamp_factor(cfg.shaft, cfg.segments), rel=1e-9)
    assert k[0] / k[4] == pytest.approx(4.0) and k[0] == k[1]
    seg = cfg.segments
    stiffer = shaft.calibrate(config.load(overrides=["shaft.flex='X'"]).shaft, seg)[0]
    softer = shaft.calibrate(config.load(overrides=["shaft.flex='L'"]).shaft, seg)[0]
    assert np.all(stiffer > softer)


def test_shafts_are_traced_no_recompilation(su, cfg, timing, params):
    """Several shafts in one batch and a second batch of others: traced once, compiled once."""
    flexes = ["L", "A", "R", "S"]
    ps = [flex_sweep.flex_params(cfg, f, params)[0] for f in flexes]
    t2 = jax.tree_util.tree_map(lambda a: jnp.broadcast_to(jnp.asarray(a), (2, 4)), timing)
    traces = []

    def counted(t, p, r):
        traces.append(1)
        return simulate.summary(su, t, p, r)

    f = jax.jit(jax.vmap(counted, in_axes=(0, 0, None)))
    stack = lambda a, b: jax.tree_util.tree_map(lambda *x: jnp.stack(x), a, b)  # noqa: E731
    s1 = f(t2, stack(ps[0], ps[1]), simulate.Ref.none())
    s2 = f(t2, stack(ps[2], ps[3]), simulate.Ref.none())
    assert len(traces) == 1
    lag = np.concatenate([np.asarray(s1.lead_min), np.asarray(s2.lead_min)])
    assert len(set(np.round(lag, 6))) == 4  # the shafts really differ


@pytest.mark.slow  # the legacy flex sweep, 8 x 1 but four compiles (~1.7 min on 2 cores): make test-all
def test_run_sweep_writes_the_table_and_figures(tmp_path):
    import csv

    # the tiny CLI run's problem (conftest.TINY); the rigid club would be one more model
    sets = ["sim.horizon=0.3", "sim.dt=0.0005", "sweep.flexes=['R', 'X']"]
    cfg = config.load("configs/quick.toml", sets + ["sweep.generations=1", "sweep.population=8"])
    assert study.run_sweep(cfg, tmp_path, quick=False, log=lambda s: None) == 0
    assert [r["shaft.flex"] for r in csv.DictReader(open(tmp_path / "sweep.csv"))] == ["R", "X"]
    rows = list(csv.DictReader(open(tmp_path / "sweep_fixed.csv")))  # the flex sweep's fixed swing
    runs = [(r["flex"], r["run"]) for r in rows]
    assert runs == [("R", "optimised"), ("X", "optimised"), ("R", "fixed"), ("X", "fixed")]
    r, x = rows[2], rows[3]
    factor = shaft.clamp_factor(cfg.shaft, cfg.segments)  # the model's 30 cm clamp against a fitter's
    assert float(x["k_tip"]) > float(r["k_tip"]) and float(x["model_cpm"]) == pytest.approx(
        280.0 * factor, rel=0.01
    )
    assert r["lag_max_cm"] != x["lag_max_cm"]  # the same swing, another shaft: other deflections
    saved = config.load(tmp_path / "config.toml")
    assert saved.sweep.flexes == ("R", "X") and saved.optimiser.population == 8
    for name in ("sweep_deflections.png", "sweep_vs_cpm.png", "sweep_lines.png", "index.html"):
        assert (tmp_path / name).exists()
