"""Configuration: one TOML file holds every physical and numerical parameter, with units.

`load` returns a `Config` (schema.py: frozen, typed sections, one per TOML table, each field with
its default, unit and allowed values). A config file may set any subset of them; unknown keys,
wrong types and values the schema does not allow are rejected with one line naming the key, the
value and what is allowed (`ConfigError`). Each function of the package receives the section it
uses (`cfg.penalty`, `cfg.geometry`, ...). This module reads, checks, merges, compares and writes
configs; the sections are schema.py's, handed on from here.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from pathlib import Path
from typing import Any

from .names import JOINTS
from .schema import (  # noqa: F401  the sections, handed on: config.Optimiser, config.Config, ...
    AERO,
    BEARMAN_HARVEY,
    PAPER_TABLE_1,
    PAPER_TABLE_2,
    SMITS_SMITH,
    Ball,
    Camera,
    Config,
    ConfigError,
    GeometryChoices,
    Golfer,
    Initial,
    Muscle,
    Muscles,
    OneLineError,
    Optimiser,
    Passive,
    Penalty,
    Rule,
    Segment,
    Segments,
    Shaft,
    Sim,
    Sweep,
    TimingSection,
)


def _is_section(v: Any) -> bool:
    return dataclasses.is_dataclass(v) and not isinstance(v, type)


def sections(cfg: Config, prefix: str = "") -> dict[str, Any]:
    """Every section with keys of its own, by dotted TOML name ("sim", "segments.torso", ...)."""
    out: dict[str, Any] = {}
    for f in dataclasses.fields(cfg):
        v = getattr(cfg, f.name)
        if _is_section(v):
            name = f"{prefix}{f.name}"
            if any(not _is_section(getattr(v, g.name)) for g in dataclasses.fields(v)):
                out[name] = v
            out.update(sections(v, name + "."))
    return out


def keys(section: Any) -> dict[str, dataclasses.Field]:
    """A section's own keys (not its subsections)."""
    return {f.name: f for f in dataclasses.fields(section) if not _is_section(getattr(section, f.name))}


def _replace_at(obj: Any, path: list[str], new: Any) -> Any:
    if not path:
        return new
    child = getattr(obj, path[0])
    return dataclasses.replace(obj, **{path[0]: _replace_at(child, path[1:], new)})


def _coerce(key: str, value: Any, default: Any, of: type | None = None) -> Any:
    def bad(why: str) -> ConfigError:
        return ConfigError(f"config key '{key}': {why} (got {value!r})")

    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise bad("expected true/false")
        return value
    if isinstance(default, int):
        if isinstance(value, float) and value.is_integer():
            return int(value)
        if isinstance(value, bool) or not isinstance(value, int):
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
    if isinstance(default, tuple):
        if not isinstance(value, (list, tuple)):
            raise bad(f"expected a list of {len(default)}")
        if of is str or (default and isinstance(default[0], str)):
            if not all(isinstance(x, str) for x in value):
                raise bad("expected a list of strings")
            return tuple(value)
        if default and len(value) != len(default):  # an empty default: a list of any length
            raise bad(f"expected a list of {len(default)} numbers")
        return tuple(_coerce(key, x, 0.0) for x in value)
    raise bad("unsupported type")


def allowed(f: dataclasses.Field) -> str:
    """What a field allows, in words: its rule's range or choices, with its unit."""
    rule, unit = f.metadata["check"], f.metadata["unit"]
    return rule.allows if rule.choices or unit in ("-", "") else f"{rule.allows} (unit: {unit})"


def _check(cfg: Config) -> Config:
    for name, sec in sections(cfg).items():
        for k, f in keys(sec).items():
            v, check = getattr(sec, k), f.metadata["check"]
            if check is not None and not check(v):
                raise ConfigError(f"config key '{name}.{k}': {v!r} is not allowed: {allowed(f)}")
    t, sim = cfg.timing, cfg.sim
    for joint, on in zip(JOINTS, t.onset):
        if on >= sim.horizon:
            raise ConfigError(
                f"config key 'timing.onset': {joint} onset {on} s is past the horizon (sim.horizon) {sim.horizon} s"
            )
    if sim.dt >= sim.horizon:
        raise ConfigError(f"config key 'sim.dt': must be below the horizon (got {sim.dt!r})")
    pas = cfg.passive
    if pas.wrist_max_deg <= pas.wrist_min_deg:
        raise ConfigError(
            f"config key 'passive.wrist_max_deg': the ulnar stop must lie above the radial one, "
            f"passive.wrist_min_deg {pas.wrist_min_deg} (got {pas.wrist_max_deg!r})"
        )
    opt = cfg.optimiser
    for key, pop in (("optimiser.population", opt.population), ("sweep.population", cfg.sweep.population)):
        if opt.strategy == "restarts" and (pop % opt.restart_instances or pop // opt.restart_instances < 4):
            raise ConfigError(
                f"config key 'optimiser.restart_instances': must divide {key} {pop} into groups of "
                f"at least 4 members (got {opt.restart_instances!r})"
            )
    for k in ("elite", "tournament"):
        if getattr(opt, k) >= opt.population:
            raise ConfigError(
                f"config key 'optimiser.{k}': must be below optimiser.population {opt.population} "
                f"(got {getattr(opt, k)!r})"
            )
        if getattr(opt, k) >= cfg.sweep.population:
            raise ConfigError(
                f"config key 'sweep.population': must be above optimiser.{k} {getattr(opt, k)} "
                f"(got {cfg.sweep.population!r})"
            )
    for b in ("onset_bounds", "duration_bounds", "tm_scale_bounds", "omega_scale_bounds"):
        lo, hi = getattr(cfg.optimiser, b)
        if not lo < hi:
            raise ConfigError(f"config key 'optimiser.{b}': need lower < upper (got {[lo, hi]!r})")
    return cfg


def merge(cfg: Config, updates: dict[str, dict[str, Any]]) -> Config:
    """A new config with `{"section": {key: value}}` applied and checked (the original is untouched)."""
    known = sections(cfg)
    for sec, kv in updates.items():
        if sec not in known:
            raise ConfigError(f"config section '{sec}': unknown (known: {', '.join(sorted(known))})")
        section, own = known[sec], keys(known[sec])
        for k, v in kv.items():
            if k not in own:
                raise ConfigError(f"config key '{sec}.{k}': unknown key (got {v!r})")
            section = dataclasses.replace(
                section, **{k: _coerce(f"{sec}.{k}", v, getattr(section, k), own[k].metadata.get("of"))}
            )
        cfg = _replace_at(cfg, sec.split("."), section)
        known = sections(cfg)
    return _check(cfg)


def _flatten(d: dict, prefix: str = "") -> dict[str, dict[str, Any]]:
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


def parse_set(items: list[str]) -> dict[str, dict[str, Any]]:
    """`--set section.key=value` (value in TOML syntax, bare words taken as strings)."""
    updates: dict[str, dict[str, Any]] = {}
    for item in items:
        key, eq, raw = item.partition("=")
        if not eq or "." not in key:
            raise ConfigError(f"--set '{item}': expected section.key=value")
        sec, k = key.strip().rsplit(".", 1)
        try:
            value = tomllib.loads(f"v = {raw}")["v"]
        except tomllib.TOMLDecodeError:
            value = raw
        updates.setdefault(sec, {})[k] = value
    return updates


def loads(text: str, source: str = "<string>", base: Path | None = None) -> Config:
    """A config from TOML text (`source` names it in errors; `base` is the folder relative paths
    in it are taken from)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise ConfigError(f"config file '{source}': not valid TOML ({e})") from None
    flat = _flatten(data)
    if "<top>" in flat:
        k = next(iter(flat["<top>"]))
        raise ConfigError(f"config key '{k}': must sit inside a [section] (got {flat['<top>'][k]!r})")
    csv = flat.get("golfer", {}).get("csv")
    if base is not None and isinstance(csv, str) and csv and not Path(csv).is_absolute():
        flat["golfer"]["csv"] = str((base / csv).resolve())
    return merge(Config(), flat)


def load(path: str | Path | None = None, overrides: list[str] | None = None) -> Config:
    """Defaults, then the TOML file, then `--set` overrides; validated. Raises ConfigError."""
    cfg = Config()
    if path is not None:
        p = Path(path)
        try:
            text = p.read_text()
        except OSError as e:
            raise ConfigError(f"config file '{p}': cannot read ({e.strerror})") from None
        cfg = loads(text, str(p), p.parent)
    if overrides:
        upd = parse_set(overrides)
        csv = upd.get("golfer", {}).get("csv")
        if isinstance(csv, str) and csv and not Path(csv).is_absolute():
            upd["golfer"]["csv"] = str(Path(csv).resolve())  # typed relative to where the command runs
        cfg = merge(cfg, upd)
    return _check(cfg)


def diff(first: Config, second: Config) -> list[str]:
    """The dotted keys whose values differ between two configs."""
    sa, sb = sections(first), sections(second)
    return [
        f"{name}.{k}"
        for name, sec in sa.items()
        for k in keys(sec)
        if getattr(sec, k) != getattr(sb[name], k)
    ]


def to_toml(cfg: Config) -> str:
    """Write a config back as TOML (saved beside every result so a run can be repeated)."""

    def fmt(v: Any) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
        if isinstance(v, tuple):
            return "[" + ", ".join(fmt(x) for x in v) + "]"
        return repr(v)

    lines = []
    for name, sec in sections(cfg).items():
        lines.append(f"[{name}]")
        for k, f in keys(sec).items():
            source = f.metadata.get("source")
            note = f"{f.metadata['unit']}; source: {source}" if source else f.metadata["unit"]
            note += "; the default: the config of record's" if f.metadata.get("record") else ""
            lines.append(f"{k} = {fmt(getattr(sec, k))}  # {note}")
        lines.append("")
    return "\n".join(lines)
