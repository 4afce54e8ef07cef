"""One search population over two local processes (jax.distributed, gloo collectives on CPU), on
MJX and on the C engine: the same seed gives the same run as one process, and only process 0
writes."""

import json
import os
import socket
import subprocess
import sys

import pytest
from conftest import TINY

from swing_mjx import cli, distributed
from swing_mjx.evaluation import summary

SETS = sum([["--set", s] for s in TINY], [])


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _two_processes(cmd: list[str], stdout) -> list[subprocess.Popen]:
    """`cmd` as processes 0 and 1 of a two-process run on localhost, one host device each."""
    env = dict(os.environ, XLA_FLAGS="--xla_force_host_platform_device_count=1")
    port = _free_port()
    return [
        subprocess.Popen(
            cmd + ["--coordinator", f"127.0.0.1:{port}", "--num-processes", "2", "--process-id", str(i)],
            env=env,
            stdout=stdout,
            stderr=subprocess.PIPE,
            text=True,
        )
        for i in range(2)
    ]


def test_two_processes_give_the_one_process_result(tiny_cli_run, tmp_path):
    rc, one, _, _ = tiny_cli_run  # one process with two host devices (conftest)
    assert rc == 0
    # two processes with one device each: the same two shards of the population
    two = tmp_path / "two"
    cmd = [sys.executable, "-m", "swing_mjx", "optimise", "configs/quick.toml", "--out", str(two)] + SETS
    procs = _two_processes(cmd, subprocess.PIPE)
    outs = [p.communicate(timeout=900) for p in procs]
    for p, (_, err) in zip(procs, outs):
        assert p.returncode == 0, err[-2000:]
    a, b = (json.loads((d / "best.json").read_text()) for d in (one, two))
    assert outs[0][0].splitlines()[0] == summary.headline(b["report"])  # process 0 reports
    assert outs[1][0] == "" and "gen " not in outs[1][1]  # process 1 is quiet
    assert a["variables"] == b["variables"] and a["fitness"] == b["fitness"]
    assert a["report"] == b["report"]
    hist = [[r.split(",")[:6] for r in (d / "history.csv").read_text().splitlines()] for d in (one, two)]
    assert hist[0] == hist[1] and len(hist[0]) == 6  # header + generations 0..4, elapsed aside
    prov = json.loads((two / "provenance.json").read_text())["runs"]
    assert len(prov) == 1 and prov[0]["jax_devices"] == 2  # one record, by process 0, of 2 global devices


def test_the_c_engine_over_two_processes_gives_the_one_process_result(tmp_path):
    """The default engine over two local processes: each steps its block of the same population on
    the C engine and the fitnesses are gathered, so the run is the one-process run, generation by
    generation, and only process 0 writes."""
    native = SETS + ["--set", 'optimiser.engine="native"']
    base = [sys.executable, "-m", "swing_mjx", "optimise", "configs/quick.toml", "--out"]
    one = subprocess.run(base + [str(tmp_path / "one")] + native, capture_output=True, text=True, timeout=900)
    assert one.returncode == 0, one.stderr[-2000:]
    procs = _two_processes(base + [str(tmp_path / "two")] + native, subprocess.PIPE)
    outs = [p.communicate(timeout=900) for p in procs]
    for p, (_, err) in zip(procs, outs):
        assert p.returncode == 0, err[-2000:]
    a, b = (json.loads((tmp_path / d / "best.json").read_text()) for d in ("one", "two"))
    assert a["variables"] == b["variables"] and a["fitness"] == b["fitness"]
    hist = [
        [r.split(",")[:6] for r in (tmp_path / d / "history.csv").read_text().splitlines()]
        for d in ("one", "two")
    ]
    assert hist[0] == hist[1] and len(hist[0]) == 6
    assert outs[1][0] == "" and "gen " not in outs[1][1]  # process 1 is quiet


@pytest.mark.parametrize(
    "flags, words",
    [
        (["--coordinator", "127.0.0.1:1234"], "go together"),
        (["--coordinator", "nohost", "--num-processes", "2", "--process-id", "0"], "HOST:PORT"),
        (["--coordinator", "h:1", "--num-processes", "2", "--process-id", "2"], "0..1"),
    ],
)
def test_bad_cluster_settings_are_one_line(flags, words, capsys):
    assert cli.main(["optimise", "configs/quick.toml"] + flags) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0]


def test_single_process_agrees_with_itself():
    assert distributed.agree(True) and not distributed.agree(False) and distributed.writer()


@pytest.mark.parametrize(
    "pid, words", [(0, "1 of 2 processes (process 1) did not join"), (1, "coordinator (process 0)")]
)
def test_a_peer_that_never_comes_is_one_line_after_the_timeout(pid, words, capsys, monkeypatch):
    """Process 0 alone, or process 1 with no coordinator: progress lines while waiting, then one
    error line naming who is missing, exit 2, before JAX's runtime is touched."""
    monkeypatch.setattr(distributed, "PROGRESS_S", 0.5)
    flags = ["--coordinator", f"127.0.0.1:{_free_port()}", "--num-processes", "2", "--process-id", str(pid)]
    assert cli.main(["optimise", "configs/quick.toml", "--init-timeout", "2"] + flags) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[0].startswith("waiting for") and all(line.startswith("waiting for") for line in err[:-1])
    assert err[-1].startswith("swing-mjx: error: --init-timeout:") and words in err[-1]


@pytest.mark.slow  # two processes and a kill (~45 s on 2 cores): make test-all
def test_a_peer_that_dies_mid_run_stops_the_others(tmp_path):
    """Process 1 killed after the run's first generations: process 0 stops within seconds, with
    one line naming process 1, exit 2 (JAX's collectives would wait, then abort)."""
    import signal
    import time

    sets = SETS + ["--set", "optimiser.generations=200"]
    cmd = [
        sys.executable,
        "-m",
        "swing_mjx",
        "optimise",
        "configs/quick.toml",
        "--out",
        str(tmp_path / "r"),
    ] + sets
    procs = _two_processes(cmd, subprocess.DEVNULL)
    try:
        for line in procs[0].stderr:
            if line.startswith("gen    2/200"):
                break
        procs[1].send_signal(signal.SIGKILL)
        t0 = time.time()
        rest = procs[0].stderr.read()
        procs[0].wait(timeout=60)
        took = time.time() - t0
    finally:
        for p in procs:
            if p.poll() is None:
                p.kill()
    assert procs[0].returncode == 2 and took < 30
    # the last line, stripped: XLA's C++ logging writes to the same descriptor from its own threads
    # and can leave indentation before the line (seen under a loaded machine)
    last = rest.strip().splitlines()[-1].strip()
    assert last.startswith("swing-mjx: error: process 1 stopped mid-run")
