"""What the command line answers before the engines load: argument and config errors, `--help`,
`--version`, `config --list` with its sources, and a finished-run command on a run that has not
finished (one line with the command that continues it)."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
QUICK = str(ROOT / "configs/quick.toml")

PROBE = """
import contextlib, io, sys
from swing_mjx import cli
err = io.StringIO()
with contextlib.redirect_stderr(err):
    try:
        rc = cli.main(sys.argv[1:])
    except SystemExit as stop:
        rc = stop.code
print(rc, "jax" in sys.modules, "mujoco" in sys.modules, err.getvalue().strip().splitlines())
"""


def _probe(*args: str) -> tuple[int, bool, bool, list[str]]:
    done = subprocess.run([sys.executable, "-c", PROBE, *args], capture_output=True, text=True, check=True)
    rc, jax_loaded, mujoco_loaded, lines = done.stdout.strip().splitlines()[-1].split(" ", 3)
    return int(rc), jax_loaded == "True", mujoco_loaded == "True", ast.literal_eval(lines)


@pytest.mark.parametrize(
    "args, says",
    [
        (["optimise", QUICK, "--resume"], "--resume needs --out"),
        (["simulate", QUICK, "--force"], "--force needs --out"),
        (["optimise", QUICK, "--set", "sim.dt=-1"], "config key 'sim.dt'"),
        (["sweep", QUICK, "--set", "optimiser.nonsense=1"], "optimiser.nonsense"),
        (["simulate", str(ROOT / "configs/no_such.toml")], "no_such.toml"),
        (["bench", "--seeds", "0-4"], "--seeds needs --solve"),
    ],
)
def test_input_errors_answer_in_one_line_before_jax_and_mujoco_load(args, says):
    rc, jax_loaded, mujoco_loaded, lines = _probe(*args)
    assert rc == 2 and len(lines) == 1 and says in lines[0] and lines[0].startswith("swing-mjx: error:")
    assert not jax_loaded and not mujoco_loaded


@pytest.mark.parametrize("flag", ["--help", "--version"])
def test_help_and_version_load_no_engine(flag):
    rc, jax_loaded, mujoco_loaded, _ = _probe(flag)
    assert rc == 0 and not jax_loaded and not mujoco_loaded


def test_config_list_names_the_ball_constants_sources():
    rc, jax_loaded, _, _ = _probe("config", "--list", str(ROOT / "configs/carry.toml"))
    assert rc == 0 and not jax_loaded
    listing = subprocess.run(
        [sys.executable, "-m", "swing_mjx", "config", "--list", str(ROOT / "configs/carry.toml")],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    ball = listing.split("[ball]\n", 1)[1].split("\n\n", 1)[0].splitlines()
    # the integrator's step and horizon and the objective's cost off the fairway are choices, not
    # constants; the carry's price of a penalty is the config of record's research choice
    choices = ("flight_dt", "flight_horizon", "offline_cost", "carry_per_mps")
    physical = [line for line in ball if not line.startswith(choices)]
    assert len(physical) == 16 and all("; source: " in line for line in physical)
    assert [line for line in ball if line.startswith("carry_per_mps")][0].endswith("the config of record's")
    assert (
        "source: Bearman & Harvey 1976" in listing
        and "source: Smits & Smith 1994" in listing
        and "source: MacKenzie & Sprigings 2009, Table 1" in listing
    )


@pytest.mark.parametrize("command", ["report", "plot", "page", "animate"])
def test_a_finished_run_command_on_an_unfinished_run_names_the_resume(tmp_path, command):
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.toml").write_text("")
    (run / "checkpoint.npz").write_bytes(b"")
    argv = ["swing-mjx", "optimise", "configs/quick.toml", "--out", str(run), "--force"]
    (run / "provenance.json").write_text(json.dumps({"runs": [{"command": argv}]}))
    rc, jax_loaded, _, lines = _probe(command, str(run))
    resume = f"swing-mjx optimise configs/quick.toml --out {run} --resume"
    assert rc == 2 and lines == [
        f"swing-mjx: error: '{run}': not a finished run (a checkpoint, no best.json): continue it with `{resume}`"
    ]
    assert not jax_loaded


def test_seed_and_population_lists_are_read_or_refused():
    import argparse

    from swing_mjx import cli

    assert cli.seed_list("0-4") == [0, 1, 2, 3, 4] and cli.seed_list("0,2,5") == [0, 2, 5]
    assert cli._pop_list("64,1024") == [64, 1024]
    for text, says in (("3-1", "seeds like 0-4"), ("a", "seeds like 0-4"), ("-1", "each at least 0")):
        with pytest.raises(argparse.ArgumentTypeError, match=says):
            cli.seed_list(text)
    with pytest.raises(argparse.ArgumentTypeError, match="each at least 4"):
        cli._pop_list("2")
