"""Check the documentation: every relative link in README.md and docs/ resolves, and (with --api)
the API reference builds from the docstrings with pdoc, with any warning taken as an error.

    .venv/bin/python scripts/check_docs.py                 # links only
    .venv/bin/python scripts/check_docs.py --api build/api # and the API reference into build/api

Exit 0 when all is well; otherwise one line per broken link (FILE:LINE: TARGET) or pdoc's warnings,
and exit 1.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
EXTERNAL = ("http://", "https://", "mailto:", "#")


def markdown_files(root: Path) -> list[Path]:
    """README.md and every Markdown file under docs/."""
    return [root / "README.md", *sorted((root / "docs").rglob("*.md"))]


def broken_links(path: Path, root: Path = ROOT) -> list[str]:
    """`FILE:LINE: TARGET` for each relative link in `path` whose target does not exist (code spans and
    fenced blocks are not links; FILE is relative to `root`)."""
    broken = []
    in_code = False
    for number, line in enumerate(path.read_text().splitlines(), 1):
        if line.lstrip().startswith("```"):
            in_code = not in_code
        if in_code:
            continue
        for target in LINK.findall(re.sub(r"`[^`]*`", "", line)):
            if target.startswith(EXTERNAL):
                continue
            if not (path.parent / target.split("#", 1)[0]).exists():
                broken.append(f"{path.relative_to(root)}:{number}: {target}")
    return broken


def build_api(out: Path) -> list[str]:
    """Build the API reference into `out` with pdoc; pdoc's warnings (its `Warn:` lines), if any."""
    env = dict(os.environ, PDOC_ALLOW_EXEC="1")  # MuJoCo's GL probe runs a subprocess on import
    done = subprocess.run(
        [sys.executable, "-m", "pdoc", "swing_mjx", "-o", str(out)],
        capture_output=True,
        text=True,
        env=env,
        cwd=ROOT,
    )
    warnings = [line for line in done.stderr.splitlines() if line.startswith("Warn")]
    if done.returncode != 0:
        warnings.append(f"pdoc exited {done.returncode}: {done.stderr.strip().splitlines()[-1:]}")
    return warnings


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--api", metavar="OUT", help="also build the API reference into OUT with pdoc")
    args = parser.parse_args(argv)
    problems = [line for path in markdown_files(ROOT) for line in broken_links(path)]
    if args.api:
        problems += build_api(Path(args.api))
    for line in problems:
        print(line, file=sys.stderr)
    return 1 if problems else 0


if __name__ == "__main__":
    raise SystemExit(main())
