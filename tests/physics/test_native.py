"""The native peer (mujoco.rollout, one step at a time for the population) runs the same swings."""

import numpy as np
import pytest

from swing_mjx import config
from swing_mjx.physics import controls, model, native, simulate


def test_population_rollout_matches_single_swing_loop(built, cfg, timing):
    """Two members that differ in timing and in the validation scales (honoured by both loops)."""
    n = 400
    x = np.stack([controls.ravel(timing, xp=np), controls.ravel(timing, xp=np) * 0.8])
    x[:, 4:] = 0.3
    x = np.concatenate([x, [[1.0, 1.0], [1.2, 0.8]]], axis=1)
    genes = controls.unravel(controls.ScaledTiming, x)
    final, ran = native.population_rollout(built, cfg, genes, n, threads=2)
    assert ran == n
    nq = built.mj.nq
    for i in range(2):
        rows, _, _ = native.trajectory(built, cfg, controls.unravel(controls.ScaledTiming, x[i]), n + 1)
        # the trajectory's row k holds the state at the start of step k: row n is after n steps
        q = np.deg2rad(rows[n, 1:5]) - np.array([0, 0, 0, np.pi])
        assert np.allclose(final[i, 1 : 1 + 4], q, atol=1e-9)
    assert not np.allclose(final[0, 1 : 1 + nq], final[1, 1 : 1 + nq])
    # the scales act: the same timing with other scales ends elsewhere
    a, b = x[1].copy(), x[1].copy()
    b[8:] = [1.3, 1.3]
    other, _ = native.population_rollout(
        built, cfg, controls.unravel(controls.ScaledTiming, np.stack([a, b])), n, 2
    )
    assert not np.allclose(other[0, 1:5], other[1, 1:5])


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
    ratio = res["ratio_mjx_over_native"]  # None where the medians differ by less than the spread
    assert ratio is None or 0.05 < ratio < 50  # both sides ran the same swings, timed
    assert set(res["ratio_by_population"]) == {"64", "1024"}
    assert all(len(r["seconds_each"]) == res["repeats"] for r in res["mjx"] + res["native"])
    assert {r["population"] for r in res["mjx"]} == {64, 1024} and res["horizon_scaling"] == []
    assert res["engine_choice"]["population"] == 64  # the default config's own


def test_population_rollout_stops_after_every_members_impact(built, cfg, timing):
    """The stop rule of simulate.summary: the first check (every chunk) after the last impact."""
    from swing_mjx.physics import simulate

    late = controls.ravel(timing, xp=np)
    early = late.copy()
    early[:4] -= 0.01  # the same swing, 10 ms earlier: the config's own swing is the last to strike
    genes = controls.unravel(controls.Timing, np.stack([early, late]))
    n = cfg.sim.n_steps
    _, ran = native.population_rollout(built, cfg, genes, n, threads=2, stop_at_impact=True)
    g = simulate.GeometryParams.from_built(built)
    t_late = simulate.impact_from_rows(native.trajectory(built, cfg, genes_of(late), n)[0], g)[0]
    k_cross = int(np.floor(t_late / cfg.sim.dt)) + 1  # the step whose sample first lies past the plane
    chunk = simulate.chunk_length(n, cfg.sim.chunk_steps)
    assert ran == -(-(k_cross + 1) // chunk) * chunk < n


def genes_of(x):
    return controls.unravel(controls.Timing, x)


def test_ulnar_stop_holds_the_wrist_on_the_c_engine(built, cfg, timing):
    """The default swing uncocks the wrist to 151 deg over the horizon; a stiff ulnar stop at 140
    deg (passive.wrist_max_*) holds it within 2 deg of that."""
    c = simulate.COL
    free, _, _ = native.trajectory(built, cfg, timing, cfg.sim.n_steps)
    stop = [
        "passive.wrist_max_deg=140.0",
        "passive.wrist_max_stiffness=5000.0",
        "passive.wrist_max_damping=30.0",
    ]
    scfg = config.load("configs/paper.toml", overrides=stop)
    held, _, _ = native.trajectory(model.build(scfg), scfg, timing, scfg.sim.n_steps)
    assert free[:, c["q_wrist"]].max() > 150.0
    assert 140.0 < held[:, c["q_wrist"]].max() < 142.0


def test_bench_gives_no_ratio_where_the_spread_is_larger_than_the_difference():
    from swing_mjx.studies import bench

    def timed(seconds, spread, pop=100, steps=1000):
        return {
            "population": pop,
            "seconds": seconds,
            "spread_s": spread,
            "steps_per_s": pop * steps / seconds,
        }

    assert bench.ratio(timed(1.0, 0.3), timed(1.2, 0.1)) is None  # 0.2 s apart, 0.3 s of noise
    assert bench.ratio(timed(1.0, 0.05), timed(2.0, 0.1)) == 2.0  # 1 s apart, 0.1 s of noise
    assert bench.ratio(timed(1.0, 0.0, pop=64), timed(4.0, 0.5, pop=256)) is None  # the same per member
    times = bench._times(lambda: None, 3)
    assert len(times["seconds_each"]) == 3 and times["spread_s"] >= 0


def test_bench_says_which_engine_is_faster_at_the_configs_population():
    from swing_mjx.studies import bench

    res = {"ratio_by_population": {"64": 0.5, "256": None, "1024": 1.4, "4096": 2.0}}
    c = bench.engine_choice(res, 64)
    assert c["faster"] == "native" and c["mjx_faster_from_population"] == 1024
    assert "the C engine, 2.00x MJX's steps/s" in bench._choice_text(
        c
    ) and "from P = 1024" in bench._choice_text(c)
    assert bench.engine_choice(res, 256)["faster"] is None  # within the noise
    assert bench.engine_choice(res, 4096)["faster"] == "mjx"
    none = bench.engine_choice({"ratio_by_population": {"64": 0.4}}, 64)
    assert none["mjx_faster_from_population"] is None and "none of them" in bench._choice_text(none)
