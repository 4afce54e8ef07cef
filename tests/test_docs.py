"""The front door: the README is short, every relative link in README.md and docs/ resolves, and no
file tells how the work was organised (rounds of work, sessions, issue numbers): the research record
says when by date and commit."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
import check_docs  # noqa: E402

NARRATION = re.compile(r"\b(sessions?|issues? \d+|rounds? of work)\b", re.IGNORECASE)
SEARCHED = ("README.md", "docs", "swing_mjx", "experiments", "scripts", "configs")


def _tracked(paths: tuple[str, ...]) -> list[Path]:
    out = subprocess.run(["git", "ls-files", *paths], cwd=ROOT, capture_output=True, text=True)
    if out.returncode != 0:  # not a git checkout (an unpacked archive): every file on disk
        return [
            p
            for name in paths
            for p in ((ROOT / name).rglob("*") if (ROOT / name).is_dir() else [ROOT / name])
        ]
    return [ROOT / line for line in out.stdout.splitlines()]


def test_the_readme_is_at_most_200_lines():
    assert len((ROOT / "README.md").read_text().splitlines()) <= 200


def test_every_relative_link_resolves():
    broken = [line for path in check_docs.markdown_files(ROOT) for line in check_docs.broken_links(path)]
    assert not broken


def test_a_broken_link_is_found(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(
        "see [the guide](guide.md) and ![a figure](fig.png)\n`[not](a-link.md)` [web](https://x.org)\n"
    )
    (tmp_path / "guide.md").write_text("")
    found = check_docs.broken_links(page, root=tmp_path)
    assert found == ["page.md:1: fig.png"]


def test_no_file_narrates_the_work():
    hits = []
    for path in _tracked(SEARCHED):
        if path.is_file() and path.suffix in (".md", ".py", ".toml", ".sh", ".txt", ""):
            for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
                if NARRATION.search(line):
                    hits.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()[:80]}")
    assert not hits, hits


def test_the_readmes_python_example_runs(monkeypatch):
    """The README's Python block, run as written from the repository root."""
    text = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    assert blocks
    monkeypatch.chdir(ROOT)
    scope: dict = {}
    exec(compile(blocks[0], "README.md", "exec"), scope)  # noqa: S102 (the README's own example)
    assert scope["cfg"].shaft.flex == "X" and scope["built"].mj.nq > 0


@pytest.mark.slow
def test_the_guides_python_example_runs(monkeypatch):
    """docs/guide.md's Python block (64 swings in one vmap), run as written."""
    blocks = re.findall(r"```python\n(.*?)```", (ROOT / "docs/guide.md").read_text(), re.S)
    monkeypatch.chdir(ROOT)
    scope: dict = {}
    exec(compile(blocks[0], "docs/guide.md", "exec"), scope)  # noqa: S102 (the guide's own example)
    assert scope["fitness"].shape == (64,)


def test_every_entry_of_the_docs_index_says_whether_it_is_current():
    """Each entry of docs/index.md ends with its status: current, superseded by an entry that
    exists, or outdated (an older default, not rerun); and the README stays at most 200 lines."""
    text = (ROOT / "docs/index.md").read_text()
    entries = re.split(r"\n(?=- \[)", text.split("## The guide", 1)[1])[1:]
    assert len(entries) >= 10
    for entry in entries:
        entry = re.sub(r"\n## .*", "", entry, flags=re.S).replace("\n  ", " ")
        m = re.search(r"Status: (current|superseded by \[[^\]]+\]\(([^)]+)\)|outdated: )", entry)
        assert m, entry[:80]
        if m.group(2):
            assert (ROOT / "docs" / m.group(2)).is_file(), m.group(2)
    assert len((ROOT / "README.md").read_text().splitlines()) <= 200


def test_every_figure_and_data_file_in_docs_is_dated():
    """One dating convention: a measured figure or data file directly in docs/ is named
    NAME_YYYY-MM-DD (the day it was measured); the paper's own figures end in _paper, and the
    results' summaries carry a date per row (docs/results_summary.json)."""
    undated = [
        p.name
        for p in (ROOT / "docs").iterdir()
        if p.is_file()
        and p.suffix != ".md"
        and not re.search(r"_\d{4}-\d\d-\d\d\.\w+$", p.name)
        and "_paper" not in p.name
        and p.name != "results_summary.json"
    ]
    assert not undated, undated


def _readme_commands() -> list[list[str]]:
    """Each `swing-mjx ...` the README's command table names (its first column), its placeholders
    filled and its optional parts in: CONFIG a config, D and RUN folders."""
    fill = {"CONFIG": "configs/quick.toml", "D": "runs/x", "RUN": "runs/x"}
    out = []
    for line in (ROOT / "README.md").read_text().splitlines():
        if not line.startswith("| `swing-mjx "):
            continue
        for one in re.findall(r"`([^`]+)`", line.split(" | ")[0]):
            words = one.replace("[", " ").replace("]", " ").replace("...", " ").split()
            words = words[1:] if words[0] == "swing-mjx" else words
            out.append([fill.get(w, w) for w in words])
    return out


def test_every_command_key_and_make_target_the_readme_names_exists():
    """The README's commands parse as the CLI reads them (each subcommand and flag as written),
    every `make X` is a target of the Makefile, and every config key it names in backticks is one
    of the schema's."""
    from swing_mjx import cli, config

    commands = _readme_commands()
    assert len(commands) >= 12
    parser = cli._parser()
    for argv in commands:
        parser.parse_args(argv)  # an unknown subcommand or flag exits 2
    text = (ROOT / "README.md").read_text()
    targets = set(re.findall(r"^([a-z-]+):", (ROOT / "Makefile").read_text(), re.M))
    named = set(re.findall(r"`?make ([a-z-]+)", text))
    assert named and named <= targets, named - targets
    sections = config.sections(config.Config())
    keys = {f"{s}.{k}" for s, sec in sections.items() for k in config.keys(sec)}
    cited = {k for k in re.findall(r"`([a-z_]+\.[a-z_]+)`", text) if k.split(".")[0] in sections}
    assert cited and cited <= keys, cited - keys
