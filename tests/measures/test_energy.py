"""The energy budget (energy.py): energies against MuJoCo's own and a spin known by hand, and the
budget's balance on whole swings, flexible and rigid."""

import mujoco
import pytest

from swing_mjx import config
from swing_mjx.evaluation import analysis
from swing_mjx.measures import energy
from swing_mjx.measures.trajectory import Trajectory
from swing_mjx.physics import controls, model, native
from swing_mjx.search import problem

STEP = {"sim": {"integrator": "rk4", "dt": 0.0005}}  # the search's step


def _swing(cfg: config.Config):
    """The config's own swing on the C engine, as the report reads it."""
    prob = problem.make_problem(cfg)
    genes = controls.unravel(prob.objective.controls, analysis.config_member(prob))
    return analysis.native_swing(prob, genes, cfg, prob.setup.built)[2]


def test_the_tops_spin_by_hand(built):
    """At the top every segment turns at 5 rad/s about Tz. The torso's CM is on Tz and its inertia
    is 0.3655 kg m^2 about every axis: 0.5 x 0.3655 x 5^2 = 4.56875 J."""
    e = energy.states(built.mj, built.qpos_init[None, :], built.qvel_init[None, :])
    torso = built.mj.body("torso").id
    assert e["kinetic"][0, torso] == pytest.approx(0.5 * 0.3655 * 25.0, rel=1e-9)
    assert e["strain"][0] == 0.0


def test_energies_match_mujocos_own(built, cfg):
    """Summed over the bodies, the kinetic energy and the potential plus strain energy are MuJoCo's
    `mjENBL_ENERGY` values at every sampled state of a swing."""
    rows, qpos, qvel = native.trajectory(built, cfg, controls.from_config(controls.Timing, cfg.timing), 600)
    m = built.mj
    m_on = mujoco.MjModel.from_xml_string(model.mjcf(cfg, built.geom, built.rigid))
    m_on.jnt_stiffness[:], m_on.dof_damping[:] = m.jnt_stiffness, m.dof_damping
    m_on.opt.enableflags |= mujoco.mjtEnableBit.mjENBL_ENERGY
    d = mujoco.MjData(m_on)
    picks = [0, 150, 300, 599]
    e = energy.states(m, qpos[picks], qvel[picks])
    assert e["strain"][-1] > 0.1  # the shaft is bent by then
    for i, k in enumerate(picks):
        d.qpos[:], d.qvel[:] = qpos[k], qvel[k]
        mujoco.mj_forward(m_on, d)
        assert e["kinetic"][i].sum() == pytest.approx(d.energy[1], rel=1e-9)
        assert e["potential"][i] + e["strain"][i] == pytest.approx(d.energy[0], rel=1e-9)


@pytest.mark.parametrize("flex", ["R", "rigid"])
def test_the_budget_balances_on_a_whole_swing(flex):
    """Work in, less the damping, is the energy gained, to a hundredth of a joule in ~300 J: every
    joint torque and every store is counted (measured: 0.0017 J at this step, the damping's
    trapezoid; 0.0003 J at the report's 0.2 ms). A rigid club stores and damps nothing."""
    cfg = config.merge(config.load("configs/paper.toml"), STEP | {"shaft": {"flex": flex}})
    traj = _swing(cfg)
    assert traj.t_impact is not None
    b = energy.budget(traj, cfg.passive)
    put_in = sum(b["work_j"].values())
    assert put_in > 100.0
    assert abs(b["closure_j"]) < 1e-2
    assert b["work_j"]["torso"] > 50.0  # the torso's generator does the most work in every swing here
    if flex == "rigid":
        assert b["strain_peak_j"] == b["strain_at_impact_j"] == b["damping_loss_j"] == 0.0
    else:
        assert b["strain_peak_j"] > b["strain_at_impact_j"] > 0.0
        assert b["damping_loss_j"] > 0.0


def test_a_budget_without_impact_is_none(built, cfg):
    rows, qpos, qvel = native.trajectory(built, cfg, controls.from_config(controls.Timing, cfg.timing), 10)
    assert energy.budget(Trajectory(built, rows, qpos, qvel, None), cfg.passive) is None


def test_the_text_line_names_what_went_where():
    b = {
        "work_j": {"torso": 150.0, "shoulder": 50.0, "arm": 1.0, "wrist": 70.0, "wrist_stops": -1.0},
        "kinetic_at_impact_j": {
            "torso": 2.0,
            "arm": 60.0,
            "hand_and_grip": 40.0,
            "shaft": 13.0,
            "head": 195.0,
        },
        "strain_peak_j": 8.8,
        "strain_peak_time_s": 0.298,
        "strain_at_impact_j": 1.3,
        "damping_loss_j": 5.3,
    }
    line = energy.format_energy(b)
    assert "work 270 J" in line and "the head 195 J of 310 kinetic" in line
    assert "peak 8.8 J at 0.298 s" in line and "5.3 damped" in line
