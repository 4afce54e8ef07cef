"""Fault injection: a small `optimise` stopped at each stage (compiling, a generation, the polish
of its best, the report's re-simulation, the writing of its files) by SIGTERM or SIGKILL, then
`--resume`d, ends on the uninterrupted run's `best.json`, byte for byte; a checkpoint write that
fails (a full disk) stops the run with one line and leaves the previous checkpoint intact."""

from __future__ import annotations

import errno
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from swing_mjx import cli, rundir, runtime
from swing_mjx.search import checkpoints, kernel, run

ROOT = Path(__file__).resolve().parents[1]
SMALL = [
    "sim.horizon=0.3",
    "optimiser.population=8",
    "optimiser.generations=4",
    "optimiser.checkpoint_every=1",
]
STAGES = {  # a line the run prints as it enters the stage
    "compile": "compiling the evaluation",
    "generation": "gen    2/4",
    "polish": "polishing the search's best",
    "report": "re-simulating the swing",
    "files": "writing the trajectory",
}


def _command(out: Path, *extra: str) -> list[str]:
    sets = [arg for s in SMALL for arg in ("--set", s)]
    return [
        sys.executable,
        "-m",
        "swing_mjx",
        "optimise",
        "configs/quick.toml",
        "--out",
        str(out),
        *sets,
        *extra,
    ]


def _run(out: Path, *extra: str) -> subprocess.CompletedProcess:
    return subprocess.run(_command(out, *extra), cwd=ROOT, capture_output=True, text=True, timeout=600)


def _stopped_at(out: Path, line: str, sig: signal.Signals) -> tuple[int, str]:
    """The run started, sent `sig` as it prints `line`; its exit code and what it printed after."""
    proc = subprocess.Popen(
        _command(out), cwd=ROOT, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True
    )
    for printed in proc.stderr:
        if line in printed:
            proc.send_signal(sig)
            break
    rest = proc.stderr.read()
    return proc.wait(timeout=600), rest


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory) -> bytes:
    out = tmp_path_factory.mktemp("faults") / "whole"
    done = _run(out)
    assert done.returncode == 0, done.stderr[-2000:]
    return (out / "best.json").read_bytes()


def _interrupt_and_resume(tmp_path: Path, stage: str, sig: signal.Signals, uninterrupted: bytes) -> None:
    out = tmp_path / f"{stage}_{sig.name}"
    rc, rest = _stopped_at(out, STAGES[stage], sig)
    if sig == signal.SIGKILL:
        assert rc == -signal.SIGKILL
    else:
        stops = [line for line in rest.splitlines() if "stopped by SIGTERM" in line]
        assert rc == runtime.EXIT_INTERRUPTED and len(stops) == 1 and stops[0].endswith("--resume`"), rest[
            -2000:
        ]
    assert not (out / "best.json").exists()  # not taken for a finished run
    done = _run(out, "--resume")
    assert done.returncode == 0, done.stderr[-2000:]
    assert (out / "best.json").read_bytes() == uninterrupted


def test_killed_at_a_generation_then_resumed_ends_on_the_uninterrupted_result(tmp_path, uninterrupted):
    _interrupt_and_resume(tmp_path, "generation", signal.SIGKILL, uninterrupted)


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL], ids=lambda s: s.name)
@pytest.mark.parametrize("stage", list(STAGES))
def test_stopped_at_every_stage_then_resumed_ends_on_the_uninterrupted_result(
    tmp_path, stage, sig, uninterrupted
):
    _interrupt_and_resume(tmp_path, stage, sig, uninterrupted)


def test_a_full_disk_at_a_checkpoint_stops_in_one_line_and_keeps_the_previous_one(
    tmp_path, monkeypatch, capsys
):
    out = tmp_path / "full"
    savez = np.savez
    calls = []

    def full_on_the_third(f, **arrays):
        calls.append(1)
        if len(calls) == 3:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return savez(f, **arrays)

    monkeypatch.setattr(run.np, "savez", full_on_the_third)
    sets = [arg for s in SMALL for arg in ("--set", s)]
    assert cli.main(["optimise", "configs/quick.toml", "--out", str(out), *sets]) == rundir.EXIT_WRITE_FAILED
    lines = [line for line in capsys.readouterr().err.splitlines() if line.startswith("swing-mjx: error:")]
    assert len(lines) == 1 and "No space left on device" in lines[0] and lines[0].endswith("--resume`")
    state, hist = checkpoints.load(
        out / checkpoints.CHECKPOINT, _config(), kernel.strategy_of(_config().optimiser)
    )
    assert int(state.gen) == 2 and len(hist) == 2  # generations 0 and 1: the second checkpoint, whole
    assert not (out / (checkpoints.CHECKPOINT + ".tmp")).exists() and not (out / "best.json").exists()


def test_a_full_disk_at_the_first_checkpoint_ends_with_a_command_that_then_works(
    tmp_path, monkeypatch, capsys
):
    """No checkpoint written yet: the line's command starts the run again (the partial run moved
    aside), where the same command without a flag would be refused as a run directory in use."""
    out = tmp_path / "full"
    savez = np.savez

    def full_once(f, **arrays):
        monkeypatch.setattr(run.np, "savez", savez)
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(run.np, "savez", full_once)
    argv = ["optimise", "configs/quick.toml", "--out", str(out)] + [
        arg for s in SMALL for arg in ("--set", s)
    ]
    monkeypatch.setattr(sys, "argv", ["swing-mjx", *argv])
    assert cli.main(argv) == rundir.EXIT_WRITE_FAILED
    line = [x for x in capsys.readouterr().err.splitlines() if x.startswith("swing-mjx: error:")][-1]
    command = line.split("`")[1].split()
    assert command[0] == "swing-mjx" and command[-1] == "--force", line
    assert cli.main(command[1:]) == 0  # the command it names runs
    assert (out / "best.json").is_file() and (tmp_path / "full.1").is_dir()


def _config():
    from swing_mjx import config

    return config.load("configs/quick.toml", SMALL)
