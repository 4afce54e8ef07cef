"""One search population across processes and hosts, with JAX's own multi-process runtime.

Every process runs the same program (JAX's multi-controller model) and holds the same strategy
state. On MJX the population array is sharded over the devices of all processes and each process
evaluates its shard; on the C engine every process draws the same population, steps its own block
of members on its own cores and the fitnesses are gathered with JAX's collectives (`shared`).
Either way the strategy's `tell` sees the whole population and its result is replicated back to
every process (search/kernel.py). Only process 0 writes the run
directory, checkpoints and reports; a resumed run reads the checkpoint in every process, so the run
directory must be on a file system every host sees (as on a cluster).

Start each process with `--coordinator HOST:PORT --num-processes N --process-id I`, or with
`--distributed` under a cluster launcher whose environment JAX reads (SLURM's `srun`, Open MPI's
`mpirun`, or `JAX_COORDINATOR_ADDRESS` with a launcher that sets the process count and id): see
`scripts/slurm_optimise.sh`. On CPU the processes talk through gloo collectives.

Before JAX's runtime is started, the processes meet on the coordinator's port (`rendezvous`):
process 0 listens there and says every few seconds how many it still waits for, the others knock
until it answers. A process that is not there within `--init-timeout` seconds ends every waiting
process with one line and exit code 2 (JAX's own start would wait, then abort the process). Only
then does process 0 hand the port to JAX's coordination service. The links stay open for the run (`watch`): a process that
dies mid-run ends every other within the time its link takes to close, each with one line naming it
(exit 2). With `--distributed` the cluster's environment names the processes, and JAX's own start
and heartbeats are all there is.
"""

from __future__ import annotations

import atexit
import contextlib
import os
import select
import socket
import sys
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

import jax
import numpy as np


class DistributedError(ValueError):
    """Inconsistent multi-process settings; the message is one line."""


@dataclass(frozen=True)
class Cluster:
    """Where this process sits; None fields are left to JAX's cluster detection (`--distributed`)."""

    coordinator: str | None = None
    num_processes: int | None = None
    process_id: int | None = None


def from_args(
    coordinator: str | None, num_processes: int | None, process_id: int | None, auto: bool
) -> Cluster | None:
    """The settings of the CLI flags, None for a single-process run; DistributedError if partial."""
    given = [x is not None for x in (coordinator, num_processes, process_id)]
    if not any(given) and not auto:
        return None
    if any(given) and not all(given) and not auto:
        raise DistributedError(
            "--coordinator, --num-processes and --process-id go together (or --distributed to take "
            "them from the cluster's environment)"
        )
    if coordinator is not None and (":" not in coordinator or not coordinator.rsplit(":", 1)[1].isdigit()):
        raise DistributedError(f"--coordinator: expected HOST:PORT (got {coordinator!r})")
    if num_processes is not None and num_processes < 1:
        raise DistributedError(f"--num-processes: must be at least 1 (got {num_processes})")
    if process_id is not None and num_processes is not None and not 0 <= process_id < num_processes:
        raise DistributedError(f"--process-id: must be in 0..{num_processes - 1} (got {process_id})")
    return Cluster(coordinator, num_processes, process_id)


PROGRESS_S = 5.0  # a waiting line this often


def _host_port(c: Cluster) -> tuple[str, int]:
    host, port = c.coordinator.rsplit(":", 1)
    return host, int(port)


def _coordinate(c: Cluster, timeout_s: float, log: Callable[[str], None]) -> dict[int, socket.socket]:
    """Process 0: wait on the coordinator's port until every other process has knocked; the
    links to them, by process id."""
    host, port = _host_port(c)
    start = time.monotonic()
    try:
        srv = socket.create_server(("", port), reuse_port=hasattr(socket, "SO_REUSEPORT"))
    except OSError as e:
        raise DistributedError(
            f"--coordinator {c.coordinator}: cannot listen on port {port} ({e.strerror})"
        ) from None
    peers: dict[int, socket.socket] = {}
    srv.settimeout(0.5)
    said = start
    try:
        while len(peers) < c.num_processes - 1:
            now = time.monotonic()
            if now - start > timeout_s:
                missing = sorted(set(range(1, c.num_processes)) - set(peers))
                raise DistributedError(
                    f"--init-timeout: {len(missing)} of {c.num_processes} processes (process "
                    f"{', '.join(map(str, missing))}) did not join at {c.coordinator} within {timeout_s:g} s"
                )
            if now - said >= PROGRESS_S:
                log(
                    f"waiting for {c.num_processes - 1 - len(peers)} of {c.num_processes} processes at {c.coordinator}"
                )
                said = now
            try:
                conn, _ = srv.accept()
            except TimeoutError:
                continue
            conn.settimeout(5.0)
            try:
                peers[int(conn.recv(64).decode().split()[1])] = conn
            except (OSError, ValueError, IndexError):
                conn.close()
        for conn in peers.values():
            conn.sendall(b"go\n")
        return peers
    except BaseException:
        for conn in peers.values():
            conn.close()
        raise
    finally:
        srv.close()


def _knock(c: Cluster, timeout_s: float, log: Callable[[str], None]) -> dict[int, socket.socket]:
    """A process other than 0: knock at the coordinator's port until it answers "go"; the link to
    process 0."""
    host, port = _host_port(c)
    start = said = time.monotonic()
    while True:
        left = timeout_s - (time.monotonic() - start)
        if left <= 0:
            raise DistributedError(
                f"--init-timeout: the coordinator (process 0) at {c.coordinator} did not answer within {timeout_s:g} s"
            )
        if time.monotonic() - said >= PROGRESS_S:
            log(f"waiting for the coordinator (process 0) at {c.coordinator}")
            said = time.monotonic()
        try:
            conn = socket.create_connection((host, port), timeout=min(1.0, left))
        except OSError:
            time.sleep(0.2)
            continue
        try:
            conn.sendall(f"swing-mjx {c.process_id}\n".encode())
            conn.settimeout(max(left, 0.1))
            if conn.recv(8).startswith(b"go"):
                return {0: conn}
        except OSError:
            pass
        conn.close()
        time.sleep(0.2)


def rendezvous(cluster: Cluster, timeout_s: float, log: Callable[[str], None]) -> dict[int, socket.socket]:
    """Every process of an explicit cluster (--coordinator ...) present, or DistributedError; the
    links between process 0 and each other process, kept for the run (`watch`)."""
    if (
        cluster.coordinator is None
        or cluster.num_processes is None
        or cluster.process_id is None
        or cluster.num_processes == 1
    ):
        return {}
    return (_coordinate if cluster.process_id == 0 else _knock)(cluster, timeout_s, log)


BYE = b"bye\n"


def _keepalive(conn: socket.socket) -> None:
    """A host that vanishes without closing its sockets is noticed in about 25 s."""
    conn.setsockopt(socket.SOL_SOCKET, socket.SO_KEEPALIVE, 1)
    for opt, v in (("TCP_KEEPIDLE", 10), ("TCP_KEEPINTVL", 5), ("TCP_KEEPCNT", 3)):
        if hasattr(socket, opt):
            conn.setsockopt(socket.IPPROTO_TCP, getattr(socket, opt), v)


def watch(links: dict[int, socket.socket], me: int) -> None:
    """For the rest of the run: a process whose link closes without saying goodbye has died, so
    this process says which in one line and exits with code 2 (JAX's collectives would otherwise
    wait, then abort). Process 0 watches every other process, they watch process 0, so a death
    anywhere ends every process within the time its link takes to close. A normal exit says
    goodbye on every link first (atexit)."""
    if not links:
        return
    for conn in links.values():
        conn.settimeout(None)
        _keepalive(conn)
    done: set[int] = set()

    def bye() -> None:
        done.update(links)  # from here on, a closing link is ours
        for conn in links.values():
            with contextlib.suppress(OSError):
                conn.sendall(BYE)

    def loop() -> None:
        while len(done) < len(links):
            live = [conn for pid, conn in links.items() if pid not in done]
            ready, _, _ = select.select(live, [], [], 1.0)
            for conn in ready:
                pid = next(p for p, x in links.items() if x is conn)
                try:
                    data = conn.recv(64)
                except OSError:
                    data = b""
                if data.startswith(BYE) or pid in done:
                    done.add(pid)
                    continue
                who = "the coordinator (process 0)" if pid == 0 else f"process {pid}"
                print(
                    f"swing-mjx: error: {who} stopped mid-run (its link to process {me} closed): "
                    "stopping this process too",
                    file=sys.stderr,
                    flush=True,
                )
                os._exit(2)

    atexit.register(bye)
    threading.Thread(target=loop, name="swing-mjx-peers", daemon=True).start()
    _WATCHED.set()


_WATCHED = threading.Event()
# a dead peer's link closes at once (the kernel closes its sockets), and the watcher polls each 1 s
SETTLE_S = 3.0


def settle() -> None:
    """Called on an exception in a watched run, before it propagates: the usual cause is a peer's
    death breaking a collective, and then the watcher ends this process within a second with its
    one line (exit 2), not the broken collective's traceback (which would otherwise race it). If
    no peer died, the exception goes on after `SETTLE_S`."""
    if _WATCHED.is_set():
        time.sleep(SETTLE_S)


def initialize(cluster: Cluster, timeout_s: int = 300, log: Callable[[str], None] = print) -> None:
    """Join the cluster (before any other JAX call of the process): meet the other processes within
    `timeout_s`, then start JAX's runtime."""
    links = rendezvous(cluster, timeout_s, log)
    jax.config.update("jax_cpu_collectives_implementation", "gloo")
    try:
        jax.distributed.initialize(
            cluster.coordinator,
            cluster.num_processes,
            cluster.process_id,
            initialization_timeout=max(int(timeout_s), 30),
        )
    except (ValueError, TypeError, RuntimeError) as e:
        raise DistributedError(f"joining the cluster: {str(e).splitlines()[0]}") from None
    watch(links, cluster.process_id or 0)


def writer() -> bool:
    """Whether this process writes the run's files and prints its report (process 0)."""
    return jax.process_index() == 0


def shared(evaluate: Callable) -> Callable:
    """A host evaluation `evaluate(x) -> (arrays of len(x), ...)` spread over the run's processes:
    each process evaluates its own block of the members of `x` (every process holds the same `x`,
    drawn from the same strategy state), and the blocks are gathered so that every process returns
    the whole population's results, in order. One process: `evaluate` itself."""
    n = jax.process_count()
    if n == 1:
        return evaluate

    from jax.experimental import multihost_utils

    def spread(x: np.ndarray) -> tuple[np.ndarray, ...]:
        per = -(-len(x) // n)  # every block padded to this, so the gathered arrays stack
        lo = min(jax.process_index() * per, len(x))
        block = x[lo : lo + per]
        pad = per - len(block)
        mine = evaluate(np.concatenate([block, x[:pad]]) if pad else block)
        gathered = multihost_utils.process_allgather(np.stack([np.asarray(a, float) for a in mine]))
        whole = np.concatenate(list(gathered), axis=1)[:, : len(x)]  # (outputs, P)
        return tuple(whole)

    return spread


def agree(ok: bool) -> bool:
    """True in every process if `ok` in every process (so one process's bad input stops all)."""
    if jax.process_count() == 1:
        return ok
    from jax.experimental import multihost_utils

    return bool(np.all(multihost_utils.process_allgather(np.asarray(ok, np.int32))))
