"""Swings compared: `swing-mjx compare RUN_A RUN_B [...] --out DIR`.

Reads finished run directories (each `best.json` or `summary.json` and `trajectory.npz`) and writes
into DIR, which must be new:

* `compare.png`: the runs' paper angles, clubhead velocity (Gx, Gy, Gz) and the shaft's two
  deflections against time, top of the backswing to impact, one colour per run;
* `compare_strobe.png`: the runs' clubs (grip to clubhead) every 40 ms and at impact, down the line
  and face on, one colour per run, so the swings' shapes lie over each other;
* `compare.csv` and `compare.md`: one row per report figure (Gx, Gy, Gz, impact time, the
  deflections, the face at impact, the penalties, then every paper check's value and pass/fail,
  checks.CHECKS) with a column per run, and, for two runs, their difference (B - A).

Runs are named by their directory's name (their paths where two share one).
"""

from __future__ import annotations

import csv
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .. import rundir
from ..measures import checks
from ..physics.simulate import COL


class CompareError(rundir.RunDirError):
    """Bad input to `compare`; the message is one line."""


def _load(run: Path) -> tuple[dict, np.ndarray, np.ndarray]:
    rd = rundir.RunDir(run)
    found = rd.result()
    if found is None:
        raise CompareError(
            f"'{run}': no {rundir.BEST} or {rundir.SUMMARY} (not a finished optimise or simulate run)"
        )
    res = rundir.read_result(found[1])
    if not rd.trajectory().is_file():
        raise CompareError(f"'{run}': no {rd.trajectory().name}")
    rep = res.get("report", res)
    with np.load(rd.trajectory()) as z:
        rows = z["samples"][: len(z["skeleton"])]
        skeleton = z["skeleton"]
    return rep, rows, skeleton


def _figures(rep: dict) -> dict[str, float | None]:
    v = rep.get("clubhead_velocity_mps") or [None] * 3
    d = rep.get("shaft_deflection_cm") or {}
    out = {"Gx (m/s)": v[0], "Gy (m/s)": v[1], "Gz (m/s)": v[2], "impact time (s)": rep.get("impact_time_s")}
    for k in ("toe_max", "toe_at_impact", "lead_lag_min", "lead_at_impact"):
        out[f"{k} (cm)"] = d.get(k)
    for k in ("face_angle_deg", "dynamic_loft_deg", "lie_change_deg", "fitness"):
        out[k] = rep.get(k)
    out["penalties (m/s)"] = sum((rep.get("penalties") or {}).values()) if rep.get("penalties") else None
    res = rep.get("checks") or {}
    for c in checks.CHECKS:
        r = res.get(c.name)
        out[f"check {c.name}"] = None if r is None else r["value"]
        out[f"pass {c.name}"] = None if r is None else float(r["pass"])
    out["checks passed"] = float(sum(r["pass"] for r in res.values())) if res else None
    return out


def names_of(runs: list[Path]) -> list[str]:
    short = [r.resolve().name for r in runs]
    return short if len(set(short)) == len(short) else [str(r) for r in runs]


def plot(names: list[str], rows: list[np.ndarray], out: Path) -> Path:
    fig, axs = plt.subplots(3, 1, figsize=(8, 10), sharex=True)
    for n, (name, r) in enumerate(zip(names, rows)):
        col = plt.get_cmap("tab10")(n % 10)
        t = r[:, COL["t"]]
        for j, ls in zip(("q_torso", "q_shoulder", "q_arm", "q_wrist"), ("-", "--", ":", "-.")):
            axs[0].plot(
                t, r[:, COL[j]], ls, color=col, label=f"{name} {j}" if n == 0 or j == "q_torso" else None
            )
        for k, ls in zip(("v_x", "v_y", "v_z"), ("-", "--", ":")):
            axs[1].plot(t, r[:, COL[k]], ls, color=col, label=f"{name} {k}" if n == 0 or k == "v_x" else None)
        for k, ls in zip(("toe", "lead"), ("-", "--")):
            axs[2].plot(
                t, 100 * r[:, COL[k]], ls, color=col, label=f"{name} {k}" if n == 0 or k == "toe" else None
            )
    for ax, lab in zip(
        axs, ("paper angles (deg)", "clubhead velocity (m/s)", "deflection (cm): toe-up, lead")
    ):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    axs[2].set_xlabel("time (s)")
    axs[0].set_title("Swings compared, top of the backswing to impact")
    fig.tight_layout()
    path = out / "compare.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def table(names: list[str], reps: list[dict]) -> tuple[list[str], list[list]]:
    figs = [_figures(r) for r in reps]
    head = ["figure"] + names + (["B - A"] if len(names) == 2 else [])
    body = []
    for k in figs[0]:
        vals = [f[k] for f in figs]
        row = [k] + vals
        if len(names) == 2:
            row.append(None if None in vals else vals[1] - vals[0])
        body.append(row)
    return head, body


def _cell(v) -> str:
    return "-" if v is None else f"{v:.4g}" if isinstance(v, float) else str(v)


def compare(runs: list[Path], out: Path) -> list[Path]:
    if len(runs) < 2:
        raise CompareError("compare: give at least two run directories")
    if out.exists() and any(out.iterdir()):
        raise CompareError(f"'{out}' exists and is not empty: give a new --out")
    loaded = [_load(r) for r in runs]
    out.mkdir(parents=True, exist_ok=True)
    names = names_of(runs)
    head, body = table(names, [rep for rep, _, _ in loaded])
    with open(out / "compare.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(head)
        w.writerows([[_cell(v) for v in r] for r in body])
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(_cell(v) for v in r) + " |" for r in body]
    (out / "compare.md").write_text("\n".join(lines) + "\n")
    figs = [plot(names, [rows for _, rows, _ in loaded], out), strobe(names, loaded, out)]
    return figs + [out / "compare.csv", out / "compare.md"]


def strobe(names: list[str], loaded: list, out: Path, every: float = 0.04) -> Path:
    """Each run's club (skeleton points 3-7: grip to clubhead, outcomes.skeleton) every `every`
    seconds and at impact, with the clubhead's path."""
    fig, axs = plt.subplots(1, 2, figsize=(12, 6))
    views = ((1, 2, "down the line", -1), (0, 2, "face on", 1))
    for c, (name, (_, rows, pts)) in enumerate(zip(names, loaded)):
        col = plt.get_cmap("tab10")(c)
        t = rows[:, COL["t"]]
        pick = np.unique(np.append(np.searchsorted(t, np.arange(t[0], t[-1], every)), len(pts) - 1))
        for ax, (i, j, _, flip) in zip(axs, views):
            ax.plot(flip * pts[:, 7, i], pts[:, 7, j], "-", color=col, lw=0.6, alpha=0.6)
            for n, k in enumerate(pick.clip(0, len(pts) - 1)):
                ax.plot(
                    flip * pts[k, 3:8, i],
                    pts[k, 3:8, j],
                    "-",
                    color=col,
                    lw=1.5,
                    label=name if n == 0 else None,
                )
    for ax, (_, _, title, _) in zip(axs, views):
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=9)
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    fig.suptitle(f"The clubs every {1000 * every:.0f} ms to impact")
    fig.savefig(out / "compare_strobe.png", dpi=110)
    plt.close(fig)
    return out / "compare_strobe.png"
