"""Command line: `swing-mjx simulate|optimise|validate|sweep|bench CONFIG ...` (also `python -m swing_mjx`).

Bad input (a config key, a value, a golfer file) ends with one line on stderr naming what and
where, exit code 2, and nothing written.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path


def _host_devices() -> None:
    """One XLA host device per core, so a population can be sharded over all of them (before jax)."""
    flags = os.environ.get("XLA_FLAGS", "")
    if "xla_force_host_platform_device_count" not in flags:
        n = os.cpu_count() or 1
        os.environ["XLA_FLAGS"] = f"{flags} --xla_force_host_platform_device_count={n}".strip()


def _quiet_imports() -> None:
    """Import MuJoCo MJX with its optional-backend notices ("Failed to import warp") sent to stderr,
    so that stdout carries only what the command prints (one JSON object with --json)."""
    import contextlib

    with contextlib.redirect_stdout(sys.stderr):
        import mujoco.mjx  # noqa: F401


def _log(s: str) -> None:
    print(s, file=sys.stderr, flush=True)


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="swing-mjx", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)

    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument("config", help="TOML config file")
        p.add_argument(
            "--set",
            action="append",
            default=[],
            metavar="KEY=VALUE",
            help="override a config value, e.g. --set sim.dt=0.0002 (repeatable)",
        )
        p.add_argument("--out", type=Path, help="directory for results")

    p = sub.add_parser("simulate", help="simulate one swing with the config's timings")
    common(p)
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    for name in ("optimise", "validate"):
        p = sub.add_parser(
            name, help=f"{'maximise clubhead speed' if name == 'optimise' else 'fit a golfer'} with the GA"
        )
        common(p)
        p.add_argument("--resume", action="store_true", help="continue from the checkpoint in --out")
        p.add_argument("--json", action="store_true", help="print the best swing's report as JSON")
    p = sub.add_parser("sweep", help="shaft flex sweep: re-optimise per flex, and one fixed swing per flex")
    common(p)
    p.add_argument("--quick", action="store_true", help="few generations, small population")
    p = sub.add_parser("bench", help="MJX batched evaluation against MuJoCo's C engine")
    p.add_argument("config", nargs="?", default=None, help="TOML config (default: built-in defaults)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--quick", action="store_true", help="a subset, under 3 minutes")
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    return ap


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    _host_devices()
    _quiet_imports()
    from . import config, geometry, kinematics, objectives

    try:
        cfg = config.load(args.config, args.set)
        geometry.derive(cfg.geometry, cfg.segments, cfg.initial.q_deg)
        if args.cmd == "validate":
            cfg = config.merge(cfg, {"optimiser": {"objective": "validate"}})
        obj = objectives.get(cfg.optimiser.objective)
        if args.cmd in ("optimise", "validate") and obj.uses_golfer:
            kinematics.from_config(cfg.golfer)
        out = getattr(args, "out", None)
        if out is not None and out.exists() and not out.is_dir():
            raise config.ConfigError(f"--out '{out}': exists and is not a directory")
    except (config.ConfigError, geometry.GeometryError, kinematics.KinematicsError) as e:
        print(f"swing-mjx: error: {e}", file=sys.stderr)
        return 2
    from . import commands

    if args.cmd == "simulate":
        return commands.simulate_one(cfg, args.out, args.json)
    if args.cmd in ("optimise", "validate"):
        return commands.optimise(cfg, args.out, args.resume, args.json)
    if args.cmd == "sweep":
        return commands.sweep(cfg, args.out, args.quick)
    if args.cmd == "bench":
        from . import bench

        res = bench.run_bench(cfg, quick=args.quick, log=_log, path=args.config, overrides=args.set)
        if args.json:
            print(json.dumps(res))
        else:
            print(bench.format_table(res))
        return 0
    return 2


if __name__ == "__main__":
    sys.exit(main())
