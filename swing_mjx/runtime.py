"""The process a command runs in: one XLA host device per core, XLA's compilation cache between
commands, the memory a population needs against what the machine has, and SIGTERM/SIGINT caught
so that a run stops between generations (or at once while it writes its results) with its
checkpoint written, and a line every few seconds while a long compile would print nothing. Light
to import: JAX loads inside the functions that need it, so the command line can call it before the
input is known to be good."""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path


def say(line: str) -> None:
    """A progress or error line to stderr at once (stdout holds the results)."""
    print(line, file=sys.stderr, flush=True)


def host_devices() -> None:
    """One XLA host device per core, so a population can be sharded over all of them (before jax)."""
    flags = os.environ.get("XLA_FLAGS", "")
    if "xla_force_host_platform_device_count" not in flags:
        n = os.cpu_count() or 1
        os.environ["XLA_FLAGS"] = f"{flags} --xla_force_host_platform_device_count={n}".strip()


def compilation_cache() -> str | None:
    """XLA's compiled programs kept between commands, so a second `simulate` or `optimise` of the same
    shapes skips the compile: `$SWING_MJX_CACHE` (a folder; `off` or `0`: none), else
    `$XDG_CACHE_HOME/swing_mjx/jax` (`~/.cache/swing_mjx/jax`). JAX's own
    `JAX_COMPILATION_CACHE_DIR`, where set, wins. The folder it uses, or None."""
    import jax

    choice = os.environ.get("SWING_MJX_CACHE", "")
    if choice.lower() in ("off", "0", "no", "false"):
        return None
    path = os.environ.get("JAX_COMPILATION_CACHE_DIR") or choice
    if not path:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        path = os.path.join(base, "swing_mjx", "jax")
    try:
        os.makedirs(path, exist_ok=True)
    except OSError:
        return None  # an unwritable cache folder costs a compile, never the command
    jax.config.update("jax_compilation_cache_dir", path)
    if "JAX_PERSISTENT_CACHE_MIN_COMPILE_TIME_SECS" not in os.environ:
        jax.config.update("jax_persistent_cache_min_compile_time_secs", 1.0)
    return path


# XLA's buffers for one member's batched evaluation: 11.4 KB (compiled memory analysis of the
# evaluation at P = 64 and 256 on CPU: docs/performance.md), rounded up
BYTES_PER_MEMBER = 12_000


class ResourceError(ValueError):
    """A run this machine cannot hold; the message is one line with the estimate."""


def available_memory() -> int:
    """Bytes the evaluation can use: the accelerators' memory, or the host's available memory."""
    import jax

    dev = jax.local_devices()
    stats = dev[0].memory_stats() if dev[0].platform != "cpu" else None
    if stats and "bytes_limit" in stats:
        return int(stats["bytes_limit"]) * len(dev)
    try:
        with open("/proc/meminfo") as f:
            info = dict(line.split(":", 1) for line in f)
        return int(info["MemAvailable"].split()[0]) * 1024
    except (OSError, KeyError, ValueError):
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")


def check_memory(pop: int, available: int | None = None) -> int:
    """The estimated bytes for a population of `pop`; ResourceError if more than is available."""
    import jax

    need = pop * BYTES_PER_MEMBER // jax.process_count()  # each process holds its shard
    have = available_memory() if available is None else available
    if need > have:
        raise ResourceError(
            f"population {pop}: needs about {need / 2**30:.1f} GiB ({BYTES_PER_MEMBER // 1000} KB a member), "
            f"{have / 2**30:.1f} GiB available"
        )
    return need


EXIT_INTERRUPTED = 75  # a run stopped by SIGTERM/SIGINT after checkpointing (sysexits' EX_TEMPFAIL)


class Interrupted(Exception):
    """A run stopped on a signal after its generation `gen` (`writing`: while its results were
    written, the search done), its checkpoint written."""

    def __init__(self, gen: int, signame: str, checkpoint: Path | None, writing: bool = False):
        self.when = f"while writing the results of generation {gen}" if writing else f"after generation {gen}"
        super().__init__(f"{signame} {self.when}")
        self.gen, self.signame, self.checkpoint = gen, signame, checkpoint


class Signals:
    """SIGTERM (a cluster's notice before it kills a job; SLURM: `--signal`) and SIGINT, caught for
    the life of a checkpointed run: the generation in hand finishes, then the run stops. With
    `writing` (the generation the search ended on), for the writing of its results: the signal
    raises `Interrupted` at once, so no file after it is written and `best.json` (written last)
    is not there to make the run look finished."""

    def __init__(self, active: bool, writing: int | None = None, checkpoint: Path | None = None):
        self.active = active and threading.current_thread() is threading.main_thread()
        self.got: str | None = None
        self.old: dict = {}
        self.writing, self.checkpoint = writing, checkpoint

    def __enter__(self) -> Signals:
        if self.active:
            for sig in (signal.SIGTERM, signal.SIGINT):
                self.old[sig] = signal.signal(sig, self._catch)
        return self

    def _catch(self, signum, _frame) -> None:
        self.got = self.got or signal.Signals(signum).name
        if self.writing is not None:
            raise Interrupted(self.writing, self.got, self.checkpoint, writing=True)

    def __exit__(self, *exc) -> None:
        for sig, h in self.old.items():
            signal.signal(sig, h)


@contextmanager
def heartbeat(log: Callable[[str], None], what: str, every: float = 10.0, on: bool = True) -> Iterator[None]:
    """While the block runs, a line to `log` every `every` seconds: `what` and the seconds so far,
    so a compile that takes minutes is never a silence longer than `every`. None after the block,
    and none at all where `on` is false (a block that compiles only the first time round)."""
    if not on:
        yield
        return
    done = threading.Event()
    t0 = time.monotonic()

    def beat() -> None:
        while not done.wait(every):
            log(f"  ... {what}: {time.monotonic() - t0:.0f} s so far")

    thread = threading.Thread(target=beat, daemon=True)
    thread.start()
    try:
        yield
    finally:
        done.set()
        thread.join()
