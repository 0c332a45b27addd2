#!/usr/bin/env bash
# One task of a Slurm job array running a hexplan sweep (docs/sweep.md "Shards, Slurm arrays
# and merging"). Each task runs its shard into OUT_ROOT/shard-<task id> with one run per CPU
# of the task; `hexplan sweep` reads the shard from SLURM_ARRAY_TASK_ID / _MIN / _COUNT.
# --resume: a task that Slurm requeues (node failure, preemption) or that is resubmitted
# finishes its shard instead of starting it over.
#
#   sbatch --array=0-99 scripts/slurm/sweep.sbatch SPEC.json OUT_ROOT
#   (scripts/slurm/submit does this and queues the merge after it)
#
# HEXPLAN: the hexplan binary (default: hexplan on PATH).
#SBATCH --job-name=hexplan-sweep
#SBATCH --cpus-per-task=4
#SBATCH --time=08:00:00
#SBATCH --requeue
#SBATCH --output=hexplan-sweep-%A_%a.log
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: sbatch --array=0-N $0 SPEC.json OUT_ROOT" >&2; exit 2; }
: "${SLURM_ARRAY_TASK_ID:?this script is one task of a job array: submit it with sbatch --array=...}"
spec=$1
root=$2
mkdir -p "$root"
exec "${HEXPLAN:-hexplan}" sweep "$spec" --out "$root/shard-$SLURM_ARRAY_TASK_ID" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --resume
