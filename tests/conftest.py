"""Shared, compiled-once fixtures: MJX compiles take 5-20 s each, so tests reuse them."""

import os
import tempfile

os.environ.setdefault("XLA_FLAGS", "--xla_force_host_platform_device_count=2")
# one persistent compilation cache for the session (also for the CLI subprocesses the tests start):
# the same computation compiled twice, e.g. by a fixture and by the CLI, compiles once
os.environ.setdefault("JAX_COMPILATION_CACHE_DIR", tempfile.mkdtemp(prefix="swing_mjx_jax_cache_"))
os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", "1")

import pytest  # noqa: E402

from swing_mjx import config
from swing_mjx.physics import controls, model, simulate

# the search's default step is RK4, which MJX compiles in about 90 s on a 2-core CPU against 10 s for
# Euler; the tests that step MJX step the default problem at Euler (the same model and measures),
# and tests/search/test_native_search.py checks MJX's RK4 against the C engine's
MJX_STEP = {"sim": {"integrator": "euler"}}


@pytest.fixture(scope="session")
def cfg():
    """configs/paper.toml at Euler's step (MJX_STEP), for the tests that step it on MJX."""
    return config.merge(config.load("configs/paper.toml"), MJX_STEP)


@pytest.fixture(scope="session")
def built(cfg):
    return model.build(cfg)


@pytest.fixture(scope="session")
def su(built, cfg):
    """The simulation setup of the default config (a static argument of the jitted functions)."""
    return simulate.setup(built, cfg)


@pytest.fixture(scope="session")
def params(built, cfg):
    return simulate.default_params(built, cfg.timing)


@pytest.fixture(scope="session")
def timing(cfg):
    """The config's own onsets and durations."""
    return controls.from_config(controls.Timing, cfg.timing)


# the tiny optimisation the CLI tests run (quick.toml reduced to seconds a generation)
TINY = [
    "sim.horizon=0.3",
    "sim.dt=0.0005",
    'sim.integrator="euler"',
    'optimiser.engine="mjx"',
    "optimiser.population=8",
    "optimiser.generations=4",
    "optimiser.checkpoint_every=2",
    "optimiser.polish_steps=0",  # the polish has its own tests (test_polish.py)
]


@pytest.fixture(scope="session")
def tiny_cli_run(tmp_path_factory):
    """`swing-mjx optimise configs/quick.toml --json --out DIR` with TINY, in this process (two
    host devices), once: (exit code, DIR, stdout, stderr)."""
    import contextlib
    import io

    from swing_mjx import cli

    out = tmp_path_factory.mktemp("cli") / "run"
    so, se = io.StringIO(), io.StringIO()
    args = ["optimise", "configs/quick.toml", "--json", "--out", str(out)] + sum(
        [["--set", s] for s in TINY], []
    )
    with contextlib.redirect_stdout(so), contextlib.redirect_stderr(se):
        rc = cli.main(args)
    return rc, out, so.getvalue(), se.getvalue()
