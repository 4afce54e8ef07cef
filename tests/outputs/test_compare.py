"""`swing-mjx compare`: runs side by side, a difference known by hand, input errors."""

import csv
import json
import shutil

from PIL import Image

from swing_mjx import cli
from swing_mjx.measures import checks


def test_compare_two_runs_differs_by_what_was_changed(tiny_cli_run, tmp_path, capsys):
    """Two copies of one run, their clubhead velocities set by hand 1 m/s apart in Gx only (the
    tiny run itself may not reach the ball)."""
    _, run_dir, _, _ = tiny_cli_run
    runs = []
    for name, gx in (("slower", 40.0), ("faster", 41.0)):
        d = tmp_path / name
        shutil.copytree(run_dir, d)
        res = json.loads((d / "best.json").read_text())
        res["report"]["clubhead_velocity_mps"] = [gx, -5.0, 3.0]
        (d / "best.json").write_text(json.dumps(res))
        runs.append(d)
    run_dir, other = runs
    out = tmp_path / "cmp"
    assert cli.main(["compare", str(run_dir), str(other), "--out", str(out)]) == 0
    rows = {r[0]: r[1:] for r in csv.reader(open(out / "compare.csv"))}
    assert rows["figure"] == ["slower", "faster", "B - A"]
    assert float(rows["Gx (m/s)"][2]) == 1.0
    assert float(rows["Gy (m/s)"][2]) == 0.0 and float(rows["checks passed"][2]) == 0.0
    assert all(f"check {c.name}" in rows for c in checks.CHECKS)
    for name in ("compare.png", "compare_strobe.png"):
        with Image.open(out / name) as im:
            assert im.size[0] > 400
    assert "| Gx (m/s) |" in (out / "compare.md").read_text()
    capsys.readouterr()
    assert cli.main(["compare", str(run_dir), str(other), "--out", str(out)]) == 2  # nothing overwritten
    assert "not empty" in capsys.readouterr().err


def test_compare_bad_input_is_one_line(tiny_cli_run, tmp_path, capsys):
    _, run_dir, _, _ = tiny_cli_run
    for args, words in (
        ([str(run_dir)], "at least two"),
        ([str(run_dir), str(tmp_path)], "no best.json or summary.json"),
    ):
        assert cli.main(["compare", *args, "--out", str(tmp_path / "x")]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and words in err[0]
