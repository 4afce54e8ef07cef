"""A swing to watch: the stick figure and club as an animated GIF, down the line and face on.

Drawn with matplotlib (Agg) and written with Pillow, so it needs no OpenGL and runs on a headless
machine; MuJoCo's viewer on the run's `model.xml` stays the interactive way. The frames come from
the run's saved stick figure (`trajectory.npz`, `skeleton`: outcomes.skeleton's nine points, top of
the backswing to impact) every `every` seconds, the impact frame last and marked, with the
clubhead's path so far.

The shaft's deflection can be exaggerated by a factor `exaggeration`: the club's points beyond the grip
(Club_Mid2's and Club_Distal's joints, the clubhead point r_c) are moved to `rigid + e (p - rigid)`,
`rigid` where a straight club would put them (along Club_Proximal's axis, at their distances from
the grip at the top, where the shaft is straight), and the toe moves with r_c. `e = 1` is the swing
as simulated, `e = 0` the club as if rigid.
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402

from .. import rundir
from . import plots

GRIP, MID1, RC, TOE = 3, 4, 7, 8  # outcomes.skeleton's points: the wrist (grip), ..., r_c, the toe
BENT = (5, 6, 7)  # the points a bent shaft moves


def exaggerate(points: np.ndarray, exaggeration: float) -> np.ndarray:
    """The stick figures (T, 9, 3) with the shaft's deflection scaled by `exaggeration` (module docstring)."""
    p = np.array(points, dtype=float)
    axis = p[:, MID1] - p[:, GRIP]
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    reach = np.linalg.norm(p[0, BENT] - p[0, GRIP], axis=1)  # at the top: the shaft is straight
    rigid = p[:, GRIP, None, :] + axis[:, None, :] * reach[None, :, None]
    moved = rigid + exaggeration * (p[:, BENT] - rigid)
    p[:, TOE] += moved[:, -1] - p[:, RC]
    p[:, BENT] = moved
    return p


def frames(times: np.ndarray, every: float) -> np.ndarray:
    """Indices of the frames: every `every` s from the first sample, and the last (impact)."""
    pick = np.searchsorted(times, np.arange(times[0], times[-1], every)).clip(0, len(times) - 1)
    return np.unique(np.append(pick, len(times) - 1))


VIEWS = ((1, 2, "down the line", -1), (0, 2, "face on", 1))


def _draw(axs, p: np.ndarray, path: np.ndarray, ball: np.ndarray, lims: list, title: str, tz=None) -> None:
    for ax, (i, j, name, flip), lim in zip(axs, VIEWS, lims):
        ax.clear()
        x, z = (flip * p[:, i], p[:, j])
        plots.spine(ax, p[1], tz, i, j, flip)
        plots.standing_figure(ax, lim[0][1] - 0.3)
        ax.plot(x[:3], z[:3], "-", color="0.4", lw=3)  # shoulders through the hub
        ax.plot(x[2:4], z[2:4], "-", color="tab:blue", lw=3)  # the lead arm
        ax.plot(x[3:8], z[3:8], "-o", color="tab:red", lw=1.5, ms=2)  # the club to r_c
        ax.plot(x[7:9], z[7:9], "-", color="k", lw=3)  # the head, toward the toe
        ax.plot(flip * path[:, i], path[:, j], "-", color="tab:orange", lw=0.8, alpha=0.7)
        ax.plot(flip * ball[i], ball[j], "o", color="orange", ms=7)
        ax.axhline(0, color="green", lw=1)
        ax.set_xlim(*lim[0])
        ax.set_ylim(*lim[1])
        ax.set_aspect("equal")
        ax.set_title(name, fontsize=9)
        ax.grid(alpha=0.3)
    axs[0].figure.suptitle(title, fontsize=10)


def _limits(points: np.ndarray, ball: np.ndarray) -> list:
    out = []
    for i, j, _, flip in VIEWS:
        xs = np.append(flip * points[:, :, i].ravel(), flip * ball[i])
        zs = np.append(points[:, :, j].ravel(), [ball[j], 0.0, 1.1 * plots.GOLFER_HEIGHT_M])
        pad = 0.1
        out.append(
            ((xs.min() - pad, xs.max() + 0.7), (zs.min() - pad, zs.max() + pad))
        )  # room for the standing figure
    return out


def animate(
    points: np.ndarray,
    times: np.ndarray,
    ball: np.ndarray,
    out: Path,
    every: float = 0.005,
    exaggeration: float = 1.0,
    impact: bool = True,
    fps: int = 20,
) -> int:
    """Write the GIF `out` (the last frame marked as the impact where `impact`); returns the number
    of frames."""
    pts = exaggerate(points, exaggeration)
    pick = frames(times, every)
    lims = _limits(pts, ball)
    tz = plots.torso_axis_of(pts)
    fig, axs = plt.subplots(1, 2, figsize=(10, 5))
    label = "" if exaggeration == 1 else f", deflection x{exaggeration:g}"

    def update(n: int):
        k = pick[n]
        last = n == len(pick) - 1
        title = f"t = {times[k]:.3f} s{label}" + ("   IMPACT" if last and impact else "")
        _draw(axs, pts[k], pts[: k + 1, RC], ball, lims, title, tz)
        return []

    anim = animation.FuncAnimation(fig, update, frames=len(pick), blit=False)
    anim.save(str(out), writer=animation.PillowWriter(fps=fps))
    plt.close(fig)
    return len(pick)


class AnimateError(rundir.RunDirError):
    """Bad input to `animate`; the message is one line."""


def from_run(
    run_dir: Path, out: Path, every: float = 0.005, exaggeration: float = 1.0, force: bool = False
) -> int:
    """The GIF of a finished run directory's swing (its `trajectory.npz`); an existing `out` is
    kept unless `force`."""
    src = rundir.RunDir(run_dir).trajectory()
    if not src.is_file():
        raise AnimateError(f"'{run_dir}': no {src.name} (not a finished optimise or simulate run)")
    if every <= 0 or not np.isfinite(every):
        raise AnimateError(f"--every: must be a positive number of seconds (got {every})")
    if exaggeration < 0 or not np.isfinite(exaggeration):
        raise AnimateError(f"--exaggerate: must be 0 (a rigid club) or more (got {exaggeration})")
    if out.suffix.lower() != ".gif":
        raise AnimateError(f"'{out}': the animation is a GIF (name it .gif)")
    if out.exists() and not force:
        raise AnimateError(f"'{out}' exists: give another --out, or --force to replace it")
    with np.load(src) as z:
        points, samples, ball, t_imp = z["skeleton"], z["samples"], z["ball"], float(z["impact_time_s"])
    times = samples[: len(points), 0]
    tmp = out.with_name(out.stem + ".tmp.gif")
    n = animate(points, times, ball, tmp, every, exaggeration, impact=bool(np.isfinite(t_imp)))
    tmp.replace(out)
    return n
