#!/usr/bin/env bash
# Yade's own capillary law on capbridge's exact bridges, against `evaluator curve`.
#
# NEEDS YADE (Debian 12: `apt-get update && apt-get install -y yade`, Yade 2023.02a); not part of
# the unit tests (scripts/test never runs it). About a minute on 2 cores.
#
#   scripts/yade/check-capillary.sh [PACKING] [--theta T] [--suctions 1000,...] [--keep DIR]
#        [--out PREFIX]   (default docs/yade-capillary: writes PREFIX.csv and PREFIX.svg)
#
# 1. `tablegen export yade` writes the M(r=...) files twice: Yade's own sampling (80 evenly
#    spaced distances x 350 suctions) and a denser one (200 distances, quadratic spacing).
# 2. `evaluator curve --direct --json` gives the exact drying curve (every pair solved exactly).
# 3. Yade (check_capillary.py) runs Law2_ScGeom_CapillaryPhys_Capillarity with each set of files
#    on the same packing at each suction (grains fixed, createDistantMeniscii, one step), and once
#    more with fusionDetection (binaryFusion) on Yade's sampling.
# 4. compare_capillary.py prints per suction the bridges, water volume and mean capillary stress
#    of Yade against the exact curve, and per contact (a seeded sample of Yade's bridges) Yade's
#    V and F against `tablegen solve`; writes docs/yade-capillary.csv and the chart
#    docs/yade-capillary.svg (the exact curve with Yade's Sr overlaid, the evaluator's plotting).
# Exit: 0 done, 1 a step failed (named), 2 bad arguments.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
packing=$root/tests/data/packings/yade-hostun-hn31-4000.spheres
theta=0
suctions=1000,3000,10000,30000,100000,300000,1000000
sigma=0.0728
keep=
prefix=$root/docs/yade-capillary
while [[ $# -gt 0 ]]; do
  case $1 in
    --theta) theta=${2:?--theta needs a value}; shift 2 ;;
    --suctions) suctions=${2:?--suctions needs a list in Pa}; shift 2 ;;
    --keep) keep=${2:?--keep needs a directory}; shift 2 ;;
    --out) prefix=$(realpath -m "${2:?--out needs a prefix}"); shift 2 ;;
    -h|--help) sed -n 2,22p "$0"; exit 0 ;;
    -*) echo "check-capillary.sh: unknown option $1" >&2; exit 2 ;;
    *) packing=$1; shift ;;
  esac
done
[[ -f $packing ]] || { echo "check-capillary.sh: $packing: no such packing" >&2; exit 2; }
yade=${YADE:-$(command -v yade || command -v yadedaily || true)}
[[ -n $yade ]] || { echo "check-capillary.sh: Yade not found: apt-get install -y yade (or set YADE)" >&2; exit 1; }

work=${keep:-$(mktemp -d /tmp/capbridge-yade.XXXXXX)}
mkdir -p "$work"
[[ -n $keep ]] || trap 'rm -rf "$work"' EXIT
cd "$root"
cargo build --release -q -p tablegen-cli -p evaluator-cli
tg=$root/target/release/tablegen
ev=$root/target/release/evaluator
suffix=$([[ $theta == 0 ]] && echo "" || echo "_theta$theta")

step() { echo "== $*" >&2; }
step "capillary files (Yade's sampling and a denser one)"
"$tg" export yade --theta "$theta" --out "$work/yade" --quiet
"$tg" export yade --theta "$theta" --out "$work/dense" --d-nodes 200 --d-spacing quadratic --quiet
step "exact drying curve: evaluator curve --direct"
"$ev" curve "$packing" --theta "$theta" --surface-tension "$sigma" --suction "$suctions" --direct \
  --json --out "$work/evaluator.json"
for s in yade dense; do
  step "Yade's law with the $s files"
  (cd "$work" && "$yade" -n -x "$root/scripts/yade/check_capillary.py" -- --packing "$packing" \
    --capdir "$work/$s" --suffix "$suffix" --suctions "$suctions" --theta "$theta" \
    --surface-tension "$sigma" --out "$work/$s.json" 2>&1 | grep '^yade:' >&2)
  [[ -s $work/$s.json ]] || { echo "check-capillary.sh: Yade wrote no $work/$s.json" >&2; exit 1; }
done
step "Yade's law with fusionDetection (binaryFusion), Yade's sampling"
(cd "$work" && "$yade" -n -x "$root/scripts/yade/check_capillary.py" -- --packing "$packing" \
  --capdir "$work/yade" --suffix "$suffix" --suctions "$suctions" --theta "$theta" \
  --surface-tension "$sigma" --fusion --out "$work/fusion.json" 2>&1 | grep '^yade:' >&2)
[[ -s $work/fusion.json ]] || { echo "check-capillary.sh: Yade wrote no $work/fusion.json" >&2; exit 1; }
step "comparison"
python3 "$root/scripts/yade/compare_capillary.py" --evaluator "$work/evaluator.json" \
  --yade "yade=$work/yade.json" --yade "dense=$work/dense.json" --yade "yade+fusion=$work/fusion.json" \
  --tablegen "$tg" --theta "$theta" --surface-tension "$sigma" --sample 200 \
  --csv "$prefix.csv" --measured-dir "$work"
"$ev" curve "$packing" --theta "$theta" --surface-tension "$sigma" --suction "1:1000:30kPa" \
  --measured "$work/yade-sr-yade.dat" --measured-unit Pa --plot "$prefix.svg" \
  --out "$work/curve.csv"
echo "wrote $prefix.csv and $prefix.svg" >&2
