"""The search on the C engine (native_search.py) against the MJX search: the same fitness."""

import numpy as np
import pytest

from swing_mjx import commands, config, native_search, objectives, run, simulate


@pytest.fixture(scope="module")
def prob(cfg, su):
    return run.make_problem(config.merge(cfg, {"optimiser": {"population": 6, "generations": 2}}), su)


def test_the_c_engine_scores_a_population_as_mjx_does(prob, su, params):
    """The config's own swing (it hits the ball) and five others moved from it: fitness, penalty
    and Gx on the C engine (float64, mujoco.rollout, the measures from its sensors) as on MJX
    (float32, one compiled summary)."""
    x0 = commands.config_member(prob)
    rng = np.random.default_rng(0)
    x = np.clip(x0 + rng.normal(0.0, 0.01, (6, x0.size)) * (np.arange(6) > 0)[:, None], prob.lo, prob.hi)
    fn, pn, gn = native_search.evaluate(prob, x)
    ball = simulate.ball_of(su, params)
    for i in range(6):
        timing, p = run.member(prob, x[i], params)
        s = run.summary_jit(su, timing, p, prob.ref)
        pens = objectives.penalties(s, ball, prob.cfg.penalty)
        assert fn[i] == pytest.approx(
            float(objectives.score(prob.objective, s, ball, prob.cfg.penalty)), abs=0.02
        )
        assert pn[i] == pytest.approx(float(sum(pens.values())), abs=0.02)
        assert gn[i] == pytest.approx(float(objectives.gx(s)), abs=0.01)
    assert gn[0] > 30  # the config's swing hits: the comparison covers an impact


def test_the_papers_ga_runs_on_the_c_engine(prob):
    res = run.optimise(prob, step_fns=native_search.make_steps(prob), log=lambda s: None)
    hist = res["history"]
    assert hist.shape[0] == 3 and np.all(np.diff(hist[:, 1]) >= 0)
    again = native_search.evaluate(prob, res["best_x"][None])[0][0]
    assert res["best_f"] == pytest.approx(float(again), abs=1e-4)
