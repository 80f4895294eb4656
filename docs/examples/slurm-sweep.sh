#!/usr/bin/env bash
# A shoal sweep as a Slurm array job: each array task runs one shard of the sweep, and every
# shard writes its own records file into the same folder (runs.shard-I-of-N.jsonl), so nothing
# has to be gathered afterwards. Submit with
#
#   sbatch docs/examples/slurm-sweep.sh my-sweep.ron /shared/sweeps/my-sweep
#
# and when the array is done, summarise every shard at once:
#
#   shoal summarize /shared/sweeps/my-sweep
#
# shoal reads SLURM_ARRAY_TASK_ID with SLURM_ARRAY_TASK_MIN/MAX (or _COUNT) to choose its shard;
# a task that is requeued or re-submitted skips the runs its shard already holds. Change the
# array size freely: the runs' ids and seeds do not depend on it (but keep one size per folder).
#
#SBATCH --job-name=shoal-sweep
#SBATCH --array=1-8
#SBATCH --cpus-per-task=4
#SBATCH --time=04:00:00
#SBATCH --output=shoal-sweep-%A_%a.log
set -euo pipefail

sweep=${1:?usage: slurm-sweep.sh SWEEP.ron OUT_DIR}
out=${2:?usage: slurm-sweep.sh SWEEP.ron OUT_DIR}
shoal=${SHOAL:-shoal}

"$shoal" sweep "$sweep" --out "$out" --jobs "${SLURM_CPUS_PER_TASK:-1}"
