"""The swing as a GIF (animate.py): the deflection's exaggeration by hand, frames, input errors."""

import numpy as np
import pytest
from PIL import Image

from swing_mjx import cli
from swing_mjx.outputs import animate


def straight_then_bent() -> np.ndarray:
    """Two stick figures: a straight club along +x from the grip at the origin, then the same with
    Club_Mid2's joint, Club_Distal's and r_c moved 1, 2 and 3 cm in y (the toe with r_c)."""
    p = np.zeros((2, 9, 3))
    p[:, 3:8, 0] = [0.0, 0.3, 0.6, 0.9, 1.1]
    p[:, 8] = p[:, 7] + [0.0, 0.0, 0.08]
    p[1, 5:8, 1] = [0.01, 0.02, 0.03]
    p[1, 8, 1] = 0.03
    return p


def test_exaggeration_by_hand():
    p = straight_then_bent()
    assert np.allclose(animate.exaggerate(p, 1.0), p)
    rigid = animate.exaggerate(p, 0.0)
    assert np.allclose(rigid[1, 3:8, 1], 0.0) and np.allclose(rigid[1, 3:8, 0], [0.0, 0.3, 0.6, 0.9, 1.1])
    assert np.allclose(rigid[1, 8], [1.1, 0.0, 0.08])  # the toe moved with r_c
    big = animate.exaggerate(p, 5.0)
    assert np.allclose(big[1, 5:8, 1], [0.05, 0.10, 0.15])
    assert np.allclose(big[:, :5], p[:, :5])  # the body and the grip never move


def test_frames_every_interval_and_the_impact_last():
    t = np.arange(0.0, 0.3005, 0.0005)
    idx = animate.frames(t, 0.01)
    assert idx[-1] == len(t) - 1 and idx[0] == 0
    assert len(idx) == 31  # 0, 0.01, ..., 0.29, and the impact at 0.30
    assert np.allclose(np.diff(t[idx][:-1]), 0.01)


def test_animate_cli_writes_a_gif_and_refuses_to_overwrite(tiny_cli_run, tmp_path, capsys):
    rc, run_dir, _, _ = tiny_cli_run
    assert rc == 0
    out = tmp_path / "swing.gif"
    assert cli.main(["animate", str(run_dir), "--out", str(out), "--every", "0.02"]) == 0
    with Image.open(out) as im:
        n = im.n_frames
        assert im.size[0] > 300
    with np.load(run_dir / "trajectory.npz") as z:
        times = z["samples"][: len(z["skeleton"]), 0]
    assert n == len(animate.frames(times, 0.02))
    capsys.readouterr()
    assert cli.main(["animate", str(run_dir), "--out", str(out)]) == 2
    assert "exists" in capsys.readouterr().err


@pytest.mark.parametrize(
    "args, words",
    [
        (["--every", "0"], "--every"),
        (["--exaggerate", "-1"], "--exaggerate"),
        (["--out", "swing.mp4"], "GIF"),
    ],
)
def test_animate_bad_input_is_one_line(tiny_cli_run, tmp_path, capsys, args, words):
    _, run_dir, _, _ = tiny_cli_run
    args = [a if a != "swing.mp4" else str(tmp_path / a) for a in args]
    if "--out" not in args:
        args += ["--out", str(tmp_path / "x.gif")]
    assert cli.main(["animate", str(run_dir)] + args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0]


def test_animate_a_directory_that_is_not_a_run(tmp_path, capsys):
    assert cli.main(["animate", str(tmp_path)]) == 2
    assert "no trajectory.npz" in capsys.readouterr().err
