"""The wheel a user installs holds every module of every subpackage of the checkout (`make`
installs with -e, so no other test would see one missing)."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _wheel_files(tmp_path: Path) -> set[str]:
    built = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(tmp_path), str(ROOT)],
        capture_output=True,
        text=True,
    )
    assert built.returncode == 0, built.stderr[-2000:]
    (wheel,) = tmp_path.glob("swing_mjx-*.whl")
    return set(zipfile.ZipFile(wheel).namelist())


def test_the_wheel_holds_every_module(tmp_path):
    names = _wheel_files(tmp_path)
    pkg = ROOT / "swing_mjx"
    wanted = {
        p.relative_to(ROOT).as_posix()
        for p in pkg.rglob("*")
        if p.is_file() and "__pycache__" not in p.parts and p.suffix == ".py"
    }
    assert any(w.startswith("swing_mjx/studies/sweeps/") for w in wanted)  # the checkout has subpackages
    missing = sorted(wanted - names)
    assert not missing, f"not in the wheel: {missing}"
    # the config of record the schema reads its research defaults from, as a file of its own
    assert "swing_mjx/paper.toml" in names
