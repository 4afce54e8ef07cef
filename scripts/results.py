"""Every study of the results page, rerun on today's default by one command, and the tables written
from the runs.

    python scripts/results.py run                 # every study into runs/results/NAME/ (resumable)
    python scripts/results.py run --quick --out runs/results_quick   # each at a tiny budget
    python scripts/results.py table runs/results  # the runs' summaries -> docs/results_summary.json
                                                  # and the README's table (between its markers)

`run` runs each study's `swing-mjx` command (STUDIES) into its own run directory, one after the
other, with a progress line and the time it expects for the whole before it starts (each study's
own time as last measured on this project's 2-core CPU). A finished study (its `best.json`, or a
sweep's `sweep.csv`) is kept; an unfinished one continues from its checkpoint, so the command is
rerun to go on. `--quick` runs each at a tiny budget (a run: 2 generations of 16; a sweep: its
`--quick`), to check that every study runs and writes its table.

`table` reads the run directories, writes one summary per study (its numbers, the date, commit and
CPU of its run and the time it took, from its files) to `--store`, and the README's table from
those summaries. `table --check` renders the README's table from the stored summaries and says
whether the README holds it (the test suite calls it so).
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


@dataclass(frozen=True)
class Study:
    name: str
    what: str
    argv: tuple[str, ...]  # swing-mjx's arguments, without --out
    # its last whole run on this project's 2-core CPU, often beside other work (None: not yet timed)
    minutes: float | None


RIGID = ("--set", 'shaft.flex="rigid"')
STUDIES = (
    Study("default", "the default run (`make run`)", ("optimise", "configs/paper.toml"), 8.1),
    Study(
        "rigid", "the default re-optimised with a rigid club", ("optimise", "configs/paper.toml", *RIGID), 8.2
    ),
    Study(
        "flex_L", "... with the L shaft", ("optimise", "configs/paper.toml", "--set", 'shaft.flex="L"'), 12.4
    ),
    Study(
        "flex_X", "... with the X shaft", ("optimise", "configs/paper.toml", "--set", 'shaft.flex="X"'), 13.7
    ),
    Study(
        "validate", "the validation run on the synthetic golfer", ("validate", "configs/validate.toml"), 8.3
    ),
    Study(
        "shaft_sweep",
        "the flexes re-optimised at the sweep's budget",
        ("sweep", "configs/shaft_sweep.toml"),
        9.3,
    ),
    Study("sequel", "the sequel's three golfers by five shafts", ("sweep", "configs/sequel.toml"), None),
    Study("carry", "the carry objective", ("optimise", "configs/carry.toml"), 6.7),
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
    best = json.loads((d / rundir.BEST).read_text())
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
    return {"study": s.name, "what": s.what, "result": cell, **_provenance(d, d / rundir.BEST)}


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


def table(runs: Path, store: Path, readme: Path, check: bool) -> int:
    """The summaries to `store` and the table into `readme`; with `check`, only whether they agree."""
    if not check:
        rows = [
            summary(s, runs / s.name) or {"study": s.name, "what": s.what, "result": None} for s in STUDIES
        ]
        store.write_text(json.dumps(rows, indent=1) + "\n")
    text = readme.read_text() if readme.exists() else f"{BEGIN}\n{END}\n"
    rows = json.loads(store.read_text())
    if BEGIN not in text or END not in text:
        print(f"results: {readme} has no results table markers", file=sys.stderr)
        return 2
    head, rest = text.split(BEGIN, 1)
    new = head + BEGIN + "\n" + render(rows) + "\n" + END + rest.split(END, 1)[1]
    if check:
        same = new == text
        print(f"results: {readme}'s table is {'what' if same else 'not what'} {store} gives")
        return 0 if same else 1
    readme.write_text(new)
    print(f"results: {store} and the table in {readme} written from {runs}/")
    return 0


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
    t.add_argument("--check", action="store_true", help="render from --store and compare, write nothing")
    a = ap.parse_args(argv)
    if a.cmd == "run":
        names = a.only.split(",")
        bad = [n for n in names if n not in {s.name for s in STUDIES}]
        if bad:
            ap.error(f"unknown study: {', '.join(bad)} (studies: {', '.join(s.name for s in STUDIES)})")
        return run(a.out, names, a.quick)
    return table(a.runs, a.store, a.readme, a.check)


if __name__ == "__main__":
    raise SystemExit(main())
