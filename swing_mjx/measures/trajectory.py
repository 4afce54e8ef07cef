"""One simulated swing as the measures read it: the model it ran on and its states, sample by sample.

A `Trajectory` is what crosses from the simulation to the measures (contributions, checks,
posture, grip loads, energy): the compiled model (`model.Built`), the rows (simulate.COLUMNS: time,
joint angles and speeds, torques, the clubhead's point and velocity, the shaft's deflection), the
MuJoCo states `qpos` and `qvel` of the same samples, and the time of impact (None: the clubhead
never reached the ball). Each measure's `report(traj, ...)` reads what it needs of it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..physics import model
from ..physics.simulate import COL


@dataclass(frozen=True)
class Trajectory:
    built: model.Built
    rows: np.ndarray  # (n, len(simulate.COLUMNS))
    qpos: np.ndarray  # (n, nq)
    qvel: np.ndarray  # (n, nv)
    t_impact: float | None  # s; None without an impact

    @property
    def times(self) -> np.ndarray:
        """Each sample's time (s)."""
        return self.rows[:, COL["t"]]
