#!/usr/bin/env bash
# One search population over several nodes, with jax.distributed, on the config's engine: the C
# engine (the default) gives each node a block of the members; MJX (--set optimiser.engine="mjx",
# for GPU nodes) shards the population over every device.
#
#   sbatch scripts/slurm_optimise.sh configs/paper.toml runs/paper_cluster
#
# srun starts one task per node (or per GPU); each runs the same swing-mjx command with
# --distributed, and JAX reads the cluster's layout (coordinator, process count and id) from
# SLURM's environment. Task 0 writes the run directory, so put it on a file system every node
# sees (it is also where --resume reads the checkpoint in every task). The population must be a
# multiple of the number of devices of all tasks together.
#SBATCH --job-name=swing-mjx
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=02:00:00
##SBATCH --gpus-per-task=1        # on GPU nodes: one task per GPU
set -euo pipefail
if [[ ${1:-} == -h || ${1:-} == --help ]]; then sed -n "2,/^#SBATCH/p" "$0" | sed "\$d; s/^# \{0,1\}//"; exit 0; fi
CONFIG=${1:-configs/paper.toml}
OUT=${2:-runs/paper_cluster}
cd "${SLURM_SUBMIT_DIR:-.}"
# on CPU nodes: one XLA device per core of each task (the CLI sets this itself when it is unset)
export XLA_FLAGS="--xla_force_host_platform_device_count=${SLURM_CPUS_PER_TASK:-1}"
srun .venv/bin/swing-mjx optimise "$CONFIG" --out "$OUT" --continue --distributed \
    --set optimiser.population=2048
