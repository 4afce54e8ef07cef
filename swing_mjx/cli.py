"""Command line: `swing-mjx simulate|optimise|validate|sweep|bench|export-model CONFIG ...`,
`swing-mjx plot|report|page RUN_DIR`, `swing-mjx config --list` (also `python -m swing_mjx`).

Bad input (a config key, a value, a golfer file, a run directory in use or not writable, a
checkpoint that does not belong to the run, a population too large for the memory) ends with one
line on stderr naming what and where, exit code 2, and nothing written. With `--json`, stdout
carries one strict JSON object and nothing else; progress goes to stderr.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from . import runtime

DESCRIPTION = (
    "The golf downswing of MacKenzie & Sprigings (2009) as a batched MuJoCo MJX optimiser: simulate "
    "a swing, optimise its torque timing, fit a golfer, sweep any config key, and read finished runs. "
    "Each command's --help gives its options; docs/guide.md has them by example."
)


_log = runtime.say


def _version() -> str:
    from importlib import metadata

    try:
        return metadata.version("swing-mjx")
    except metadata.PackageNotFoundError:
        return "unknown"


def _set_flag(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a config value (TOML), e.g. --set sim.dt=0.0002 (repeatable)",
    )


def _common(p: argparse.ArgumentParser, out: bool = True) -> None:
    p.add_argument("config", help="TOML config file")
    _set_flag(p)
    if out:
        p.add_argument("--out", type=Path, help="directory for results (must be new or empty)")
        p.add_argument(
            "--force", action="store_true", help="start afresh; a previous run in --out is kept as OUT.1"
        )


def _search_flags(p: argparse.ArgumentParser) -> None:
    """`optimise` and `validate`: the config, the run directory and how to continue it."""
    _common(p)
    p.add_argument(
        "--resume",
        action="store_true",
        help="continue the checkpoint in --out (also to more generations: --set optimiser.generations=N)",
    )
    p.add_argument(
        "--continue",
        dest="cont",
        action="store_true",
        help="--resume if the checkpoint in --out belongs to this config, else --force",
    )
    p.add_argument("--json", action="store_true", help="print the best swing's report as JSON")
    _cluster_flags(p)


def _simulate_flags(p: argparse.ArgumentParser) -> None:
    _common(p)
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")


def _sweep_flags(p: argparse.ArgumentParser) -> None:
    _common(p)
    p.add_argument("--quick", action="store_true", help="few generations, small population")
    p.add_argument(
        "--resume", action="store_true", help="keep the finished points in --out, continue the rest"
    )
    p.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="KEY=V1,V2,...",
        help="a grid axis (repeatable; replaces the config's axis of the same key)",
    )
    _cluster_flags(p)


def _bench_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "config", nargs="?", default=None, help="TOML config (default: the defaults, configs/paper.toml's)"
    )
    _set_flag(p)
    p.add_argument(
        "--quick",
        action="store_true",
        help="populations 64 and 1024 only (one MJX compile each), no horizon scaling",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    p.add_argument("--pops", type=_pop_list, help="populations to time, e.g. 1024,4096,65536")
    p.add_argument("--native-max", type=int, metavar="P", help="time the C engine only up to P members")
    p.add_argument(
        "--solve",
        action="store_true",
        help="the time to the answer: this pipeline against the paper's GA on the C engine (solve_bench.py)",
    )
    p.add_argument(
        "--seeds",
        type=seed_list,
        metavar="S",
        help="with --solve: both pipelines from each seed, e.g. 0-4 or 0,2,5: seeds answered and the ratio of medians",
    )


def _export_flags(p: argparse.ArgumentParser) -> None:
    _common(p, out=False)
    p.add_argument("--out", type=Path, required=True, help="the .xml file to write (must not exist)")
    p.add_argument("--force", action="store_true", help="replace an existing file")


def _run_dir_flag(p: argparse.ArgumentParser) -> None:
    p.add_argument("run_dir", type=Path, help="a finished run directory (with best.json or summary.json)")


def _report_flags(p: argparse.ArgumentParser) -> None:
    _run_dir_flag(p)
    p.add_argument("--json", action="store_true", help="print it as one JSON object")


def _animate_flags(p: argparse.ArgumentParser) -> None:
    _run_dir_flag(p)
    p.add_argument("--out", type=Path, help="the GIF to write (default RUN_DIR/swing.gif)")
    p.add_argument("--every", type=float, default=0.005, help="seconds between frames (default 0.005)")
    p.add_argument("--exaggerate", type=float, default=1.0, help="scale the shaft's deflection (0: rigid)")
    p.add_argument("--force", action="store_true", help="replace an existing GIF")


def _compare_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument("runs", type=Path, nargs="+", metavar="RUN_DIR", help="finished run directories")
    p.add_argument("--out", type=Path, required=True, help="a new directory for compare.png/.csv/.md")


def _config_flags(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "config", nargs="?", default=None, help="TOML config (default: the defaults, configs/paper.toml's)"
    )
    _set_flag(p)
    p.add_argument("--list", action="store_true", help="list the keys (the default action)")


def _commands():
    """What the commands do (commands.py), imported once the devices are set up (JAX reads its
    flags when it loads)."""
    from . import commands

    return commands


@dataclass(frozen=True)
class Command:
    """One subcommand: its flags, what it reads and what runs it.

    `reads`: "config" (a config, checked, its run directory claimed, then `run`), "model" (the same,
    `run` before the processes agree: it writes no run directory), "runs" (finished run
    directories), or "keys" (the config's keys alone, no engine). `run(args, cfg, argv)` returns
    the exit code."""

    name: str
    help: str
    flags: Callable[[argparse.ArgumentParser], None]
    reads: str
    run: Callable[[argparse.Namespace, Any, list[str]], int]


COMMANDS = (
    Command(
        "simulate",
        "simulate one swing with the config's timings",
        _simulate_flags,
        "config",
        lambda a, cfg, argv: _commands().simulate_one(cfg, a.out, a.json, argv),
    ),
    Command(
        "optimise",
        "maximise clubhead speed (or carry) with the config's search (optimiser.strategy)",
        _search_flags,
        "config",
        lambda a, cfg, argv: _commands().optimise(cfg, a.out, a.resume, a.json, argv),
    ),
    Command(
        "validate",
        "fit a golfer's measured angles with the config's search (optimiser.strategy)",
        _search_flags,
        "config",
        lambda a, cfg, argv: _commands().optimise(cfg, a.out, a.resume, a.json, argv),
    ),
    Command(
        "sweep",
        "any config keys as a grid or points, each point re-optimised (sweeps/)",
        _sweep_flags,
        "config",
        lambda a, cfg, argv: _commands().sweep(cfg, a.out, a.quick, argv, a.grid, a.resume),
    ),
    Command(
        "bench",
        "MJX batched evaluation against MuJoCo's C engine",
        _bench_flags,
        "config",
        lambda a, cfg, argv: _commands().bench(
            cfg, a.config, a.set, a.quick, a.json, a.pops, a.native_max, a.solve, a.seeds
        ),
    ),
    Command(
        "export-model",
        "write the config's model as a standalone MJCF file",
        _export_flags,
        "model",
        lambda a, cfg, argv: _commands().export_model(cfg, a.out, a.force),
    ),
    Command(
        "plot",
        "redraw the figures of a finished run directory",
        _run_dir_flag,
        "runs",
        lambda a, cfg, argv: _commands().finished_run("plot", a.run_dir, False),
    ),
    Command(
        "page",
        "(re)write a finished run's index.html: report, checks, figures, config",
        _run_dir_flag,
        "runs",
        lambda a, cfg, argv: _commands().finished_run("page", a.run_dir, False),
    ),
    Command(
        "animate",
        "a GIF of a finished run's swing, down the line and face on",
        _animate_flags,
        "runs",
        lambda a, cfg, argv: _commands().animate_run(a.run_dir, a.out, a.every, a.exaggerate, a.force),
    ),
    Command(
        "compare",
        "finished runs side by side: one figure and a table with the checks",
        _compare_flags,
        "runs",
        lambda a, cfg, argv: _commands().compare_runs(a.runs, a.out),
    ),
    Command(
        "report",
        "print the report of a finished run directory",
        _report_flags,
        "runs",
        lambda a, cfg, argv: _commands().finished_run("report", a.run_dir, a.json),
    ),
    Command(
        "config",
        "every config key with its value (default, or CONFIG's) and unit",
        _config_flags,
        "keys",
        lambda a, cfg, argv: _print_keys(cfg),
    ),
)
BY_NAME = {c.name: c for c in COMMANDS}


def _print_keys(cfg) -> int:
    """`config`: every key, its value, unit and source; no engine needed."""
    from . import config

    print(config.to_toml(cfg))
    return 0


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="swing-mjx", description=DESCRIPTION)
    ap.add_argument("--version", action="version", version=f"swing-mjx {_version()}")
    sub = ap.add_subparsers(dest="cmd", required=True)
    for command in COMMANDS:
        command.flags(sub.add_parser(command.name, help=command.help))
    return ap


def _int_list(text: str, like: str, least: int, ranges: bool = False) -> list[int]:
    """Integers as `1,2,5` (with `ranges`, also `0-4`), each at least `least`; else an argparse error
    saying what was expected (`like`)."""
    try:
        if ranges and "-" in text.strip("-"):
            first, last = (int(x) for x in text.split("-", 1))
            values = list(range(first, last + 1))
        else:
            values = [int(x) for x in text.split(",")]
    except ValueError:
        values = []
    if not values:
        raise argparse.ArgumentTypeError(f"expected {like} (got {text!r})")
    if min(values) < least:
        raise argparse.ArgumentTypeError(f"expected {like}, each at least {least} (got {text!r})")
    return values


def seed_list(text: str) -> list[int]:
    """Seeds as `0-4` or `0,2,5` (an argparse type: a bad list is one clear line)."""
    return _int_list(text, "seeds like 0-4 or 0,2,5", 0, ranges=True)


def _pop_list(text: str) -> list[int]:
    return _int_list(text, "populations like 1024,4096", 4)


def _cluster_flags(p: argparse.ArgumentParser) -> None:
    g = p.add_argument_group("several processes or hosts (one population over all their devices)")
    g.add_argument(
        "--coordinator", metavar="HOST:PORT", help="process 0's address, the same in every process"
    )
    g.add_argument("--num-processes", type=int, metavar="N", help="how many processes take part")
    g.add_argument("--process-id", type=int, metavar="I", help="this process, 0..N-1 (0 writes the results)")
    g.add_argument(
        "--distributed",
        action="store_true",
        help="take the settings from the cluster's environment (SLURM, Open MPI, JAX_COORDINATOR_ADDRESS)",
    )
    g.add_argument(
        "--init-timeout",
        type=float,
        default=300.0,
        metavar="SECONDS",
        help="how long the processes wait for each other at the start (default 300); then one line, exit 2",
    )


def _join_cluster(args: argparse.Namespace) -> None:
    from . import distributed

    c = distributed.from_args(
        getattr(args, "coordinator", None),
        getattr(args, "num_processes", None),
        getattr(args, "process_id", None),
        getattr(args, "distributed", False),
    )
    if c is not None:
        timeout = getattr(args, "init_timeout", 300.0)
        if not timeout > 0:
            raise distributed.DistributedError(f"--init-timeout: must be positive (got {timeout:g})")
        distributed.initialize(c, timeout, log=_log)


def _check_search(cfg, args: argparse.Namespace) -> None:
    """What a command's search needs, before anything is built: the registries' names, the
    golfer's file, a sweep's grid, memory, a step that does not diverge, and the population's split."""
    import jax

    from . import config, runtime
    from .measures import kinematics, objectives
    from .physics import native
    from .search import engines, kernel

    cmd = args.cmd
    obj = objectives.get(cfg.optimiser.objective)
    kernel.strategy_of(cfg.optimiser)
    engines.get(cfg.optimiser.engine)
    if cmd in ("optimise", "validate") and obj.uses_golfer:
        kinematics.from_config(cfg.golfer)
    if cmd == "sweep":
        from .studies.sweeps import study, sweepdir

        prepared = study.prepare(cfg, args.quick, args.grid)
        study.point_configs(prepared)
        if args.resume and args.out is not None and args.out.is_dir():
            sweepdir.SweepDir(args.out).check_resumable(prepared)
    if cmd in ("optimise", "validate", "sweep"):
        pop = cfg.optimiser.population if cmd != "sweep" else (64 if args.quick else cfg.sweep.population)
        runtime.check_memory(pop)
        native.check_steps(cfg)
        n = len(jax.devices())
        if jax.process_count() > 1 and pop % n:
            raise config.ConfigError(
                f"config key '{'sweep' if cmd == 'sweep' else 'optimiser'}.population': a distributed "
                f"run shards it over its {n} devices, so it must be a multiple of {n} (got {pop})"
            )


def _checked(args: argparse.Namespace, cfg):
    """The command's config (`cfg`, loaded and checked by `_input_error`) made ready for its search,
    and its run directory claimed (locked) where it has one."""
    from . import config, distributed, rundir
    from .search import checkpoints, kernel

    if args.cmd == "validate":
        cfg = config.merge(cfg, {"optimiser": {"objective": "validate"}})
    _check_search(cfg, args)
    out = getattr(args, "out", None)
    if out is None or args.cmd in ("export-model", "bench"):
        return cfg, None
    rundir.check_target(out)
    ckpt = out / checkpoints.CHECKPOINT
    if getattr(args, "cont", False):  # _resumable verifies the checkpoint
        args.resume = _resumable(ckpt, cfg)
        args.force = out.is_dir() and not args.resume
    elif getattr(args, "resume", False) and ckpt.exists():
        checkpoints.load(
            ckpt, cfg, kernel.strategy_of(cfg.optimiser)
        )  # before any compile: one line if it does not belong here
    resume = getattr(args, "resume", False)
    if not distributed.writer():  # only process 0 writes the run directory
        return cfg, None
    need = rundir.CONFIG if args.cmd == "sweep" else checkpoints.CHECKPOINT
    lock = rundir.claim(out, resume, args.force, need if resume else None, config.to_toml(cfg))
    return cfg, lock


def _resumable(ckpt: Path, cfg) -> bool:
    from .search import checkpoints, kernel

    if not ckpt.exists():
        return False
    try:
        checkpoints.load(ckpt, cfg, kernel.strategy_of(cfg.optimiser))
        return True
    except checkpoints.CheckpointError as e:
        _log(f"swing-mjx: not resuming: {e}")
        return False


def _input_error(args: argparse.Namespace) -> tuple[str | None, object]:
    """An error in the arguments or in the config file alone, found before JAX and MuJoCo load: a
    run-directory flag without `--out`, the config's keys and values (and the geometry they give),
    and a finished-run command pointed at a run that has not finished. (The error or None, the
    command's config where it has one: loaded once, here.)"""
    from . import config, rundir
    from .physics import geometry

    if args.cmd in ("simulate", "optimise", "validate", "sweep") and getattr(args, "out", None) is None:
        flags = (("--resume", "resume"), ("--force", "force"), ("--continue", "cont"))
        used = [flag for flag, on in flags if getattr(args, on, False)]
        if used:
            return f"{used[0]} needs --out (the run directory it acts on)", None
    if args.cmd == "bench" and args.seeds and not args.solve:
        return "--seeds needs --solve (the time to the answer from each seed)", None
    if args.cmd in ("plot", "report", "page", "animate"):
        return rundir.unfinished(args.run_dir), None
    if not hasattr(args, "set"):
        return None, None
    ignored = _ignored_keys(args)
    if ignored:
        return ignored, None
    try:
        cfg = config.load(args.config, args.set)
        geometry.derive(cfg.geometry, cfg.segments, cfg.initial.q_deg)
    except (config.ConfigError, geometry.GeometryError) as e:
        return str(e), None
    return None, cfg


# a sweep searches every point with its own budget: these keys of `optimise` are not read by it
SWEEP_BUDGET = {"optimiser.generations": "sweep.generations", "optimiser.population": "sweep.population"}


def _ignored_keys(args: argparse.Namespace) -> str | None:
    """A `--set` of a key the command would not read, as the one line that says which key it reads."""
    if args.cmd != "sweep":
        return None
    for s in args.set:
        key = s.split("=", 1)[0].strip()
        if key in SWEEP_BUDGET:
            return (
                f"--set {key}: a sweep searches each point with its own budget and does not read {key}; "
                f"set {SWEEP_BUDGET[key]} instead"
            )
    return None


def _errors() -> tuple[type[Exception], ...]:
    """The errors that end a command with one line and exit 2 (bad input, not a bug)."""
    from . import config, distributed, rundir
    from .measures import kinematics
    from .physics import geometry
    from .search import checkpoints

    return (
        config.ConfigError,
        geometry.GeometryError,
        kinematics.KinematicsError,
        rundir.RunDirError,
        checkpoints.CheckpointError,
        runtime.ResourceError,
        distributed.DistributedError,
    )


def _bad_input(e) -> int:
    print(f"swing-mjx: error: {e}", file=sys.stderr)
    return 2


def main(argv: list[str] | None = None) -> int:
    """Parse, validate and dispatch: the command's row of `COMMANDS` runs once its input is checked."""
    args = _parser().parse_args(argv)
    problem, loaded = _input_error(args)
    if problem is not None:
        return _bad_input(problem)
    command = BY_NAME[args.cmd]
    argv = ["swing-mjx"] + list(sys.argv[1:] if argv is None else argv)
    if command.reads == "keys":
        return command.run(args, loaded, argv)
    runtime.host_devices()
    runtime.compilation_cache()
    from . import distributed

    errors = _errors()
    try:
        if command.reads == "runs":
            return command.run(args, None, argv)
        _join_cluster(args)
    except errors as e:
        return _bad_input(e)
    error = None
    try:
        cfg, lock = _checked(args, loaded)  # the lock is held until main returns
        if command.reads == "model":
            return command.run(args, cfg, argv)
    except errors as e:
        error = e
    if not distributed.agree(error is None):  # every process stops if one of them cannot go on
        return _bad_input(error if error is not None else "another process stopped on bad input")
    try:
        return command.run(args, cfg, argv)
    except Exception:
        distributed.settle()  # a peer's death ends the process with its one line, not this traceback
        raise


if __name__ == "__main__":
    sys.exit(main())
