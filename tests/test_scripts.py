"""The tools in scripts/ and the research records in experiments/: every one answers `--help`, and
experiments/README.md, the one index, lists every file of both folders."""

from __future__ import annotations

import contextlib
import importlib.util
import io
import json
import re
import runpy
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FOLDERS = ("scripts", "experiments")
PROGRAMS = sorted(p for f in FOLDERS for p in (ROOT / f).rglob("*") if p.suffix in (".py", ".sh"))


def _data_files() -> list[Path]:
    """Every file of the two folders but the index itself and Python's caches."""
    keep = []
    for folder in FOLDERS:
        for path in (ROOT / folder).rglob("*"):
            if path.is_file() and "__pycache__" not in path.parts and path != ROOT / "experiments/README.md":
                keep.append(path)
    return sorted(keep)


def test_there_are_programs_to_test():
    assert len(PROGRAMS) > 20


@pytest.mark.parametrize("program", PROGRAMS, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_program_answers_help(program, monkeypatch):
    if program.suffix == ".sh":
        out = subprocess.run(["bash", str(program), "--help"], capture_output=True, text=True, timeout=30)
        assert out.returncode == 0 and out.stdout.strip(), out.stderr
        return
    monkeypatch.setattr(sys, "argv", [str(program), "--help"])
    monkeypatch.syspath_prepend(str(program.parent))
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed), pytest.raises(SystemExit) as stop:
        runpy.run_path(str(program), run_name="__main__")
    assert stop.value.code == 0
    assert re.search(r"usage:", printed.getvalue())


def test_the_index_lists_every_file():
    index = (ROOT / "experiments/README.md").read_text()
    missing = [str(p.relative_to(ROOT)) for p in _data_files() if str(p.relative_to(ROOT)) not in index]
    assert not missing, f"experiments/README.md does not list: {missing}"


def test_every_research_record_has_its_readme():
    records = [d for d in (ROOT / "experiments").iterdir() if d.is_dir() and d.name != "__pycache__"]
    assert records
    for record in records:
        assert re.match(r"\d{4}-\d\d-\d\d_[a-z0-9_]+$", record.name), record.name
        assert (record / "README.md").is_file(), record


STATUS = re.compile(r"^(current\b.*|superseded by \[[^\]]+\]\(([^)]+)\).*|outdated: .+)$")


def test_every_research_record_says_whether_it_is_current():
    """Each row of the index's research table has a status, `current`, `superseded by` a record
    that exists, or `outdated: ...` (an older default, not rerun), and each record's README has
    a Status line of its own."""
    index = (ROOT / "experiments/README.md").read_text()
    rows = [line for line in index.splitlines() if re.match(r"^\| \[\d{4}-\d\d-\d\d_", line)]
    records = {d.name for d in (ROOT / "experiments").iterdir() if d.is_dir() and d.name != "__pycache__"}
    assert len(rows) == len(records)
    for row in rows:
        name, status = re.match(r"^\| \[([^\]]+)\]", row).group(1), row.split(" | ")[2]
        m = STATUS.match(status)
        assert m, f"{name}: no status ({status[:60]})"
        if m.group(2):
            assert (ROOT / "experiments" / m.group(2)).is_file(), f"{name}: {m.group(2)} does not exist"
        assert "**Status:**" in (ROOT / "experiments" / name / "README.md").read_text(), name


def _program(path: Path, name: str):
    """A program of scripts/ or experiments/ as a module, its own folder importable while it loads."""
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod  # a program's dataclasses look their module up
    sys.path.insert(0, str(path.parent))
    try:
        spec.loader.exec_module(mod)
    finally:
        sys.path.remove(str(path.parent))
    return mod


def _results():
    return _program(ROOT / "scripts/results.py", "results")


def test_the_readmes_results_table_is_what_the_stored_runs_give(capsys):
    """scripts/results.py renders the README's table from docs/results_summary.json, byte for byte."""
    assert _results().main(["table", "--check"]) == 0, capsys.readouterr().out


def test_a_results_table_is_written_from_run_directories(tiny_cli_run, tmp_path):
    """`table` on a folder holding a finished run: its row has the run's numbers and provenance,
    the other studies say they have not run; the file it writes renders back to the same table."""
    import shutil

    results = _results()
    shutil.copytree(tiny_cli_run[1], tmp_path / "runs" / "default")
    store, readme, page = tmp_path / "summary.json", tmp_path / "README.md", tmp_path / "results.md"
    argv = [
        "table",
        str(tmp_path / "runs"),
        "--store",
        str(store),
        "--readme",
        str(readme),
        "--page",
        str(page),
    ]
    assert results.main(argv) == 0
    rows = json.loads(store.read_text())
    assert [r["study"] for r in rows] == [s.name for s in results.STUDIES]
    assert "by the report" in rows[0]["result"] and rows[0]["commit"] != "?"
    assert all(r["result"] is None for r in rows[1:])
    text = readme.read_text()
    assert "| default: the default run" in text and text.count("not run yet") == len(rows) - 1
    paper = page.read_text()  # the default against the paper, from the same run's report
    assert results.PAPER_BEGIN in paper and (f"of {rows[0]['date']}, commit {rows[0]['commit']}" in paper)
    assert ("| Gx, Gy, Gz at impact (m/s) | 41.9, -7.2, +6.1 |" in paper) == ("paper" in rows[0])
    check = ["table", "--check", "--store", str(store), "--readme", str(readme), "--page", str(page)]
    assert results.main(check) == 0


def test_the_sequels_table_is_written_from_its_run_directories(tiny_cli_run, tmp_path):
    """experiments/2026-12-25_sequel/table.py on a folder holding one finished run: that point's
    row has the run's fitness and provenance, the other points are named as not run yet, and a
    sweep folder without its table is refused in one line."""
    import shutil

    table = _program(ROOT / "experiments/2026-12-25_sequel/table.py", "sequel_table")
    shutil.copytree(tiny_cli_run[1], tmp_path / "medium_R_s0")
    best = json.loads((tmp_path / "medium_R_s0" / "best.json").read_text())
    printed = io.StringIO()
    with contextlib.redirect_stdout(printed):
        assert table.main([str(tmp_path)]) == 0
    text = printed.getvalue()
    row = next(line for line in text.splitlines() if line.startswith("| medium | R |"))
    assert f"{float(best['report'].get('fitness', best['fitness'])):.2f}" in row and "not run yet" in row
    assert "1 run of " in text and "medium L" in text.split("Not run yet:")[1].splitlines()[0]
    with pytest.raises(SystemExit) as stop:
        table.main([str(tmp_path), "--sweep", str(tmp_path)])
    assert stop.value.code == 2
