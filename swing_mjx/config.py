"""Configuration: one TOML file holds every physical and numerical parameter, with units.

The schema below is the single source of truth for keys, types, units and defaults. A config
file may set any subset of it; unknown keys, wrong types and out-of-range values are rejected
with one line naming the key and the value (`ConfigError`). Table 1 and Table 2 values are from
MacKenzie & Sprigings (2009), Sports Engineering 11:165-175, converted to SI.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import tomllib

JOINTS = ("torso", "shoulder", "arm", "wrist")
SEGMENTS = ("torso", "arm", "club_proximal", "club_mid1", "club_mid2", "club_distal")


class ConfigError(ValueError):
    """A bad config key or value; the message is one line naming the key and the value."""


def _pos(x: float) -> bool:
    return x > 0


def _nonneg(x: float) -> bool:
    return x >= 0


# (default, unit, check or None). Lists are length-checked against the default.
_SEG = {
    # mass kg, length m, cm [x, y, z] m, inertia [Ix, Iy, Iz] kg m^2 (Table 2; cm and kg cm^2 -> SI)
    "torso": (34.61, 0.400, [0.0, 0.0, 0.0], [0.3655, 0.3655, 0.3655]),
    "arm": (3.431, 0.600, [0.0, 0.0, 0.261], [0.1076, 0.1096, 0.005806]),
    "club_proximal": (0.534, 0.300, [0.0, 0.0, 0.056], [0.001181, 0.001181, 0.0006287]),
    "club_mid1": (0.021, 0.300, [0.0, 0.0, 0.149], [0.0001579, 0.0001579, 0.0000009]),
    "club_mid2": (0.020, 0.300, [0.0, 0.0, 0.149], [0.0001509, 0.0001509, 0.0000005]),
    "club_distal": (0.213, 0.225, [0.052, 0.047, 0.217], [0.0006621, 0.0008792, 0.00042]),
}
# Table 1: Tm N m, tau_act s, tau_deact s, omega_max rad/s, Gamma
_MUS = {
    "torso": (200.0, 0.020, 0.040, 30.0, 3.0),
    "shoulder": (160.0, 0.020, 0.040, 30.0, 3.0),
    "arm": (60.0, 0.020, 0.040, 60.0, 3.0),
    "wrist": (90.0, 0.020, 0.040, 60.0, 3.0),
}


def _schema() -> dict[str, dict[str, tuple[Any, str, Any]]]:
    s: dict[str, dict[str, tuple[Any, str, Any]]] = {}
    for name, (m, length, cm, inertia) in _SEG.items():
        s[f"segments.{name}"] = {
            "mass": (m, "kg", _pos),
            "length": (length, "m", _pos),
            "cm": (cm, "m", None),
            "inertia": (inertia, "kg m^2", lambda v: all(x > 0 for x in v)),
        }
    for name, (tm, ta, td, wm, g) in _MUS.items():
        s[f"muscles.{name}"] = {
            "tm": (tm, "N m", _nonneg),
            "tau_act": (ta, "s", _pos),
            "tau_deact": (td, "s", _pos),
            "omega_max": (wm, "rad/s", _pos),
            "gamma": (g, "-", _pos),
        }
    s["muscles"] = {
        "eccentric_max": (1.5, "x Tm", lambda v: v >= 1.0),
    }
    s["passive"] = {
        # an anatomical stop on wrist cocking (not in the paper; see docs/model.md)
        "wrist_min_deg": (60.0, "deg", None),
        "wrist_stop_stiffness": (0.0, "N m/rad", _nonneg),
        "wrist_stop_damping": (0.0, "N m s/rad", _nonneg),
    }
    s["geometry"] = {
        # every open choice of the paper's lost figures 1-3, with its whole range (docs/model.md)
        "torso_tilt_deg": (30.0, "deg", None),
        "shoulder_axis_pose": ("top", "top/address", lambda v: v in ("top", "address")),
        "shoulder_axis_tilt_deg": (54.5, "deg from vertical", lambda v: 0 <= v <= 180),
        "shoulder_axis_azimuth_deg": (205.5, "deg from +x toward +y", lambda v: -360 <= v <= 360),
        "top_arm_elevation_deg": (19.85, "deg", lambda v: -90 <= v <= 90),
        "top_arm_azimuth_deg": (127.0, "deg from +x toward +y", lambda v: -360 <= v <= 360),
        "wrist_axis_deg": (63.43, "deg about the arm from Sz", lambda v: -360 <= v <= 360),
        "address_torso_deg": (76.03, "deg", None),
        "address_q_arm_deg": (35.29, "deg", None),
        "arm_rotation_sign": (-1, "+1/-1", lambda v: v in (1, -1)),
        "club_loft_deg": (10.5, "deg", lambda v: 0 <= v <= 60),
        "ball_height": (0.03, "m", None),
        "ball_offset": ([-0.075, 0.0, 0.0], "m", None),
    }
    s["initial"] = {
        "q_deg": ([0.0, 20.0, 0.0, 70.0], "deg", None),
        "torso_speed": (-5.0, "rad/s", None),
    }
    s["shaft"] = {
        "flex": ("R", "L/A/R/S/X/rigid/custom", lambda v: v in ("L", "A", "R", "S", "X", "rigid", "custom")),
        "cpm": (250.0, "cycles/min", _pos),
        # the named flexes' frequencies, L, A, R, S, X (butt clamped, head on)
        "flex_cpm": ([220.0, 235.0, 250.0, 265.0, 280.0], "cycles/min", lambda v: all(x > 0 for x in v)),
        "butt_tip_ratio": (3.5, "-", lambda v: v >= 1.0),
        "damping_ratio": (0.03, "-", _nonneg),
    }
    s["sim"] = {
        "dt": (0.0002, "s", _pos),
        "horizon": (0.40, "s", _pos),
        "integrator": ("euler", "euler/rk4/implicitfast", lambda v: v in ("euler", "rk4", "implicitfast")),
        "gravity": (9.81, "m/s^2", _nonneg),
    }
    s["timing"] = {
        # onset s, duration s per generator (torso, shoulder, arm, wrist): the default geometry's
        # speed optimum (make run, 2026-12-13); the paper's onsets 0, 0.07, 0.17, 0.16 s miss the ball
        # under it
        "onset": ([0.0786, 0.1242, 0.1387, 0.1895], "s", lambda v: all(x >= 0 for x in v)),
        "duration": ([0.2585, 0.2328, 0.0981, 0.1595], "s", lambda v: all(x >= 0 for x in v)),
        "tm_scale": (1.0, "-", _pos),
        "omega_scale": (1.0, "-", _pos),
    }
    s["camera"] = {
        # the paper's camera: 5.1 m away horizontally, 5.5 m up, looking at the swing
        "distance": (5.1, "m", _pos),
        "height": (5.5, "m", None),
        "target": ([0.0, -0.4, 0.9], "m", None),
    }
    s["penalty"] = {
        "no_impact": (50.0, "m/s", _nonneg),
        "miss_per_m": (100.0, "m/s per m", _nonneg),
        "miss_tolerance": (0.03, "m", _nonneg),
        "face_per_deg": (1.0, "m/s per deg", _nonneg),
        "face_tolerance_deg": (5.0, "deg", _nonneg),
        "arm_torso_per_m": (100.0, "m/s per m", _nonneg),
        "arm_torso_clearance": (0.10, "m", _nonneg),
        "range_per_deg": (0.5, "m/s per deg", _nonneg),
        "q_min_deg": ([-20.0, -10.0, -60.0, 40.0], "deg", None),
        "q_max_deg": ([200.0, 150.0, 200.0, 200.0], "deg", None),
    }
    s["optimiser"] = {
        "objective": ("speed", "speed/validate", lambda v: v in ("speed", "validate")),
        "population": (512, "-", lambda v: v >= 4),
        "generations": (100, "-", lambda v: v >= 1),
        "elite": (4, "-", _nonneg),
        "tournament": (3, "-", lambda v: v >= 1),
        "crossover_rate": (0.9, "-", lambda v: 0 <= v <= 1),
        "mutation_rate": (0.2, "-", lambda v: 0 <= v <= 1),
        "mutation_scale": (0.15, "x range", _nonneg),
        "mutation_decay": (2.0, "-", _nonneg),
        "seed": (0, "-", None),
        "checkpoint_every": (10, "generations", lambda v: v >= 1),
        "onset_bounds": ([0.0, 0.25], "s", None),
        "duration_bounds": ([0.0, 0.40], "s", None),
        "tm_scale_bounds": ([0.7, 1.3], "-", None),
        "omega_scale_bounds": ([0.7, 1.3], "-", None),
        "polish_steps": (0, "-", _nonneg),
        "polish_lr": (0.002, "s", _pos),
        "devices": (0, "0 = all host cores", _nonneg),
    }
    s["golfer"] = {
        "csv": ("", "path", None),
        "cutoff_hz": (12.0, "Hz", _pos),
        "poly_degree": (6, "-", lambda v: 1 <= v <= 12),
        # downswing start: "torso" = first torso rotation toward the target (the paper), "file" = t = 0
        "start": ("torso", "torso/file", lambda v: v in ("torso", "file")),
    }
    s["sweep"] = {
        "flexes": (["L", "A", "R", "S", "X", "rigid"], "-", None),
        "generations": (20, "-", lambda v: v >= 1),
        "population": (128, "-", lambda v: v >= 4),
    }
    return s


SCHEMA = _schema()


def defaults() -> dict[str, dict[str, Any]]:
    return {sec: {k: copy.deepcopy(v[0]) for k, v in keys.items()} for sec, keys in SCHEMA.items()}


def _flatten(d: dict, prefix: str = "") -> dict[str, Any]:
    """TOML tables -> {"section": {key: value}} with dotted section names."""
    out: dict[str, dict[str, Any]] = {}
    for k, v in d.items():
        name = f"{prefix}.{k}" if prefix else k
        if isinstance(v, dict):
            for sec, kv in _flatten(v, name).items():
                out.setdefault(sec, {}).update(kv)
        else:
            out.setdefault(prefix or "<top>", {})[k] = v
    return out


def _coerce(key: str, value: Any, default: Any) -> Any:
    def bad(why: str) -> ConfigError:
        return ConfigError(f"config key '{key}': {why} (got {value!r})")

    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise bad("expected true/false")
        return value
    if isinstance(default, int) and not isinstance(default, bool):
        if isinstance(value, bool) or not isinstance(value, int):
            if isinstance(value, float) and value.is_integer():
                return int(value)
            raise bad("expected an integer")
        return value
    if isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise bad("expected a number")
        if not math.isfinite(value):
            raise bad("must be finite")
        return float(value)
    if isinstance(default, str):
        if not isinstance(value, str):
            raise bad("expected a string")
        return value
    if isinstance(default, list):
        if not isinstance(value, list):
            raise bad(f"expected a list of {len(default)}")
        if default and isinstance(default[0], str):
            if not all(isinstance(x, str) for x in value):
                raise bad("expected a list of strings")
            return list(value)
        if len(value) != len(default):
            raise bad(f"expected a list of {len(default)} numbers")
        return [_coerce(key, x, 0.0) for x in value]
    raise bad("unsupported type")


def _check(cfg: dict) -> dict:
    for sec, keys in SCHEMA.items():
        for k, (_, unit, check) in keys.items():
            v = cfg[sec][k]
            if check is not None and not check(v):
                raise ConfigError(f"config key '{sec}.{k}': value out of range (got {v!r}, unit {unit})")
    t, sim = cfg["timing"], cfg["sim"]
    for name, on in zip(JOINTS, t["onset"]):
        if on >= sim["horizon"]:
            raise ConfigError(
                f"config key 'timing.onset': {name} onset {on} s is past the horizon {sim['horizon']} s"
            )
    if sim["dt"] >= sim["horizon"]:
        raise ConfigError(f"config key 'sim.dt': must be below the horizon (got {sim['dt']!r})")
    for b in ("onset_bounds", "duration_bounds", "tm_scale_bounds", "omega_scale_bounds"):
        lo, hi = cfg["optimiser"][b]
        if not lo < hi:
            raise ConfigError(f"config key 'optimiser.{b}': need lower < upper (got {[lo, hi]!r})")
    return cfg


def merge(cfg: dict, updates: dict[str, dict[str, Any]]) -> dict:
    out = copy.deepcopy(cfg)
    for sec, kv in updates.items():
        if sec not in SCHEMA:
            raise ConfigError(f"config section '{sec}': unknown (known: {', '.join(sorted(SCHEMA))})")
        for k, v in kv.items():
            if k not in SCHEMA[sec]:
                raise ConfigError(f"config key '{sec}.{k}': unknown key (got {v!r})")
            out[sec][k] = _coerce(f"{sec}.{k}", v, SCHEMA[sec][k][0])
    return _check(out)


def parse_set(items: list[str]) -> dict[str, dict[str, Any]]:
    """`--set section.key=value` (value in TOML syntax, bare words taken as strings)."""
    updates: dict[str, dict[str, Any]] = {}
    for item in items:
        if "=" not in item:
            raise ConfigError(f"--set '{item}': expected section.key=value")
        key, raw = item.split("=", 1)
        if "." not in key:
            raise ConfigError(f"--set '{item}': expected section.key=value")
        sec, k = key.strip().rsplit(".", 1)
        try:
            value = tomllib.loads(f"v = {raw}")["v"]
        except tomllib.TOMLDecodeError:
            value = raw
        updates.setdefault(sec, {})[k] = value
    return updates


def load(path: str | Path | None = None, overrides: list[str] | None = None) -> dict:
    """Defaults, then the TOML file, then `--set` overrides; validated. Raises ConfigError."""
    cfg = defaults()
    if path is not None:
        p = Path(path)
        try:
            text = p.read_text()
        except OSError as e:
            raise ConfigError(f"config file '{p}': cannot read ({e.strerror})") from None
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as e:
            raise ConfigError(f"config file '{p}': not valid TOML ({e})") from None
        flat = _flatten(data)
        if "<top>" in flat:
            k = next(iter(flat["<top>"]))
            raise ConfigError(f"config key '{k}': must sit inside a [section] (got {flat['<top>'][k]!r})")
        cfg = merge(cfg, flat)
    if overrides:
        cfg = merge(cfg, parse_set(overrides))
    return _check(cfg)


def to_toml(cfg: dict) -> str:
    """Write a config back as TOML (saved beside every result so a run can be repeated)."""

    def fmt(v: Any) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        if isinstance(v, list):
            return "[" + ", ".join(fmt(x) for x in v) + "]"
        return repr(v)

    lines = []
    for sec in SCHEMA:
        lines.append(f"[{sec}]")
        for k, (_, unit, _) in SCHEMA[sec].items():
            lines.append(f"{k} = {fmt(cfg[sec][k])}  # {unit}")
        lines.append("")
    return "\n".join(lines)


def segments(cfg: dict) -> dict[str, dict[str, Any]]:
    """Table 2 parameters by segment name."""
    return {name: cfg[f"segments.{name}"] for name in SEGMENTS}


def muscles(cfg: dict) -> dict[str, dict[str, Any]]:
    """Table 1 parameters by generator name."""
    return {name: cfg[f"muscles.{name}"] for name in JOINTS}
