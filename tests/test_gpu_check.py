"""The accelerator check script (experiments/gpu_check.sh), run on the CPU with tiny populations."""

import json
import os
import subprocess
import sys

import pytest

from swing_mjx import cli


@pytest.mark.slow  # bench subprocesses and a short optimisation (~3 min on 2 cores): make test-all
def test_gpu_check_writes_its_json(tmp_path):
    env = dict(
        os.environ,
        PYTHON=sys.executable,
        GPU_CHECK_POPS="8,16",
        GPU_CHECK_NATIVE_MAX="8",
        GPU_CHECK_RUN_POP="8",
        GPU_CHECK_RUN_GENS="1",
    )
    subprocess.run(
        ["bash", "experiments/gpu_check.sh", str(tmp_path)], env=env, check=True, capture_output=True
    )
    s = json.loads((tmp_path / "gpu_check.json").read_text())
    assert set(s["mjx_swings_per_s"]) == {"8", "16"} and set(s["native_swings_per_s"]) == {"8"}
    assert s["optimise"]["population"] == 8 and s["optimise"]["generations"] == 1 and s["devices"]


def test_bench_populations_are_checked(capsys):
    with pytest.raises(SystemExit) as e:
        cli.main(["bench", "--pops", "1024,x"])
    assert e.value.code == 2 and "expected populations like 1024,4096" in capsys.readouterr().err
