"""Every study of the results page, rerun on today's default by one command, and the tables written
from the runs.

    python scripts/results.py run                 # every study into runs/results/NAME/ (resumable)
    python scripts/results.py run --quick --out runs/results_quick   # each at a tiny budget
    python scripts/results.py table runs/results  # the runs' summaries -> docs/results_summary.json,
                                                  # the README's table and docs/results.md's table
                                                  # of the default against the paper (between markers)

`run` runs each study's `swing-mjx` command (STUDIES) into its own run directory, one after the
other, with a progress line and the time it expects for the whole before it starts (each study's
own time as last measured on this project's 2-core CPU). A finished study (its `best.json`, or a
sweep's `sweep.csv`) is kept; an unfinished one continues from its checkpoint, so the command is
rerun to go on. `--quick` runs each at a tiny budget (a run: 2 generations of 16; a sweep: its
`--quick`), to check that every study runs and writes its table.

`table` reads the run directories, writes one summary per study (its numbers, the date, commit and
CPU of its run and the time it took, from its files) to `--store`, and from those summaries the
README's table of the studies and docs/results.md's table of the default run against the paper
(with the rigid club's gap beside the thesis's). `table --check` renders both from the stored
summaries and says whether the files hold them (the test suite calls it so).
"""

from __future__ import annotations

import argparse
import datetime
import json
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

from swing_mjx import rundir

ROOT = Path(__file__).resolve().parents[1]
BEGIN, END = "<!-- results table: scripts/results.py table -->", "<!-- end of the results table -->"
PAPER_BEGIN = "<!-- the default against the paper: scripts/results.py table -->"
PAPER_END = "<!-- end of the default against the paper -->"


@dataclass(frozen=True)
class Study:
    name: str
    what: str
    argv: tuple[str, ...]  # swing-mjx's arguments, without --out
    # its last whole run on this project's 2-core CPU, often beside other work (None: not yet timed)
    minutes: float | None


RIGID = ("--set", 'shaft.flex="rigid"')
STUDIES = (
    Study("default", "the default run (`make run`)", ("optimise", "configs/paper.toml"), 8.3),
    Study(
        "rigid", "the default re-optimised with a rigid club", ("optimise", "configs/paper.toml", *RIGID), 7.0
    ),
    Study(
        "flex_L", "... with the L shaft", ("optimise", "configs/paper.toml", "--set", 'shaft.flex="L"'), 6.9
    ),
    Study(
        "flex_X", "... with the X shaft", ("optimise", "configs/paper.toml", "--set", 'shaft.flex="X"'), 7.7
    ),
    Study(
        "validate", "the validation run on the synthetic golfer", ("validate", "configs/validate.toml"), 7.6
    ),
    Study(
        "shaft_sweep",
        "the flexes re-optimised at the sweep's budget",
        ("sweep", "configs/shaft_sweep.toml"),
        5.8,
    ),
    # the whole `make results` at 29e8d69 (2026-12-25): 73 min, the first six alone, the sequel and
    # the carry beside one run at nice 19
    Study("sequel", "the sequel's three golfers by five shafts", ("sweep", "configs/sequel.toml"), 16.9),
    Study("carry", "the carry objective", ("optimise", "configs/carry.toml"), 12.6),
)
QUICK_RUN = (
    "--set",
    "optimiser.generations=2",
    "--set",
    "optimiser.population=16",
    "--set",
    "optimiser.polish_steps=2",
)


def _is_sweep(s: Study) -> bool:
    return s.argv[0] == "sweep"


def finished(s: Study, out: Path) -> bool:
    """Whether the study's run directory holds its result, the file it writes last."""
    return (out / (rundir.SWEEP if _is_sweep(s) else rundir.BEST)).is_file()


def command(s: Study, out: Path, quick: bool) -> list[str]:
    """The study's swing-mjx command into `out`: continued where it stopped, at a tiny budget with `quick`."""
    if _is_sweep(s):
        again = ["--resume"] if (out / rundir.CONFIG).is_file() else []
        return [*s.argv, "--out", str(out), *again, *(["--quick"] if quick else [])]
    return [*s.argv, "--out", str(out), "--continue", *(QUICK_RUN if quick else ())]


def _minutes(m: float | None) -> str:
    if m is None:
        return "a time not yet measured"
    return f"{m:.0f} min" if m < 90 else f"{m / 60:.1f} h"


def _expected(studies: list[Study]) -> str:
    """The whole's time: the measured studies' sum, and how many have no measured time yet."""
    known = [s.minutes for s in studies if s.minutes is not None]
    unknown = len(studies) - len(known)
    parts = [f"about {_minutes(sum(known))}"] if known else []
    parts += [f"{unknown} {'study' if unknown == 1 else 'studies'} not yet timed"] if unknown else []
    return " and ".join(parts) or "nothing"


def run(out: Path, names: list[str], quick: bool) -> int:
    """Each study in turn into `out/NAME/`, its log beside it; the whole's expected time first."""
    todo = [s for s in STUDIES if s.name in names]
    waiting = [s for s in todo if not finished(s, out / s.name)]
    done = [s.name for s in todo if s not in waiting]
    expect = "at a tiny budget each" if quick else f"{_expected(waiting)} on this project's 2-core CPU"
    print(
        f"results: {len(todo)} studies into {out}/, {expect}; finished already: {', '.join(done) or 'none'}",
        flush=True,
    )
    out.mkdir(parents=True, exist_ok=True)
    failed = []
    for i, s in enumerate(todo, 1):
        d = out / s.name
        if finished(s, d):
            continue
        cmd = command(s, d, quick)
        eta = (
            "" if quick else f" ({_minutes(s.minutes)}; {_expected(waiting[waiting.index(s) :])} left in all)"
        )
        print(f"[{i}/{len(todo)}] {s.name}: swing-mjx {' '.join(cmd)}{eta}", flush=True)
        t0 = time.time()
        with open(out / f"{s.name}.log", "a") as log:
            rc = subprocess.call(
                [sys.executable, "-m", "swing_mjx", *cmd], stdout=log, stderr=subprocess.STDOUT, cwd=ROOT
            )
        print(
            f"[{i}/{len(todo)}] {s.name}: exit {rc} after {time.time() - t0:.0f} s (log: {out / s.name}.log)",
            flush=True,
        )
        if rc != 0:
            failed.append(s.name)
    if failed:
        print(f"results: {', '.join(failed)} did not finish; run the same command again to go on", flush=True)
    return 1 if failed else 0


def _provenance(d: Path, result: Path) -> dict:
    """The date, commit and CPU of the run's first start, and the time to its result file."""
    p = json.loads((d / rundir.PROVENANCE).read_text())["runs"]
    start = datetime.datetime.fromisoformat(p[0]["date"])
    end = datetime.datetime.fromtimestamp(result.stat().st_mtime, datetime.UTC)
    cpu = p[-1].get("cpu") or {}
    return {
        "date": start.date().isoformat(),
        "commit": (p[-1].get("git_commit") or "?")[:7],
        "cpu": f"{cpu.get('model', '?')}, {p[-1].get('jax_devices', '?')} cores",
        "minutes": round((end - start).total_seconds() / 60, 1),
        "starts": len(p),
    }


def summary(s: Study, d: Path) -> dict | None:
    """One study's numbers from its run directory, None where it has not finished."""
    if not finished(s, d):
        return None
    if _is_sweep(s):
        from swing_mjx.studies.sweeps import table as sweep_table  # matplotlib and JAX: only here

        rows = sweep_table.read_csv(d / rundir.SWEEP)
        fit = [float(r["fitness"]) for r in rows]
        cell = f"{len(rows)} points: fitness {min(fit):.2f} to {max(fit):.2f}"
        return {"study": s.name, "what": s.what, "result": cell, **_provenance(d, d / rundir.SWEEP)}
    best = rundir.read_result(d / rundir.BEST)
    rep = best["report"]
    if best.get("objective") == "validate":
        rmse = rep.get("rmse_deg") or {}
        cell = "RMSE " + ", ".join(f"{k} {float(v):.2f}" for k, v in rmse.items()) + " deg"
    else:
        gx, gy, gz = rep["clubhead_velocity_mps"] if rep.get("impact") else (float("nan"),) * 3
        cell = (
            f"{best['objective']} {rep.get('fitness', best['fitness']):.2f} by the report (search "
            f"{best['fitness']:.2f}); Gx, Gy, Gz {gx:.1f}, {gy:+.1f}, {gz:+.1f} m/s"
        )
    cell += f"; {rep.get('checks_passed', '-')} checks"
    out = {"study": s.name, "what": s.what, "result": cell, **_provenance(d, d / rundir.BEST)}
    if s.name == "default" and rep.get("impact") and "posture" in rep:
        rigid = d.parent / "rigid" / rundir.BEST
        out["paper"] = paper_rows(best, rundir.read_result(rigid) if rigid.is_file() else None)
    return out


def _passes(rep: dict, *names: str) -> str:
    """The report's checks `names`, each "pass" or "fail"."""
    return ", ".join("pass" if rep["checks"][n]["pass"] else "fail" for n in names)


def _value(rep: dict, name: str) -> float:
    return float(rep["checks"][name]["value"])


def _flags(passed: dict) -> str:
    return ", ".join("pass" if x else "fail" for x in passed.values())


def _pose_rows(rep: dict) -> list[list[str]]:
    """The address and the impact, and the clubhead's velocity and where it came from."""
    pos = rep["posture"]
    ad, im = pos["address"]["values"], pos["impact"]["values"]
    gx, gy, gz = rep["clubhead_velocity_mps"]
    split = {k: x[0] for k, x in rep["velocity_contribution_mps"].items()}
    order = ", ".join(f"{k} {x:.1f}" for k, x in sorted(split.items(), key=lambda kv: -kv[1]))
    address = f"{ad['hub_height_m']:.2f} m, {ad['lie_deg']:.1f} deg, {ad['ball_out_m']:.2f} m"
    impact = (
        f"{im['butt_height_m']:.2f} m, {im['shaft_below_horizontal_deg']:.1f} deg, {im['head_rise_m']:.3f} m"
    )
    return [
        ["the address: hub, lie, ball out", "a 1.83 m golfer", address, _flags(pos["address"]["pass"])],
        ["at impact: butt up, shaft below horizontal, the head's rise after the top", "-", impact, _flags(pos["impact"]["pass"])],
        ["Gx, Gy, Gz at impact (m/s)", "41.9, -7.2, +6.1", f"{gx:.1f}, {gy:+.1f}, {gz:+.1f}",
         _passes(rep, "gx_mps", "gy_mps", "gz_mps")],
        ["where Gx comes from (m/s)", 'the wrist "minor"', order, _passes(rep, "wrist_share")],
    ]  # fmt: skip


def _swing_rows(rep: dict, v: dict) -> list[list[str]]:
    """The club's roll, the onsets, the peak torques, the plane and the shaft's deflections."""
    onsets = [v[f"onset_{j}"] for j in ("torso", "shoulder", "arm", "wrist")]
    onset_cell = (
        ", ".join(f"{t:.3f}" for t in onsets) + f" (`M_Wrist` for {1000 * v['duration_wrist']:.0f} ms)"
    )
    pk, pl, d = rep["peak_torque_nm"], rep["swing_plane_deg"], rep["shaft_deflection_cm"]
    lag = f"{d['lead_lag_min']:.1f}, {_value(rep, 'lag_max_before_impact_ms'):.0f} ms"
    return [
        ["the club's roll about the arm, top to impact", "about 90 deg", f"{_value(rep, 'club_roll_deg'):.1f} deg",
         _passes(rep, "club_roll_deg")],
        ["onsets torso, shoulder, arm, wrist (s)", "0, 0.07, 0.17, 0.16", onset_cell, _passes(rep, "onset_sequence_s")],
        ["peak torques torso, shoulder (N m)", "136, 85", f"{pk['torso']:.0f}, {pk['shoulder']:.0f}",
         _passes(rep, "torque_torso_nm", "torque_shoulder_nm")],
        ["swing plane max, at impact (deg)", "165, 130", f"{pl['max']:.1f}, {pl['at_impact']:.1f}",
         _passes(rep, "plane_max_deg", "plane_at_impact_deg")],
        ["toe-up max, toe at impact (cm)", "7.3, -2.1", f"{d['toe_max']:.1f}, {d['toe_at_impact']:.1f}",
         _passes(rep, "toe_max_cm", "toe_at_impact_cm")],
        ["lag max (cm), its time before impact", "-4.0, 40 ms", lag, _passes(rep, "lag_max_cm", "lag_max_before_impact_ms")],
        ["lead at impact (cm)", "+4.0", f"{d['lead_at_impact']:+.1f}", _passes(rep, "lead_at_impact_cm")],
    ]  # fmt: skip


def _run_rows(best: dict, rigid: dict | None) -> list[list[str]]:
    """The run's checks and fitness, its timing's sensitivity and the rigid club's gap."""
    rep = best["report"]
    pens = sum(rep["penalties"].values())
    rows = [["the paper's checks; penalties; fitness by the report (the search's)", "-",
             f"{rep['checks_passed']}; {pens:.2f} m/s; {rep['fitness']:.2f} ({best['fitness']:.2f})", "-"]]  # fmt: skip
    sens = rep.get("timing_sensitivity")
    if sens:
        worst = f"{sens['worst_loss']:.2f} m/s ({sens['worst_gene']} {sens['worst_shift_ms']:+g} ms)"
        rows.append(
            [
                "one gene moved 1 ms: the worst loss, the median",
                "-",
                f"{worst}, {sens['median_loss']:.2f}",
                "-",
            ]
        )
    if rigid is not None:
        r = rigid["report"]
        gap = rep["fitness"] - r["fitness"]
        cell = f"{r['fitness']:.2f} m/s by the report, {gap:.2f} slower; {r['checks_passed']}"
        rows.append(["re-optimised with a rigid club (the same pipeline and seed)", "the thesis: 1.87 m/s slower",
                     cell, "pass" if gap <= 2.0 else "fail"])  # fmt: skip
    return rows


def paper_rows(best: dict, rigid: dict | None) -> list[list[str]]:
    """The default run's swing against the paper's optimum (sec. 3, figs. 7-9) and the thesis's
    rigid club: quantity, the paper's value, the run's, and its checks (docs/checks.md)."""
    return (
        _pose_rows(best["report"]) + _swing_rows(best["report"], best["variables"]) + _run_rows(best, rigid)
    )


def render_paper(summaries: list[dict]) -> str:
    """docs/results.md's table of the default against the paper, from the stored summaries."""
    d = next((s for s in summaries if s["study"] == "default" and s.get("result")), None)
    if d is None:
        return "The default run has not finished: `make results` runs it."
    run = f"The default run (`make run`, seed 0) of {d['date']}, commit {d['commit']}, on {d['cpu']}"
    if not d.get("paper"):
        return run + ": its swing has no impact to set beside the paper's."
    lines = [
        f"{run} ({d['minutes']:.1f} min):",
        "",
        "| quantity | paper | default (re-simulated at the report's step) | checks |",
        "|---|---|---|---|",
    ]
    return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in d["paper"]])


def render(summaries: list[dict]) -> str:
    """The README's table from the stored summaries, a row per study (not run: said so)."""
    lines = [
        "| study | result | run (date, commit, CPU) | time |",
        "|---|---|---|---|",
    ]
    for s in summaries:
        if s.get("result") is None:
            lines.append(f"| {s['study']}: {s['what']} | not run yet | - | - |")
            continue
        resumed = f", {s['starts']} starts" if s["starts"] > 1 else ""
        run_cell = f"{s['date']}, {s['commit']}, {s['cpu']}"
        lines.append(
            f"| {s['study']}: {s['what']} | {s['result']} | {run_cell} | {s['minutes']:.1f} min{resumed} |"
        )
    return "\n".join(lines)


def _put(text: str, begin: str, end: str, block: str) -> str | None:
    """`text` with `block` between its markers (None: it has none)."""
    if begin not in text or end not in text:
        return None
    head, rest = text.split(begin, 1)
    return head + begin + "\n" + block + "\n" + end + rest.split(end, 1)[1]


def table(runs: Path, store: Path, readme: Path, page: Path, check: bool) -> int:
    """The summaries to `store`, the studies' table into `readme` and the default against the paper
    into `page`; with `check`, only whether they agree with the stored summaries."""
    if not check:
        rows = [
            summary(s, runs / s.name) or {"study": s.name, "what": s.what, "result": None} for s in STUDIES
        ]
        store.write_text(json.dumps(rows, indent=1) + "\n")
    rows = json.loads(store.read_text())
    bad = 0
    for path, begin, end, block in (
        (readme, BEGIN, END, render(rows)),
        (page, PAPER_BEGIN, PAPER_END, render_paper(rows)),
    ):
        text = path.read_text() if path.exists() else f"{begin}\n{end}\n"
        new = _put(text, begin, end, block)
        if new is None:
            print(f"results: {path} has no table markers ({begin})", file=sys.stderr)
            return 2
        if check:
            same = new == text
            bad += not same
            print(f"results: {path}'s table is {'what' if same else 'not what'} {store} gives")
        else:
            path.write_text(new)
            print(f"results: the table in {path} written from {store}")
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run every study (or --only some) into --out, resumable")
    r.add_argument(
        "--out", type=Path, default=ROOT / "runs/results", help="the folder of the studies' run directories"
    )
    r.add_argument(
        "--only", default=",".join(s.name for s in STUDIES), help="comma-separated studies (default: all)"
    )
    r.add_argument(
        "--quick", action="store_true", help="each at a tiny budget: checks that it runs and writes its table"
    )
    t = sub.add_parser("table", help="the summaries and the README's table from the run directories")
    t.add_argument("runs", type=Path, nargs="?", default=ROOT / "runs/results", help="run's --out folder")
    t.add_argument(
        "--store", type=Path, default=ROOT / "docs/results_summary.json", help="the summaries' file"
    )
    t.add_argument("--readme", type=Path, default=ROOT / "README.md", help="the file whose table is written")
    t.add_argument(
        "--page",
        type=Path,
        default=ROOT / "docs/results.md",
        help="the page of the default against the paper",
    )
    t.add_argument("--check", action="store_true", help="render from --store and compare, write nothing")
    a = ap.parse_args(argv)
    if a.cmd == "run":
        names = a.only.split(",")
        bad = [n for n in names if n not in {s.name for s in STUDIES}]
        if bad:
            ap.error(f"unknown study: {', '.join(bad)} (studies: {', '.join(s.name for s in STUDIES)})")
        return run(a.out, names, a.quick)
    return table(a.runs, a.store, a.readme, a.page, a.check)


if __name__ == "__main__":
    raise SystemExit(main())
