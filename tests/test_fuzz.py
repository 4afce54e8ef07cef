"""Property-based tests (Hypothesis) of what a user types or hands in: the config file, `--set`
values and the golfer CSV. Every generated input either loads or is refused with the package's own
one-line error, never another exception, and the line names the key (or the file, and the line)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from swing_mjx import config
from swing_mjx.measures import kinematics

KEYS = sorted(
    f"{name}.{key}" for name, sec in config.sections(config.Config()).items() for key in config.keys(sec)
)
FUZZ = settings(max_examples=150, deadline=None)

toml_scalars = st.one_of(
    st.integers(-(10**6), 10**6).map(str),
    st.floats(allow_nan=True, allow_infinity=True).map(
        lambda v: (
            "nan" if math.isnan(v) else ("inf" if v == math.inf else "-inf" if v == -math.inf else repr(v))
        )
    ),
    st.booleans().map(lambda b: "true" if b else "false"),
    st.text(st.characters(codec="utf-8", exclude_characters='"\\\n\r'), max_size=12).map(lambda s: f'"{s}"'),
)
toml_values = st.one_of(
    toml_scalars, st.lists(toml_scalars, max_size=5).map(lambda xs: "[" + ", ".join(xs) + "]")
)
raw_text = st.text(st.characters(codec="utf-8", exclude_categories=["Cs"]), max_size=20)


def _key_named(message: str, key: str) -> bool:
    section, name = key.rsplit(".", 1)
    return key in message or (section in message and name in message)


@FUZZ
@given(key=st.sampled_from(KEYS), value=st.one_of(toml_values, raw_text))
def test_a_set_of_a_real_key_loads_or_names_the_key(key, value):
    try:
        config.load(None, [f"{key}={value}"])
    except config.ConfigError as e:
        message = str(e)
        assert "\n" not in message and _key_named(message, key), message


@FUZZ
@given(item=raw_text)
def test_any_set_text_loads_or_is_one_config_error(item):
    try:
        config.load(None, [item])
    except config.ConfigError as e:
        assert "\n" not in str(e) and str(e)


@FUZZ
@given(
    entries=st.lists(
        st.tuples(st.sampled_from(KEYS + ["sim.nonsense", "nosuch.key"]), toml_values), max_size=6
    )
)
def test_a_config_file_loads_or_names_its_key(tmp_path_factory, entries):
    by_section: dict[str, dict[str, str]] = {}
    for key, value in entries:
        section, name = key.rsplit(".", 1)
        by_section.setdefault(section, {})[name] = value
    text = "".join(
        f"[{s}]\n" + "".join(f"{k} = {v}\n" for k, v in kv.items()) for s, kv in by_section.items()
    )
    path = tmp_path_factory.mktemp("cfg") / "fuzz.toml"
    path.write_text(text)
    try:
        config.load(path)
    except config.ConfigError as e:
        message = str(e)
        assert "\n" not in message
        named = any(_key_named(message, f"{s}.{k}") for s, kv in by_section.items() for k in kv)
        unknown_section = any(f"config section '{s}': unknown" in message for s in by_section)
        assert named or unknown_section or str(path) in message, message


cell = st.one_of(
    st.floats(-400, 400).map(lambda v: f"{v:.3f}"),
    st.sampled_from(["", "nan", "inf", "x", "1e999", " 12 "]),
)
row = st.lists(cell, min_size=0, max_size=5).map(", ".join)


@FUZZ
@given(
    header=st.sampled_from(
        ["time (s), torso (deg), arm (deg), club (deg)", "time, torso, arm", "", "# a comment"]
    ),
    rows=st.lists(row, max_size=40),
    good=st.integers(0, 60),
)
def test_a_golfer_file_loads_or_names_the_file(tmp_path_factory, header, rows, good):
    t = np.linspace(0.0, 0.3, good)
    clean = [f"{a:.4f}, {-90 + 300 * a:.3f}, {120 - 200 * a:.3f}, {20 + 500 * a:.3f}" for a in t]
    path: Path = tmp_path_factory.mktemp("golfer") / "golfer.csv"
    path.write_text("\n".join([header, *clean, *rows]) + "\n")
    try:
        kinematics.load(path, 12.0, 6)
    except kinematics.KinematicsError as e:
        message = str(e)
        assert "\n" not in message and str(path) in message, message
