"""Run directories: what a command may write where, and the record that makes a run repeatable.

A run directory (`--out`) belongs to one run. A new run refuses a directory that already holds
files unless `--resume` (continue its checkpoint) or `--force` (start afresh: the old directory is
moved to `OUT.1`, `OUT.2`, ..., never deleted); `--continue` resumes when the checkpoint belongs to
the config and otherwise starts afresh the same way (what `make run` uses, so it can be run again
after a config change). A run holds an exclusive lock on its directory while it works, so two runs
never interleave their files. Every run
directory gets `config.toml` (the whole config, rerunnable with `--config`) and `provenance.json`
(package versions, git commit, command line, date, platform, the CPU, the golfer file's hash), one
entry per invocation, so a resumed run keeps the record of each part.
"""

from __future__ import annotations

import datetime
import fcntl
import hashlib
import json
import os
import platform
import subprocess
import sys
from collections.abc import Callable
from dataclasses import dataclass
from importlib import metadata
from pathlib import Path

from . import config

LOCK = ".lock"
CONFIG = "config.toml"
PROVENANCE = "provenance.json"
BEST = "best.json"  # an optimisation's result (optimise, validate)
SUMMARY = "summary.json"  # one swing's report (simulate)
SWEEP = "sweep.csv"  # a sweep's table
HISTORY = "history.csv"
CHECKPOINT = "checkpoint.npz"  # a run's checkpoint (search/checkpoints.py writes it)
TRAJECTORY = "trajectory"  # .npz, .csv and .mot: the swing's samples
MODEL = "model.xml"
PAGE = "index.html"
FINISHED = (BEST, SUMMARY, SWEEP)  # the file a run writes last, by kind
# the layout of best.json, summary.json and a sweep's points and rows: bumped when a field changes
# meaning or goes; a file without it is the layout before the version (read as 1)
SCHEMA_VERSION = 1


def _file(name: str) -> property:
    """A run directory's file `name`, as a property of RunDir."""
    return property(lambda self: self.root / name, doc=f"`{name}` in the run directory")


@dataclass(frozen=True)
class RunDir:
    """The directory `root` of one optimise, validate or simulate run: where each of its files
    lives, by what it holds (a sweep's layout is sweeps/sweepdir.SweepDir's)."""

    root: Path

    config = _file(CONFIG)
    provenance = _file(PROVENANCE)
    best = _file(BEST)
    summary = _file(SUMMARY)
    sweep = _file(SWEEP)
    history = _file(HISTORY)
    checkpoint = _file(CHECKPOINT)
    model = _file(MODEL)
    page = _file(PAGE)

    def trajectory(self, ext: str = "npz", prefix: str = "") -> Path:
        return self.root / f"{prefix}{TRAJECTORY}.{ext}"

    def result(self) -> tuple[str, Path] | None:
        """The kind ("optimise" or "simulate") and file of a finished run's result, or None."""
        for kind, path in (("optimise", self.best), ("simulate", self.summary)):
            if path.is_file():
                return kind, path
        return None


def read_result(path: Path) -> dict:
    """A best.json or summary.json, refused in one line where a newer package wrote it in a layout
    this one does not know (its `schema_version`); a file from before the version reads as is."""
    try:
        res = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        raise RunDirError(f"'{path}': unreadable ({e})") from None
    check_version(res.get("schema_version", 1) if isinstance(res, dict) else None, path)
    return res


def check_version(version, path: Path) -> None:
    """A result file's layout `version` (best.json, summary.json, a sweep's point or row) is one
    this package reads; else RunDirError in one line."""
    if not isinstance(version, int) or isinstance(version, bool) or version > SCHEMA_VERSION:
        raise RunDirError(
            f"'{path}': schema_version {version!r}, written by a newer swing-mjx (this one reads up to "
            f"{SCHEMA_VERSION}): update the package to read it"
        )


PACKAGES = ("swing-mjx", "jax", "jaxlib", "mujoco", "mujoco-mjx", "numpy", "scipy", "optax", "matplotlib")


class RunDirError(config.OneLineError):
    """A run directory that cannot be used as asked; the message is one line."""


def _existing(out: Path) -> list[str]:
    return sorted(p.name for p in out.iterdir() if p.name != LOCK)


def check_target(out: Path) -> None:
    """`out` can be a directory: not a file, not inside a file."""
    if out.exists() and not out.is_dir():
        raise RunDirError(f"--out '{out}': exists and is not a directory")
    for parent in out.parents:
        if parent.exists():
            if not parent.is_dir():
                raise RunDirError(f"--out '{out}': '{parent}' is a file, not a directory")
            break


def _lock(out: Path):
    try:
        out.mkdir(parents=True, exist_ok=True)
        lock = open(out / LOCK, "a")
    except OSError as e:
        raise RunDirError(f"--out '{out}': cannot write there ({e.strerror})") from None
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        lock.close()
        raise RunDirError(f"--out '{out}': another run is using it (locked)") from None
    return lock


def set_aside(out: Path) -> Path:
    """Move a previous run directory to the first free `OUT.1`, `OUT.2`, ... (nothing is deleted)."""
    lock = _lock(out)  # not while another run works in it
    n = 1
    while out.with_name(f"{out.name}.{n}").exists():
        n += 1
    kept = out.with_name(f"{out.name}.{n}")
    try:
        out.rename(kept)
    except OSError as e:
        raise RunDirError(f"--out '{out}': cannot move it aside to '{kept}' ({e.strerror})") from None
    finally:
        lock.close()
    return kept


STARTED = {CONFIG, PROVENANCE}  # what a run writes before its first checkpoint


def _stopped_before_a_checkpoint(out: Path, files: list[str], config_text: str | None) -> bool:
    """`out` holds only the start of this same run: stopped (killed) before its first checkpoint."""
    if config_text is None or not set(files) <= STARTED or CONFIG not in files:
        return False
    return (out / CONFIG).read_text() == config_text


def claim(
    out: Path,
    resume: bool = False,
    force: bool = False,
    checkpoint: str | None = None,
    config_text: str | None = None,
):
    """Create (or reopen) `out` for one run and lock it; returns the open lock file, to be kept
    for the run's lifetime. `force`: a previous run there is moved aside (`set_aside`). `resume`
    of a run of the same config (`config_text`, its config.toml) stopped before its first
    checkpoint starts it again from the beginning. Raises RunDirError for a file in the way, an
    unwritable place, a non-empty directory without --resume/--force, --resume without a
    checkpoint, another run."""
    check_target(out)
    if resume and force:
        raise RunDirError("--resume and --force: choose one")
    if out.is_dir():
        files = _existing(out)
        if resume and checkpoint is not None and checkpoint not in files:
            if not _stopped_before_a_checkpoint(out, files, config_text):
                raise RunDirError(f"--resume: no {checkpoint} in '{out}' to resume from")
            print(
                f"swing-mjx: '{out}' stopped before its first checkpoint: starting it again at generation 0",
                file=sys.stderr,
            )
        if files and not (resume or force):
            shown = ", ".join(files[:4]) + (", ..." if len(files) > 4 else "")
            raise RunDirError(
                f"--out '{out}': not empty ({shown}); --resume to continue it, --force to start "
                "afresh (the old one is kept as OUT.1)"
            )
        if files and force:
            kept = set_aside(out)
            print(f"swing-mjx: the previous run in '{out}' is kept as '{kept}'", file=sys.stderr)
    elif resume:
        raise RunDirError(f"--resume: '{out}' does not exist")
    return _lock(out)


def _git_commit() -> str | None:
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True, text=True, timeout=10
        )
        if rev.returncode != 0:
            return None
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
        )
        return rev.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")
    except (OSError, subprocess.SubprocessError):
        return None


def sha256(path: str | Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


VECTOR_FLAGS = ("avx512f", "avx2", "avx", "sse4_2")  # the widest first


def cpu(cpuinfo: str | Path = "/proc/cpuinfo") -> dict:
    """The processor a run ran on: its model name and the widest vector instruction set it has
    (XLA's CPU code is built for it, so a search's float32 digits, and which basin a long search
    ends in, can differ from one processor to another). `None` for each where the file is absent
    (not Linux)."""
    try:
        text = Path(cpuinfo).read_text()
    except OSError:
        return {"model": None, "vector": None}
    fields = dict(
        (key.strip(), value.strip())
        for key, _, value in (line.partition(":") for line in text.splitlines())
        if key.strip() in ("model name", "flags")
    )
    flags = set(fields.get("flags", "").split())
    widest = next((flag for flag in VECTOR_FLAGS if flag in flags), None)
    return {"model": fields.get("model name"), "vector": widest}


def provenance(cfg: config.Config, argv: list[str] | None = None) -> dict:
    """What ran, where and on what: enough to repeat it or to tell two results apart."""
    versions = {}
    for pkg in PACKAGES:
        try:
            versions[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            versions[pkg] = None
    import jax

    rec = {
        "date": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "command": list(sys.argv if argv is None else argv),
        "cwd": os.getcwd(),
        "git_commit": _git_commit(),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "machine": platform.machine(),
        "cpu": cpu(),
        "jax_backend": jax.default_backend(),
        "jax_devices": len(jax.devices()),
        "packages": versions,
    }
    if cfg.golfer.csv:
        rec["golfer_file"] = {"path": cfg.golfer.csv, "sha256": sha256(cfg.golfer.csv)}
    return rec


def record(out: Path, cfg: config.Config, argv: list[str] | None = None) -> None:
    """Append this invocation to `out/provenance.json`."""
    path = out / PROVENANCE
    runs = []
    if path.exists():
        try:
            runs = json.loads(path.read_text())["runs"]
        except (ValueError, KeyError, TypeError):
            runs = []
    runs.append(provenance(cfg, argv))
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps({"runs": runs}, indent=2))
    os.replace(tmp, path)


def again(command: list[str], flag: str = "--resume") -> str:
    """A command line run again with `flag` (`--resume` to continue it, `--force` to start it
    afresh) in place of `--force`/`--continue`; a `--resume` it has stays where it is."""
    words = [str(w) for w in command if w not in ("--force", "--continue")]
    return " ".join(words + ([] if flag in words else [flag]))


def resume_command(out: Path) -> str:
    """The command that continues the run in `out`: its last recorded command line (from
    `provenance.json`) with `--resume`, else `optimise` of its saved config."""
    try:
        command = [str(w) for w in json.loads((out / PROVENANCE).read_text())["runs"][-1]["command"]]
        command[0] = "swing-mjx"
        command = [w for w in command if w != "--resume"]  # --resume goes last
    except (OSError, ValueError, KeyError, IndexError, TypeError):
        command = ["swing-mjx", "optimise", str(out / CONFIG), "--out", str(out)]
    return again(command)


def unfinished(out: Path) -> str | None:
    """Why `out` is not a finished run that `report`, `plot`, `page` or `animate` can read, in one
    line with the command that continues it; None for a finished run (or no run directory at all,
    which the reader itself names)."""
    if not (out / CONFIG).is_file() or any((out / f).is_file() for f in FINISHED):
        return None
    if (out / CHECKPOINT).is_file():
        return f"'{out}': not a finished run (a checkpoint, no best.json): continue it with `{resume_command(out)}`"
    return None


class WriteError(Exception):
    """A run's file that could not be written (a full disk, a lost mount): one line; the file as it
    was before the write is intact."""


EXIT_WRITE_FAILED = 74  # sysexits' EX_IOERR: the run stopped because a file could not be written


def write_atomic(path: Path, write: Callable[[Path], None]) -> None:
    """`write(tmp)` then `tmp` renamed onto `path`, so `path` is the old file or the new one, never
    half of one. A failed write leaves `path` as it was and raises WriteError."""
    tmp = path.with_name(path.name + ".tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise WriteError(f"cannot write '{path}' ({e.strerror or e})") from None
