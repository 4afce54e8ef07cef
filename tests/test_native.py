"""The native peer (mujoco.rollout, one step at a time for the population) runs the same swings."""

import numpy as np
import pytest

from swing_mjx import native, simulate


def test_population_rollout_matches_single_swing_loop(built, cfg):
    n = 400
    x = np.stack([simulate.timing_vector(cfg), simulate.timing_vector(cfg) * 0.8])
    x[:, 4:] = 0.3
    final = native.population_rollout(built, cfg, x, n, threads=2)
    nq = built.mj.nq
    for i in range(2):
        rows, _, _ = native.trajectory(built, cfg, x[i], n + 1)
        # the trajectory's row k holds the state at the start of step k: row n is after n steps
        q = np.deg2rad(rows[n, 1:5]) - np.array([0, 0, 0, np.pi])
        assert np.allclose(final[i, 1 : 1 + 4], q, atol=1e-9)
    assert not np.allclose(final[0, 1 : 1 + nq], final[1, 1 : 1 + nq])


@pytest.mark.slow
def test_bench_quick_json():
    import json
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, "-m", "swing_mjx", "bench", "--quick", "--json"],
        capture_output=True,
        text=True,
        check=True,
    )
    res = json.loads(out.stdout)
    assert res["ratio_mjx_over_native"] > 0
    assert {r["population"] for r in res["mjx"]} == {64, 256, 1024}
