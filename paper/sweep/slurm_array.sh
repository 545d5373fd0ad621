#!/usr/bin/env bash
# Thesis-scale sweep on a SLURM cluster: one array task per shard.
#   capdem sweep plan --preset thesis --output "$SWEEP_DIR"     # once, on the login node
#   sbatch --array=1-28 paper/sweep/slurm_array.sh               # 28 shards
#   capdem sweep collect "$SWEEP_DIR"                            # when all tasks are done
# A task that is killed (time limit, pre-emption, scancel) can simply be resubmitted, alone,
# with the array's shard count: finished cases are never redone.
#   SHARDS=28 sbatch --array=5 paper/sweep/slurm_array.sh
# Environment (sbatch passes the submitter's): SWEEP_DIR, CAPDEM (the binary, default
# `capdem` on PATH), SHARDS (default: the array's task count).
# Tested on a real one-node SLURM by scripts/slurm_selftest.sh (paper/reliability.md).
#SBATCH --job-name=capdem-sweep
#SBATCH --cpus-per-task=2
#SBATCH --time=24:00:00
#SBATCH --output=capdem-sweep-%A_%a.log
set -euo pipefail
SWEEP_DIR=${SWEEP_DIR:-paper/sweep/thesis}
CAPDEM=${CAPDEM:-capdem}
: "${SLURM_ARRAY_TASK_ID:?run as a job array (sbatch --array=...)}"
SHARDS=${SHARDS:-${SLURM_ARRAY_TASK_COUNT:?run as a job array}}
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
exec "$CAPDEM" sweep run "$SWEEP_DIR" --shard "${SLURM_ARRAY_TASK_ID}/${SHARDS}"
