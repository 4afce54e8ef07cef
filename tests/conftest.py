"""Shared, compiled-once fixtures: MJX compiles take 5-20 s each, so tests reuse them."""

import os
import tempfile

os.environ.setdefault("XLA_FLAGS", "--xla_force_host_platform_device_count=2")
# one persistent compilation cache for the session (also for the CLI subprocesses the tests start):
# the same computation compiled twice, e.g. by a fixture and by the CLI, compiles once
os.environ.setdefault("JAX_COMPILATION_CACHE_DIR", tempfile.mkdtemp(prefix="swing_mjx_jax_cache_"))
os.environ.setdefault("JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS", "1")

import pytest  # noqa: E402

from swing_mjx import config, controls, model, simulate  # noqa: E402


@pytest.fixture(scope="session")
def cfg():
    return config.load("configs/paper.toml")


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
