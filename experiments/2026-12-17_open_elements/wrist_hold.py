"""Does any geometry reading hold the wrist's cock under the paper's onsets? (experiments/2026-12-17_open_elements/README.md,
"Which readings hold the wrist under the paper's onsets").

The paper's optimum starts `M_Torso` at 0 s and `M_Shoulder` at 0.07 s, both "active for the entire
downswing", and fires `M_Wrist` only at 0.16 s, briefly. Under those onsets this model's wrist
closes from 70 deg to 14 deg by 0.18 s (the default reading), the club is left behind and the head
misses the ball. This script asks whether that is the reading's doing: for every reading of a grid
over the open geometry it simulates one swing with fixed genes, with no search (`--genes`, by
default the paper's onsets with the torso, shoulder and arm on to the horizon and the wrist off,
i.e. passive), on the C engine (`native.trajectory`, `--step`, default RK4 1 ms), and records the
wrist's smallest included angle up to `--until` (0.16 s, `M_Wrist`'s onset in the paper), its
angle there, and where the clubhead point first crosses the ball's plane moving toward the target:
the time, the distance from the ball in the plane, and `Gx`, `Gy`, `Gz`; and the angle between the
wrist's hinge and the torso's axis `Tz` at the top, and the hub's height at the address (a driver
address: `model.HUB_HEIGHT_M`). A reading that does not build is a row with its
one-line reason.

Usage: python experiments/2026-12-17_open_elements/wrist_hold.py --grid KEY=V1,V2,... [--grid ...] [--set KEY=VALUE ...]
       [--genes 8 numbers] [--step rk4:0.001] [--until 0.16] [--workers 2] [--out wrist_hold.csv]
"""

import argparse
import csv
import itertools
import json
import multiprocessing as mp
from pathlib import Path

import numpy as np

from swing_mjx import config, runtime
from swing_mjx.studies.sweeps import points

PAPER = "0,0.07,0.17,0.16,0.4,0.4,0.4,0"
FIELDS = (
    "status",
    "hinge_to_tz_deg",
    "hub_height_m",
    "wrist_min_deg",
    "wrist_at_until_deg",
    "t_cross_s",
    "miss_cm",
    "gx",
    "gy",
    "gz",
)


def parse_args(argv=None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", action="append", default=[], help="KEY=V1,V2,... (a product over all)")
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--genes", default=PAPER, help="onsets then durations, s (torso, shoulder, arm, wrist)")
    ap.add_argument("--step", default="rk4:0.001", help="INTEGRATOR:DT of the simulation")
    ap.add_argument("--until", type=float, default=0.16)
    ap.add_argument("--horizon", type=float, default=0.4)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--out", default="wrist_hold.csv")
    a = ap.parse_args(argv)
    try:
        a.genes = [float(v) for v in a.genes.split(",")]
    except ValueError:
        ap.error(f"--genes {a.genes!r}: expected 8 numbers separated by commas")
    if len(a.genes) != 8:
        ap.error(f"--genes needs 8 numbers (4 onsets, 4 durations), got {len(a.genes)}")
    a.integrator, _, dt = a.step.partition(":")
    try:
        a.dt = float(dt)
    except ValueError:
        a.dt = 0.0
    if a.integrator not in ("euler", "rk4", "implicitfast") or a.dt <= 0:
        ap.error(f"--step {a.step!r}: expected INTEGRATOR:DT, e.g. rk4:0.001 (euler, rk4 or implicitfast)")
    try:
        a.axes = [points.parse_axis(g, "--grid") for g in a.grid]
    except config.ConfigError as e:
        ap.error(str(e))
    return a


def readings(axes: list[tuple[str, list]]) -> tuple[list[str], list[tuple]]:
    """The grid's keys and every combination of their values (the sweep's own axis syntax,
    sweeps/points.py, so a value may be a list or a string)."""
    return [k for k, _ in axes], list(itertools.product(*(v for _, v in axes)))


def crossing(rows: np.ndarray, b) -> dict:
    """Where the clubhead point first crosses the ball's plane toward the target, by the package's
    own impact rule (simulate.impact_from_rows): the time, the distance from the ball in the plane
    and the clubhead's velocity there."""
    from swing_mjx.physics import simulate
    from swing_mjx.physics.simulate import COL

    s = simulate.impact_from_rows(rows, simulate.GeometryParams.from_built(b))
    if s is None:
        return {"status": "no crossing"}
    p = s[[COL["rc_x"], COL["rc_y"], COL["rc_z"]]]
    miss = float(np.linalg.norm(p[1:] - np.asarray(b.ball)[1:]))
    v = s[[COL["v_x"], COL["v_y"], COL["v_z"]]]
    return {
        "status": "crossed",
        "t_cross_s": s[COL["t"]],
        "miss_cm": 100 * miss,
        "gx": v[0],
        "gy": v[1],
        "gz": v[2],
    }


def hinge_to_tz(b) -> float:
    """The angle (deg, 0-90) between the wrist's hinge and the torso's axis `Tz` at the top."""
    import mujoco

    d = mujoco.MjData(b.mj)
    d.qpos[:] = b.qpos_init
    mujoco.mj_forward(b.mj, d)
    return float(np.degrees(np.arccos(min(1.0, abs(d.xaxis[0] @ d.xaxis[3])))))


def one(job: tuple) -> dict:
    keys, vals, sets, genes, integ, dt, until, horizon = job
    from swing_mjx.measures import objectives
    from swing_mjx.physics import controls, model, native
    from swing_mjx.physics.simulate import COL

    over = list(sets) + [f'sim.integrator="{integ}"', f"sim.dt={dt}"]
    over += [f"{k}={json.dumps(v)}" for k, v in zip(keys, vals, strict=True)]
    row = dict(zip(keys, vals, strict=True))
    try:
        cfg = config.load("configs/paper.toml", overrides=over)
        b = model.build(cfg)
    except (ValueError, config.ConfigError) as e:
        return row | {"status": "not built: " + str(e).splitlines()[0][:120]}
    row["hinge_to_tz_deg"] = hinge_to_tz(b)
    row["hub_height_m"] = float(b.geom.hub[2])  # the address's (model.HUB_HEIGHT_M: a driver's)
    c = controls.unravel(objectives.get("speed").controls, np.asarray(genes))
    rows, _, _ = native.trajectory(b, cfg, c, int(round(horizon / cfg.sim.dt)))
    if np.isnan(rows).any():
        return row | {"status": "diverged"}
    t, w = rows[:, COL["t"]], rows[:, COL["q_wrist"]]
    early = t <= until + 1e-12
    row |= {"wrist_min_deg": float(w[early].min()), "wrist_at_until_deg": float(w[early][-1])}
    return row | crossing(rows, b)


def main() -> None:
    a = parse_args()
    runtime.host_devices()
    keys, vals = readings(a.axes)
    jobs = [(keys, v, a.set, a.genes, a.integrator, a.dt, a.until, a.horizon) for v in vals]
    out = Path(a.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with mp.get_context("spawn").Pool(a.workers) as pool, out.open("w", newline="") as f:
        wr = csv.DictWriter(f, fieldnames=keys + list(FIELDS), extrasaction="ignore")
        wr.writeheader()
        for i, r in enumerate(pool.imap(one, jobs, chunksize=4)):
            wr.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
            if (i + 1) % 50 == 0 or i + 1 == len(jobs):
                print(f"{i + 1}/{len(jobs)} readings", flush=True)
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
