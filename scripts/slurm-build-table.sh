#!/usr/bin/env bash
# SLURM job array that builds a bridge table in N shards, then merges them.
#
#   sbatch --array=1-32 scripts/slurm-build-table.sh accurate /scratch/tables/accurate
#   # when all array tasks are done:
#   sbatch --cpus-per-task=1 --dependency=afterok:<jobid> --export=MERGE=1 scripts/slurm-build-table.sh accurate /scratch/tables/accurate
#
# Arguments: PRESET OUTPUT_PREFIX [extra tablegen build options...]
#SBATCH --job-name=tablegen
#SBATCH --cpus-per-task=8
#SBATCH --time=01:00:00
#SBATCH --output=tablegen-%A_%a.log
set -euo pipefail
preset=${1:?preset (default, accurate, million) or a grid given by extra options}
prefix=${2:?output prefix}
shift 2
bin=${TABLEGEN:-tablegen}
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
if [[ -n "${MERGE:-}" ]]; then
  exec "$bin" merge "$prefix".part-*.h5 --out "$prefix".h5
fi
k=${SLURM_ARRAY_TASK_ID:?run as a job array (--array=1-N)}
n=${SLURM_ARRAY_TASK_COUNT:?run as a job array (--array=1-N)}
exec "$bin" build --preset "$preset" "$@" --shard "$k/$n" --out "$(printf '%s.part-%04d.h5' "$prefix" "$k")"
