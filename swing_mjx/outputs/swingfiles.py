"""One swing's files: its trajectory (.npz, .csv with units, OpenSim .mot), the model (MJCF), the
paper's figures 6-9, the strobe and the speed-source figure.
"""

from __future__ import annotations

from pathlib import Path

import jax.numpy as jnp
import mujoco
import numpy as np

from .. import config, rundir
from ..measures import loads
from ..measures.trajectory import Trajectory
from ..physics import outcomes, simulate
from ..physics.ball import flight, impact
from ..search import problem
from . import export, plots


def skeleton_points(built, qpos: np.ndarray) -> np.ndarray:
    m = built.mj
    d = mujoco.MjData(m)
    c = outcomes.consts_from(built)
    pts = np.zeros((len(qpos), 9, 3))
    for k, q in enumerate(qpos):
        d.qpos[:] = q
        mujoco.mj_kinematics(m, d)
        pts[k] = outcomes.skeleton(d.xpos, d.xmat, c)
    return pts


def write_swing(out: Path, prob: problem.Problem, traj: Trajectory, rep: dict, name: str = "") -> list[Path]:
    """One swing's files: trajectory (.npz, .csv with units, OpenSim .mot; the npz also holds the
    grip's load, measures/loads.py), the model (MJCF), figures 6-9, the grip's load beside fig. 9,
    the strobe and the speed-source figure."""
    out.mkdir(parents=True, exist_ok=True)
    rows, qpos, qvel = traj.rows, traj.qpos, traj.qvel
    t_imp = rep["impact_time_s"]
    n = len(rows) if t_imp is None else int(np.searchsorted(rows[:, 0], t_imp)) + 1
    n = min(n, int(np.argmin(np.isfinite(rows).all(axis=1))) or n)  # a diverged swing: up to it
    built = prob.setup.built
    pts = skeleton_points(built, qpos[:n])
    grip = loads.grip_series(built, rows[:n], qpos[:n], qvel[:n], prob.cfg.passive)
    np.savez_compressed(
        rundir.RunDir(out).trajectory("npz", name),
        columns=np.array(simulate.COLUMNS),
        units=np.array(simulate.UNITS),
        samples=rows,
        qpos=qpos,
        skeleton=pts,
        grip_load=grip,
        grip_load_columns=np.array(loads.COMPONENTS),
        ball=built.ball,
        impact_time_s=np.nan if t_imp is None else t_imp,
    )
    rd = rundir.RunDir(out)
    export.trajectory_csv(rd.trajectory("csv", name), rows)
    export.motion_file(rd.trajectory("mot", name), rows[:, 0], qpos)
    rd.model.write_text(export.model_xml(prob.cfg))
    return draw_swing(out, rows, pts, built.ball, rep, name, prob.cfg.ball, grip)


def draw_swing(
    out: Path,
    rows: np.ndarray,
    pts: np.ndarray,
    ball: np.ndarray,
    rep: dict,
    name: str = "",
    ball_cfg: config.Ball | None = None,
    grip: np.ndarray | None = None,
) -> list[Path]:
    t_imp = rep["impact_time_s"]
    paths = plots.swing_figures(rows, out, t_imp)
    if grip is not None and len(grip):
        paths.append(plots.grip_loads(rows, grip, out, t_imp))
    paths.append(plots.strobe(pts, rows[: len(pts), 0], ball, out))
    paths.append(plots.speed_sources(rep, out))
    if rep.get("ball") and ball_cfg is not None:  # objective `carry`: the ball's flight
        b = rep["ball"]
        lc = impact.Launch(jnp.asarray(b["launch_velocity_mps"]), jnp.asarray(b["launch_spin_rad_s"]))
        paths.append(plots.ball_flight(np.asarray(flight.trajectory(lc, ball_cfg)), b, out))
    return paths


SWING_FILES = (
    "config.toml, provenance.json, trajectory.npz/.csv/.mot, model.xml, fig6-9, fig9b (grip loads), strobe, "
    "speed_sources"
)
