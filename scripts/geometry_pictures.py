"""Pictures of the model's top-of-backswing and address poses (docs/poses_DATE.png, DATE the day it is drawn).

Usage: python scripts/geometry_pictures.py [CONFIG] [--set key=value ...]
"""

import argparse
import datetime

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import mujoco
import numpy as np

from swing_mjx import config
from swing_mjx.physics import model, outcomes


def main(path: str | None, sets: list[str]) -> None:
    cfg = config.load(path, sets)
    b = model.build(cfg)
    m, d, c = b.mj, mujoco.MjData(b.mj), outcomes.consts_from(b)
    poses = {
        "top (0, 20, 0, 70)": np.deg2rad(cfg.initial.q_deg),
        "address ({:.0f}, {:.0f}, {:.0f}, {:.0f})".format(*np.rad2deg(b.address_q)): b.address_q,
    }
    fig, axs = plt.subplots(1, 3, figsize=(15, 5.5))
    views = [
        (0, 2, "face on (x right, z up)"),
        (1, 2, "down the line (y right, z up)"),
        (0, 1, "from above (x, y)"),
    ]
    for (name, q), col in zip(poses.items(), ("tab:blue", "tab:red")):
        d.qpos[:] = model.paper_q_to_qpos(q, m.nq)
        mujoco.mj_forward(m, d)
        p = outcomes.skeleton(d.xpos, d.xmat, c)
        s = dict(zip(outcomes.FIELDS, outcomes.sample(d.xpos, d.xmat, d.cvel, d.subtree_com, c, xp=np)))
        print(
            f"{name}: clubhead {np.round(p[7], 3)}, wrist {np.round(p[3], 3)}, swing plane {s['plane']:.1f} deg"
        )
        # Sz (dashed, from the lead shoulder) and the wrist axis (dotted, from the wrist), 0.25 m long
        jnt = {
            n: d.xmat[m.joint(n).bodyid[0]].reshape(3, 3) @ m.jnt_axis[m.joint(n).id]
            for n in ("shoulder", "wrist")
        }
        for ax, (i, j, title) in zip(axs, views):
            for n, start, style in (("shoulder", p[2], "--"), ("wrist", p[3], ":")):
                end = start + 0.25 * jnt[n]
                ax.plot([start[i], end[i]], [start[j], end[j]], style, color=col, lw=1.5)
            ax.plot(p[:3, i], p[:3, j], "-o", color="0.3", lw=3)
            ax.plot(p[2:4, i], p[2:4, j], "-o", color=col, lw=3, label=name if ax is axs[0] else None)
            ax.plot(p[3:8, i], p[3:8, j], "-", color=col, lw=1.5)
            ax.plot(p[7:9, i], p[7:9, j], "-", color="k", lw=3)
            ax.set_title(title)
    hub = b.geom.hub
    for ax, (i, j, _) in zip(axs, views):
        ax.plot(b.ball[i], b.ball[j], "o", color="orange", ms=9)
        ax.plot([hub[i], hub[i] - 0.6 * b.geom.tz[i]], [hub[j], hub[j] - 0.6 * b.geom.tz[j]], "k:", lw=1)
        ax.set_aspect("equal")
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=8, loc="lower left")
    fig.suptitle(
        "Model poses: torso (grey), lead arm (colour), club (thin), clubhead and toe (black), ball (orange),\n"
        "Tz (black dotted), Sz from the lead shoulder (dashed), wrist axis from the wrist (dotted)"
    )
    fig.tight_layout()
    fig.savefig(f"docs/poses_{datetime.date.today().isoformat()}.png", dpi=80)


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", nargs="?", help="a TOML config (default: the built-in default)")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = parser.parse_args()
    main(args.config, args.set)
