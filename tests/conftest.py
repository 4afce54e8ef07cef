"""Shared, compiled-once fixtures: MJX compiles take 5-20 s each, so tests reuse them."""

import os

os.environ.setdefault("XLA_FLAGS", "--xla_force_host_platform_device_count=2")

import pytest  # noqa: E402

from swing_mjx import config, model, simulate  # noqa: E402


@pytest.fixture(scope="session")
def cfg():
    return config.load("configs/paper.toml")


@pytest.fixture(scope="session")
def built(cfg):
    return model.build(cfg)


@pytest.fixture(scope="session")
def sim(built, cfg):
    return simulate.make(built, cfg)
