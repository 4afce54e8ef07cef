"""One GA population across processes and hosts, with JAX's own multi-process runtime.

Every process runs the same program (JAX's multi-controller model): the population array is
sharded over the devices of all processes, each process evaluates its shard, and the GA's
selection, elitism and best-so-far are computed on the whole population, replicated back to every
process, so every process holds the same GA state (run.make_steps). Only process 0 writes the run
directory, checkpoints and reports; a resumed run reads the checkpoint in every process, so the run
directory must be on a file system every host sees (as on a cluster).

Start each process with `--coordinator HOST:PORT --num-processes N --process-id I`, or with
`--distributed` under a cluster launcher whose environment JAX reads (SLURM's `srun`, Open MPI's
`mpirun`, or `JAX_COORDINATOR_ADDRESS` with a launcher that sets the process count and id): see
`experiments/slurm_optimise.sh`. On CPU the processes talk through gloo collectives.
"""

from __future__ import annotations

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


def initialize(c: Cluster, timeout_s: int = 300) -> None:
    """Join the cluster (before any other JAX call of the process)."""
    jax.config.update("jax_cpu_collectives_implementation", "gloo")
    try:
        jax.distributed.initialize(
            c.coordinator, c.num_processes, c.process_id, initialization_timeout=timeout_s
        )
    except (ValueError, TypeError, RuntimeError) as e:
        raise DistributedError(f"joining the cluster: {str(e).splitlines()[0]}") from None


def writer() -> bool:
    """Whether this process writes the run's files and prints its report (process 0)."""
    return jax.process_index() == 0


def agree(ok: bool) -> bool:
    """True in every process if `ok` in every process (so one process's bad input stops all)."""
    if jax.process_count() == 1:
        return ok
    from jax.experimental import multihost_utils

    return bool(np.all(multihost_utils.process_allgather(np.asarray(ok, np.int32))))
