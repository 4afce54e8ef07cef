"""Names shared by the config, the MJCF and the measures (MacKenzie & Sprigings 2009, sec. 2.2).

The four joints driven by torque generators, in the paper's order; the
club's four bodies and its six shaft joints (lead/lag `x` and toe-up/down `y` at each of the three
shaft joints). MuJoCo's wrist angle is `Q_Wrist - 180 deg` (0 = arm and club in line):
`PAPER_OFFSET` turns the first four joint values into the paper's angles.
"""

from __future__ import annotations

import numpy as np

JOINTS = ("torso", "shoulder", "arm", "wrist")
CLUB_BODIES = ("club_proximal", "club_mid1", "club_mid2", "club_distal")
SHAFT_JOINTS = ("s1x", "s1y", "s2x", "s2y", "s3x", "s3y")
PAPER_OFFSET = np.array([0.0, 0.0, 0.0, np.pi])  # paper angles = qpos[:4] + PAPER_OFFSET
