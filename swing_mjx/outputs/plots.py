"""Figures: the paper's figures 6-9 for one swing, a stick-figure strobe, convergence and sweeps."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ..measures import kinematics
from ..physics.simulate import COL

JOINT_LABELS = ("Torso", "Shoulder", "Arm", "Wrist")


def _upto(rows: np.ndarray, t_end: float | None) -> np.ndarray:
    if t_end is None:
        return rows
    return rows[rows[:, COL["t"]] <= t_end + 1e-9]


def _impact(ax, t_impact: float | None) -> None:
    if t_impact is not None:
        ax.axvline(t_impact, color="r", ls="--", lw=0.8, label="impact")


def swing_figures(rows: np.ndarray, out: Path, t_impact: float | None, title: str = "") -> list[Path]:
    """Figures 7 (angles, clubhead velocity, torques), 8 (swing plane), 9 (shaft deflection) and
    the camera-projected angles with the radial wrist force; impact marked (red dashes)."""
    r = _upto(rows, t_impact)
    return [
        _fig7(r, out, t_impact, title),
        _fig8(r, out, t_impact),
        _fig9(r, out, t_impact),
        _camera_angles(r, out, t_impact),
    ]


def _fig7(r: np.ndarray, out: Path, t_impact: float | None, title: str) -> Path:
    t = r[:, COL["t"]]
    fig, axs = plt.subplots(3, 1, figsize=(7, 9), sharex=True)
    for j, lab in zip(("torso", "shoulder", "arm", "wrist"), JOINT_LABELS):
        axs[0].plot(t, r[:, COL[f"q_{j}"]], label=f"Q_{lab}")
    axs[0].set_ylabel("angle (deg)")
    for k, lab in (("v_x", "Gx"), ("v_y", "Gy"), ("v_z", "Gz")):
        axs[1].plot(t, r[:, COL[k]], label=lab)
    axs[1].set_ylabel("clubhead velocity (m/s)")
    for j, lab in zip(("torso", "shoulder", "arm", "wrist"), JOINT_LABELS):
        axs[2].plot(t, r[:, COL[f"tau_{j}"]], label=f"M_{lab}")
    axs[2].set_ylabel("muscle torque (N m)")
    axs[2].set_xlabel("time (s)")
    axs[0].set_title(title or "Segment angles, clubhead velocity and torques (cf. paper fig. 7)")
    for ax in axs:
        _impact(ax, t_impact)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
    return save(fig, out / "fig7_angles_velocity_torques.png")


def _fig8(r: np.ndarray, out: Path, t_impact: float | None) -> Path:
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(r[:, COL["t"]], r[:, COL["plane"]])
    _impact(ax, t_impact)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("left-arm swing plane angle (deg, from -Gy)")
    ax.set_title("Swing plane (cf. paper fig. 8)")
    ax.grid(alpha=0.3)
    return save(fig, out / "fig8_swing_plane.png")


def _fig9(r: np.ndarray, out: Path, t_impact: float | None) -> Path:
    t = r[:, COL["t"]]
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(t, 100 * r[:, COL["toe"]], label="toe-up (+) / toe-down (-)")
    ax.plot(t, 100 * r[:, COL["lead"]], label="lead (+) / lag (-)")
    ax.axhline(0, color="k", lw=0.5)
    _impact(ax, t_impact)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("clubhead deflection (cm)")
    ax.set_title("Shaft deflection (cf. paper fig. 9)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return save(fig, out / "fig9_shaft_deflection.png")


def grip_loads(rows: np.ndarray, series: np.ndarray, out: Path, t_impact: float | None) -> Path:
    """The arm's force and couple on the hand and grip at the wrist, in the club's frame
    (measures/loads.py), through the downswing, with the shaft's toe-up deflection beside the
    couples (it follows the couple about the face normal, the wrist hinge's axis)."""
    n = min(len(_upto(rows, t_impact)), len(series))  # a diverged swing's series stops where it did
    t, s = rows[:n, COL["t"]], series[:n]
    fig, axs = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for j, lab in enumerate(("pull toward the hands", "toward the toe", "toward the face (lead)")):
        axs[0].plot(t, s[:, j], label=lab)
    axs[0].set_ylabel("force on the grip (N)")
    axs[0].set_title("What the arm applies to the hand and grip at the wrist (club frame)")
    for j, lab in zip(
        (3, 4, 5), ("swinging the head to the toe", "... to the face (lead)", "about the shaft")
    ):
        axs[1].plot(t, s[:, j], label=lab)
    axs[1].set_ylabel("couple on the grip (N m)")
    twin = axs[1].twinx()
    twin.plot(t, 100 * rows[:n, COL["toe"]], "k:", label="toe-up deflection (cm, right axis)")
    twin.set_ylabel("toe-up deflection (cm)")
    axs[1].set_xlabel("time (s)")
    h1, l1 = axs[1].get_legend_handles_labels()
    h2, l2 = twin.get_legend_handles_labels()
    axs[1].legend(h1 + h2, l1 + l2, fontsize=8)
    axs[0].legend(fontsize=8)
    for ax in axs:
        _impact(ax, t_impact)
        ax.axhline(0, color="k", lw=0.5)
        ax.grid(alpha=0.3)
    return save(fig, out / "fig9b_grip_loads.png")


def _camera_angles(r: np.ndarray, out: Path, t_impact: float | None) -> Path:
    t = r[:, COL["t"]]
    fig, ax = plt.subplots(figsize=(7, 4))
    for k, lab in (("ang_torso", "torso"), ("ang_arm", "arm"), ("ang_club", "club")):
        ax.plot(t, np.unwrap(np.deg2rad(r[:, COL[k]])) * 180 / np.pi, label=lab)
    ax2 = ax.twinx()
    ax2.plot(t, r[:, COL["radial"]], "k:", label="radial wrist force (N, right axis)")
    ax2.set_ylabel("radial force at the wrist (N)")
    _impact(ax, t_impact)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("2D angle from image right (deg)")
    ax.set_title("Camera-projected angles and radial wrist force of this swing")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    return save(fig, out / "fig6_camera_angles_radial_force.png")


# The paper's golfer (1.83 m) standing, for scale, in Drillis & Contini's fractions of the height
# (top of the head 1, chin 0.870, shoulders 0.818, hips 0.530, knees 0.285, hanging wrists 0.485,
# shoulder breadth 0.259). The spine from the hub to the hips (0.29 of the height) is drawn along
# the torso's axis Tz: the model has no pelvis, so that line is a picture, not a segment.
GOLFER_HEIGHT_M = 1.83
SPINE_M = 0.29 * GOLFER_HEIGHT_M


def torso_axis_of(points: np.ndarray) -> np.ndarray | None:
    """Tz from the stick figures (T, 9, 3): the shoulder line turns about it, so it is normal to
    the first and last shoulder lines (pointing up); None where the torso did not turn."""
    first, last = points[0, 2] - points[0, 0], points[-1, 2] - points[-1, 0]
    normal = np.cross(first, last)
    size = np.linalg.norm(normal)
    if size < 1e-6 * np.linalg.norm(first) * np.linalg.norm(last):
        return None
    normal /= size
    return -normal if normal[2] < 0 else normal


def spine(ax, hub: np.ndarray, tz: np.ndarray | None, i: int, j: int, flip: int) -> None:
    """The spine from the hub down Tz to the hips (SPINE_M; a picture, not a segment)."""
    if tz is None:
        return
    hips = hub - SPINE_M * tz
    ax.plot([flip * hub[i], flip * hips[i]], [hub[j], hips[j]], "-", color="0.6", lw=4, alpha=0.6)


def standing_figure(ax, x0: float, height: float = GOLFER_HEIGHT_M) -> None:
    """A stick figure of `height` standing on the ground at `x0`, for scale."""
    f = height
    w = 0.259 * f / 2
    head = plt.Circle((x0, 0.935 * f), 0.065 * f, fill=False, color="0.5", lw=1)
    ax.add_patch(head)
    lines = [
        ((x0, x0), (0.870 * f, 0.530 * f)),  # neck to hips
        ((x0 - w, x0 + w), (0.818 * f, 0.818 * f)),  # shoulders
        ((x0 - w, x0 - w), (0.818 * f, 0.485 * f)),  # arms
        ((x0 + w, x0 + w), (0.818 * f, 0.485 * f)),
        ((x0, x0 - 0.06 * f), (0.530 * f, 0.0)),  # legs
        ((x0, x0 + 0.06 * f), (0.530 * f, 0.0)),
    ]
    for xs, zs in lines:
        ax.plot(xs, zs, "-", color="0.5", lw=1)
    ax.text(x0, 1.02 * f, f"{f:g} m", ha="center", fontsize=7, color="0.4")


def strobe(points: np.ndarray, times: np.ndarray, ball: np.ndarray, out: Path, every: float = 0.02) -> Path:
    """Stick figures (points (T, 9, 3) from outcomes.skeleton) down the line and face on, over
    the ground, with the spine at the top and at impact and the golfer standing beside, to scale."""
    fig, axs = plt.subplots(1, 2, figsize=(12, 6))
    pick = np.unique(
        np.searchsorted(times, np.arange(times[0], times[-1] + 1e-9, every)).clip(0, len(times) - 1)
    )
    pick = np.append(pick, len(times) - 1)
    cmap = plt.get_cmap("viridis")
    views = ((1, 2, "down the line (looking toward the target, +Gx into the page)", -1), (0, 2, "face on", 1))
    tz = torso_axis_of(points)
    for ax, (i, j, name, flip) in zip(axs, views):
        for n, k in enumerate(pick):
            p = points[k]
            col = cmap(n / max(len(pick) - 1, 1))
            x = flip * p[:, i] if i == 1 else p[:, i]
            if n in (0, len(pick) - 1):  # the spine at the top and at impact
                spine(ax, p[1], tz, i, j, flip)
            ax.plot(x[:3], p[:3, j], "-", color="0.4", lw=2)
            ax.plot(x[2:4], p[2:4, j], "-", color=col, lw=2)
            ax.plot(x[3:8], p[3:8, j], "-", color=col, lw=1)
            ax.plot(x[7:9], p[7:9, j], "-", color="k", lw=2)
        bx = flip * ball[i] if i == 1 else ball[i]
        ax.plot(bx, ball[j], "o", color="orange", ms=8, label="ball")
        reach = (flip * points[:, :, i] if i == 1 else points[:, :, i]).max()
        standing_figure(ax, max(reach, bx) + 0.4)
        ax.axhline(0, color="green", lw=1)
        ax.set_aspect("equal")
        ax.set_title(name, fontsize=9)
        ax.set_xlabel("-Gy (m)" if i == 1 else "Gx (m)")
        ax.set_ylabel("Gz (m)")
        ax.grid(alpha=0.3)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(times[pick[0]], times[pick[-1]]))
    fig.colorbar(sm, ax=axs, shrink=0.8, label="time (s): top of the backswing (dark) to impact (light)")
    fig.suptitle(f"Strobe every {1000 * every:.0f} ms")
    return save(fig, out / "strobe.png", tight=False)  # the colour bar's axes: no tight layout


def _energy_panel(ax, budget: dict | None) -> None:
    """The energy budget's kinetic energy at impact by segment, beside the shaft's strain peak and
    what its damping took (measures/energy.py)."""
    if not budget:
        ax.text(0.5, 0.5, "no impact: no budget", ha="center", transform=ax.transAxes)
        return
    kinetic = budget["kinetic_at_impact_j"]
    names = [k.replace("_", " ") for k in kinetic] + ["shaft strain\n(peak)", "shaft\ndamped"]
    vals = [*kinetic.values(), budget["strain_peak_j"], budget["damping_loss_j"]]
    ax.bar(range(len(vals)), vals, color=["C0"] * len(kinetic) + ["C1", "C3"])
    ax.set_xticks(range(len(vals)), names, fontsize=7)
    ax.set_ylabel("energy (J)")
    ax.set_title(
        f"Kinetic energy at impact by segment (work in {sum(budget['work_j'].values()):.0f} J)", fontsize=9
    )
    ax.grid(alpha=0.3, axis="y")


def speed_sources(rep: dict, out: Path) -> Path:
    """Clubhead velocity at impact split by source, each generator's work up to impact, and where
    the energy is at impact."""
    fig, axs = plt.subplots(1, 3, figsize=(16, 4.5), gridspec_kw={"width_ratios": [3, 2, 3]})
    split = rep.get("velocity_contribution_mps")
    ax = axs[0]
    if split:
        names = list(split)
        vals = np.array([split[k] for k in names])
        w = 0.26
        for i, lab in enumerate(("Gx", "Gy", "Gz")):
            ax.bar(np.arange(len(names)) + (i - 1) * w, vals[:, i], w, label=lab)
        total = rep["clubhead_velocity_mps"]
        ax.set_xticks(range(len(names)), names)
        ax.set_title(
            "Clubhead velocity at impact by source (sum: Gx {:.1f}, Gy {:.1f}, Gz {:.1f} m/s)".format(*total),
            fontsize=9,
        )
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "no impact: no split", ha="center", transform=ax.transAxes)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_ylabel("velocity (m/s)")
    ax.grid(alpha=0.3, axis="y")
    work = rep["generator_work_j"]
    axs[1].bar(range(len(work)), list(work.values()), color="0.5")
    axs[1].set_xticks(range(len(work)), [f"M_{k.capitalize()}" for k in work])
    axs[1].axhline(0, color="k", lw=0.5)
    axs[1].set_ylabel("work up to impact (J)")
    axs[1].set_title("Work of each torque generator", fontsize=9)
    axs[1].grid(alpha=0.3, axis="y")
    _energy_panel(axs[2], rep.get("energy_budget_j"))
    return save(fig, out / "speed_sources.png")


def convergence(hist: np.ndarray, out: Path, unit: str = "m/s") -> Path:
    """hist columns: generation, best, mean, worst (finite members); `unit` the objective's."""
    fig, ax = plt.subplots(figsize=(7, 4))
    ax.plot(hist[:, 0], hist[:, 1], label="best")
    ax.plot(hist[:, 0], hist[:, 2], label="mean")
    ax.set_xlabel("generation")
    ax.set_ylabel(f"fitness ({unit})")
    ax.legend()
    ax.grid(alpha=0.3)
    ax.set_title("Convergence")
    return save(fig, out / "convergence.png")


def save(fig, path: Path, tight: bool = True) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    if tight:
        fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def sweep_figures(table: list, cols: tuple, curves: dict, out: Path) -> list[Path]:
    """Deflection curves of one fixed swing per flex; speed, loft and face angle against cpm."""
    ci = {c: i for i, c in enumerate(cols)}
    fig, axs = plt.subplots(2, 1, figsize=(7, 7), sharex=True)
    for f, (rows, t_imp) in curves.items():
        r = _upto(rows, t_imp)
        axs[0].plot(r[:, COL["t"]], 100 * r[:, COL["toe"]], label=f)
        axs[1].plot(r[:, COL["t"]], 100 * r[:, COL["lead"]], label=f)
    axs[0].set_ylabel("toe-up (+) deflection (cm)")
    axs[1].set_ylabel("lead (+) deflection (cm)")
    axs[1].set_xlabel("time (s)")
    axs[0].legend(fontsize=8)
    axs[0].set_title("One fixed swing with each shaft")
    for ax in axs:
        ax.grid(alpha=0.3)
    paths = [save(fig, out / "sweep_deflections.png")]
    fig, axs = plt.subplots(1, 3, figsize=(13, 4))
    for kind, mk in (("optimised", "o-"), ("fixed", "s--")):
        rs = [r for r in table if r[ci["run"]] == kind and np.isfinite(r[ci["cpm"]])]
        cpm = [r[ci["cpm"]] for r in rs]
        for ax, key, lab in zip(
            axs,
            ("gx", "loft_deg", "face_deg"),
            ("Gx at impact (m/s)", "dynamic loft (deg)", "face angle (deg, open +)"),
        ):
            ax.plot(cpm, [np.nan if r[ci[key]] is None else r[ci[key]] for r in rs], mk, label=kind)
            ax.set_xlabel("shaft frequency (cpm)")
            ax.set_ylabel(lab)
            ax.grid(alpha=0.3)
    rigid = [r for r in table if r[ci["flex"]] == "rigid"]
    for r in rigid:
        for ax, key in zip(axs, ("gx", "loft_deg", "face_deg")):
            if r[ci[key]] is not None and np.isfinite(r[ci[key]]):
                ax.axhline(r[ci[key]], color="k", ls=":", lw=1, label="rigid club (optimised)")
    axs[0].legend(fontsize=8)
    paths.append(save(fig, out / "sweep_vs_cpm.png"))
    return paths


def golfer_fit(golfer, rows: np.ndarray, out: Path) -> Path:
    """A swing's 2D angles (its samples, simulate.COLUMNS) against the golfer's data and fits
    (kinematics.GolferFit), with the residual to the fits below (paper fig. 6), in downswing time:
    from the model's own first torso turn toward the target when the golfer's starts at its own."""
    r = np.array(rows, dtype=float)
    if golfer.from_torso:
        r = r[kinematics.downswing_start(r[:, COL["ang_torso"]]) :]
        r[:, COL["t"]] -= r[0, COL["t"]]
    r = _upto(r, golfer.t_end)
    fig, (ax, res) = plt.subplots(2, 1, figsize=(7, 7), sharex=True, gridspec_kw={"height_ratios": [3, 1.3]})
    for k, (key, lab) in enumerate((("ang_torso", "torso"), ("ang_arm", "arm"), ("ang_club", "club"))):
        fit = np.polyval(golfer.coef[k], r[:, COL["t"]])
        model = fit + (np.mod(r[:, COL[key]] - fit + 180.0, 360.0) - 180.0)
        line = ax.plot(r[:, COL["t"]], model, label=f"model {lab}")[0]
        c = line.get_color()
        ax.plot(golfer.t, golfer.raw[:, k], ".", ms=2, color=c, alpha=0.4, label=f"golfer {lab} (raw)")
        ax.plot(
            golfer.t, golfer.angles[:, k], "-", color=c, lw=0.6, alpha=0.6, label=f"golfer {lab} (filtered)"
        )
        ax.plot(
            golfer.t,
            np.polyval(golfer.coef[k], golfer.t),
            "--",
            color=c,
            lw=1,
            label=f"fit R2={golfer.r2[k]:.4f}",
        )
        res.plot(r[:, COL["t"]], model - fit, color=c, label=lab)
    ax.set_ylabel("2D angle from image right (deg)")
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    ax.set_title("Validation: model against the golfer (cf. paper fig. 6)")
    res.axhline(0, color="k", lw=0.5)
    res.set_xlabel("downswing time (s)")
    res.set_ylabel("model - golfer fit (deg)")
    res.legend(fontsize=7, ncol=3)
    res.grid(alpha=0.3)
    return save(fig, out / "validation_fit.png")


def ball_flight(traj: np.ndarray, ball: dict, out: Path) -> Path:
    """The ball's flight (states from ball.flight.trajectory: x, y, z first) side on and from above,
    up to its landing, with the fairway's edges where the report gives them."""
    n = int(np.argmax((traj[1:, 2] <= 0) & (traj[:-1, 2] > 0))) + 2 if ball["landed"] else len(traj)
    t = traj[:n]
    fig, (side, top) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    side.plot(t[:, 0], np.maximum(t[:, 2], 0.0))
    side.set_ylabel("height (m)")
    side.set_title(
        f"carry {ball['carry_m']:.1f} m, apex {ball['apex_m']:.1f} m, lateral {ball['lateral_m']:+.1f} m "
        f"(launch {ball['ball_speed_mps']:.1f} m/s, {ball['launch_angle_deg']:.1f} deg, {ball['backspin_rpm']:.0f} rpm)",
        fontsize=9,
    )
    side.set_aspect("equal", adjustable="datalim")
    top.plot(t[:, 0], t[:, 1])
    top.axhline(0.0, color="k", lw=0.5)
    half = ball.get("fairway_half_width_m")
    if half is not None:  # the fairway's edges about the target line
        for edge in (-half, half):
            top.axhline(edge, color="g", lw=1, ls="--")
        top.text(0.0, half, " fairway", color="g", fontsize=8, va="bottom")
    top.set_ylabel("toward +y (m)")
    top.set_xlabel("toward the target, +x (m)")
    for ax in (side, top):
        ax.grid(alpha=0.3)
    return save(fig, out / "ball_flight.png")
