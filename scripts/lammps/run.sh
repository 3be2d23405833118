#!/usr/bin/env bash
# Builds and runs examples/lammps/capillary.cpp: capbridge's capillary bridges in LAMMPS through
# its C library interface and `fix external` (callback mode).
#
# NEEDS Debian's LAMMPS and its development files: `apt-get install -y lammps liblammps-dev`
# (Debian 12: LAMMPS 29 Sep 2021, GRANULAR package included), plus g++ and pkg-config. Not part
# of the unit tests (scripts/test never runs it).
#
#   scripts/lammps/run.sh [N_GRAINS [STEPS]]     (defaults 300 and 20000)
#
# Prints (a) the two-grain pull-off at constant velocity: the largest relative error of the force
# LAMMPS applied against the table's one-shot query and against the exact solver, and the gap
# at which the bridge broke against the exact and the table's rupture gaps; (b) N grains in a
# periodic box for STEPS steps: no NaN, bridges formed and broken, steps per second.
# Exit: 0 both checks passed, 1 a check or the build failed, 2 bad arguments.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
n=${1:-300}
steps=${2:-20000}
[[ $n =~ ^[0-9]+$ && $steps =~ ^[0-9]+$ ]] || { echo "run.sh: N and STEPS must be integers" >&2; exit 2; }
if pkg-config --exists liblammps 2>/dev/null; then
  lammps_flags=$(pkg-config --cflags --libs liblammps)
elif [[ -f /usr/include/lammps/library.h ]] && ls /usr/lib/*/liblammps.so >/dev/null 2>&1; then
  lammps_flags="-DLAMMPS_SMALLBIG -llammps"
else
  echo "run.sh: LAMMPS's library not found: apt-get install -y lammps liblammps-dev" >&2
  exit 1
fi
cd "$root"
cargo build --release -q -p capbridge
out=$root/target/lammps
mkdir -p "$out"
g++ -O2 -std=c++17 -Wall -Wextra -o "$out/capillary.tmp" examples/lammps/capillary.cpp \
  -Icapi/include $lammps_flags -Ltarget/release -lcapbridge -Wl,-rpath,"$root/target/release"
mv "$out/capillary.tmp" "$out/capillary"
echo "== (a) two grains pulled apart at constant velocity" >&2
"$out/capillary" pull tables/volume.h5
echo "== (b) $n grains, $steps steps" >&2
"$out/capillary" pack tables/volume.h5 "$n" "$steps"
