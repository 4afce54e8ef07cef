"""MJX against MuJoCo's C step on the same generated model; physics invariants."""

import jax
import jax.numpy as jnp
import mujoco
import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.physics import model, native, simulate
from swing_mjx.physics.simulate import COL
from swing_mjx.search import problem


@pytest.fixture(scope="module")
def both(su, built, cfg, timing, params):
    rows, _, _ = problem.trajectory_jit(su, timing, params)
    ref, _, _ = native.trajectory(built, cfg, timing, su.n_steps)
    return np.asarray(rows), ref


@pytest.fixture(scope="module")
def s(su, timing, params):
    return problem.summary_jit(su, timing, params, simulate.Ref.none())


def test_mjx_matches_c_over_the_whole_downswing(both, s):
    """From the top to impact (past it the club keeps whirling and float32 drift grows)."""
    c = simulate.COL
    n = int(np.searchsorted(both[0][:, c["t"]], float(s.at_impact[c["t"]]))) + 1
    # impact at 0.289 s: most of the downswing is compared
    assert bool(s.impact) and both[0][n - 1, c["t"]] > 0.25
    rows, ref = both[0][:n], both[1][:n]
    q = slice(c["q_torso"], c["q_wrist"] + 1)
    # degrees, float32 MJX vs float64 C: on the default 0.01 through 0.25 s; the difference grows
    # as the arm whips into impact
    early = both[0][:n, c["t"]] <= 0.25
    assert np.abs(rows[early, q] - ref[early, q]).max() < 0.02
    assert np.abs(rows[:, q] - ref[:, q]).max() < 0.1
    v = slice(c["v_x"], c["v_z"] + 1)
    assert np.abs(rows[:, v] - ref[:, v]).max() < 0.05  # m/s
    assert np.abs(rows[:, c["toe"]] - ref[:, c["toe"]]).max() < 1e-3  # m


def test_summary_matches_trajectory(both, s, built):
    rows, _ = both
    assert bool(s.impact)
    c = simulate.COL
    t = float(s.at_impact[c["t"]])
    k = int(np.searchsorted(rows[:, 0], t))
    x0, x1 = rows[k - 1, c["rc_x"]], rows[k, c["rc_x"]]
    assert x0 < built.ball[0] <= x1  # the two steps that bracket the crossing
    assert float(s.at_impact[c["rc_x"]]) == pytest.approx(built.ball[0], abs=1e-5)
    before = rows[:k, c["toe"]]
    # two compiled float32 programs: 1.1e-6 m apart on the default's 0.204 m (2026-12-22)
    assert float(s.toe_max) == pytest.approx(max(before.max(), rows[k, c["toe"]]), abs=1e-5)


def test_stopping_at_impact_streams_what_the_whole_horizon_streams(both, s, su):
    """`summary` stops after impact (a while loop over chunks); the summary of the whole horizon's
    samples, accumulated by the same rule, agrees on everything the fitness and reports use."""
    full = jax.jit(simulate.summary_of_rows)(jnp.asarray(both[0]), su.geometry, simulate.Ref.none())
    assert bool(s.impact) and bool(full.impact)
    for f in (
        "at_impact",
        "toe_max",
        "lead_min",
        "plane_max",
        "torque_peak",
        "q_min",
        "q_max",
        "chest_gap_min",
    ):
        # two compiled programs in float32: the radial force (a difference quotient of momentum)
        # differs at 2e-5 relative, and the wrist's stops (on since 2026-12-22) make the swing stiff
        # enough that the impact's values differ at up to 3e-4; the default's face is 1 deg open at
        # impact and differs by 0.002 deg (0.002 m/s of the face's penalty at most)
        np.testing.assert_allclose(getattr(s, f), getattr(full, f), rtol=1e-3, atol=5e-3, err_msg=f)
    # the closest approach to the ball is no farther than the crossing's miss (within one step's travel)
    at = np.asarray(s.at_impact)
    miss = np.hypot(at[COL["rc_y"]] - su.geometry.ball[1], at[COL["rc_z"]] - su.geometry.ball[2])
    assert float(s.ball_gap_min) <= miss + at[COL["v_x"]] * su.dt


def _energy_run(integrator: str, dt: float, seconds: float) -> np.ndarray:
    cfg = config.load(
        overrides=[
            f"sim.integrator='{integrator}'",
            f"sim.dt={dt}",
            "shaft.damping_ratio=0.0",
            "passive.wrist_stop_stiffness=0.0",
            "passive.wrist_stop_damping=0.0",
        ]
    )
    b = model.build(cfg)
    m = b.mj
    m.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    d = mujoco.MjData(m)
    d.qpos[:], d.qvel[:] = b.qpos_init, b.qvel_init
    d.qvel[4:] = 3.0  # set the shaft ringing too
    e = []
    for _ in range(int(seconds / dt)):
        mujoco.mj_step(m, d)  # no ctrl: muscles off
        e.append(d.energy.sum())
    return np.asarray(e)


def test_energy_is_conserved_without_muscles_and_damping():
    e = _energy_run("rk4", 1e-4, 0.4)
    assert np.ptp(e) / np.abs(e).max() < 1e-8
    e_euler = _energy_run("euler", 2e-4, 0.4)  # the default integrator: bounded drift
    assert np.ptp(e_euler) / np.abs(e_euler).max() < 1e-3
