#!/usr/bin/env bash
# SLURM job array: one retention curve (`evaluator curve`) per packing of a list file.
#
#   ls packings/*.spheres > list.txt
#   sbatch --array=1-$(wc -l < list.txt) scripts/slurm/curve-array.sh list.txt OUT_DIR [evaluator options...]
#
# Task K reads line K of the list and writes OUT_DIR/NAME.csv (NAME: the file name without its
# extension), atomically (the evaluator's outputs are temp file + rename). EVALUATOR names the
# binary (default: evaluator on PATH).
#SBATCH --job-name=curves
#SBATCH --cpus-per-task=1
#SBATCH --time=00:10:00
#SBATCH --output=curves-%A_%a.log
set -euo pipefail
list=${1:?list file, one packing a line}
out=${2:?output directory}
shift 2
k=${SLURM_ARRAY_TASK_ID:?run as a job array (--array=1-N)}
packing=$(sed -n "${k}p" "$list")
[[ -n $packing ]] || { echo "curve-array.sh: $list has no line $k" >&2; exit 2; }
name=$(basename "$packing")
name=${name%.*}
mkdir -p "$out"
export RAYON_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
exec "${EVALUATOR:-evaluator}" curve "$packing" "$@" --out "$out/$name.csv"
