#!/usr/bin/env bash
# A real single-node SLURM cluster in a temporary directory, running the sharded table build as
# an array job with the merge as a dependent job, and a batch of packings as an array job.
#
# NEEDS SLURM and MUNGE (Debian 12: `apt-get update && apt-get install -y slurm-wlm munge`,
# SLURM 22.05) and h5diff (hdf5-tools). Not part of the unit tests (scripts/test never runs it).
#
#   scripts/slurm/local-cluster.sh [--preset default] [--shards 4] [--keep DIR]
#
# 1. Writes a throwaway slurm.conf, a munge key, spool and state directories in a temporary
#    directory and starts munged, slurmctld and slurmd there as the current user, on ports of
#    its own (SLURM_PORT, default 16817-16818), so nothing outside that directory is touched;
#    a trap stops the daemons on exit, whatever happens.
# 2. Builds the table locally (`tablegen build --preset P`), then submits
#    scripts/slurm-build-table.sh as an array of N shards and the merge as a job that depends on
#    it (afterok), waits, and checks that the merged table holds the same data as the local one
#    (h5diff, exit 0 when every dataset and attribute is equal) and whether the files are the
#    same bytes (cmp).
# 3. Runs `evaluator curve` on every shipped Yade packing as an array job (scripts/slurm/
#    curve-array.sh) and checks each CSV is the same bytes as a local run.
# Prints the array build's wall time (submission to the merged table), and the local build's.
# Exit: 0 all checks passed, 1 a check, a daemon or a job failed (named), 2 bad arguments.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
preset=default
shards=4
keep=
while [[ $# -gt 0 ]]; do
  case $1 in
    --preset) preset=${2:?}; shift 2 ;;
    --shards) shards=${2:?}; shift 2 ;;
    --keep) keep=${2:?}; shift 2 ;;
    -h|--help) sed -n 2,24p "$0"; exit 0 ;;
    *) echo "local-cluster.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "local-cluster.sh: --shards $shards: a positive integer" >&2; exit 2; }
for b in munged slurmctld slurmd sbatch squeue scontrol h5diff; do
  command -v "$b" >/dev/null || { echo "local-cluster.sh: $b not found: apt-get install -y slurm-wlm munge hdf5-tools" >&2; exit 1; }
done

work=${keep:-$(mktemp -d /tmp/capbridge-slurm.XXXXXX)}
mkdir -p "$work"/{state,spool,logs,run,out,curves}
chmod 700 "$work"
pids=()
cleanup() {
  local rc=$?
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  [[ -n $keep ]] || rm -rf "$work"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM

cd "$root"
cargo build --release -q -p tablegen-cli -p evaluator-cli
tg=$root/target/release/tablegen
ev=$root/target/release/evaluator

# --- munge: own key, socket, pid and log files ---
dd if=/dev/urandom of="$work/munge.key" bs=1024 count=1 status=none
chmod 400 "$work/munge.key"
sock=$work/run/munge.socket
munged --force --key-file="$work/munge.key" --socket="$sock" --pid-file="$work/run/munged.pid" \
  --log-file="$work/logs/munged.log" --seed-file="$work/run/munge.seed"
for _ in $(seq 50); do [[ -s $work/run/munged.pid ]] && break; sleep 0.1; done
pids+=("$(cat "$work/run/munged.pid")")

# --- slurm.conf ---
node=$(hostname -s)
user=$(id -un)
port=${SLURM_PORT:-16817}
cpus=$(nproc)
export SLURM_CONF=$work/slurm.conf
cat > "$SLURM_CONF" <<EOF
ClusterName=capbridge-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
ReturnToService=2
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/logs/slurmctld.log
SlurmdLogFile=$work/logs/slurmd.log
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
JobAcctGatherType=jobacct_gather/none
MinJobAge=3600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -D -f "$SLURM_CONF" > "$work/logs/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" -N "$node" > "$work/logs/slurmd.out" 2>&1 &
pids+=($!)
up=
for _ in $(seq 100); do
  if sinfo -h -o %T 2>/dev/null | grep -qx idle; then up=1; break; fi
  sleep 0.2
done
if [[ -z $up ]]; then
  echo "local-cluster.sh: the node did not come up; logs:" >&2
  tail -n 20 "$work"/logs/*.log "$work"/logs/*.out >&2 || true
  exit 1
fi
echo "== SLURM $(sinfo -V | cut -d' ' -f2) up: node $node, $cpus CPUs, config $SLURM_CONF" >&2

# Waits for every job given to leave the queue, then requires each (every array task) COMPLETED.
wait_jobs() {
  while [[ -n $(squeue -h -j "$(IFS=,; echo "$*")" 2>/dev/null) ]]; do sleep 0.2; done
  local bad
  bad=$(for j in "$@"; do scontrol -o show job "$j"; done | grep -o 'JobId=[0-9]* .*JobState=[A-Z_]*' \
    | sed -E 's/^JobId=([0-9]+) .*JobState=([A-Z_]+)$/\1 \2/' | grep -v ' COMPLETED$' || true)
  if [[ -n $bad ]]; then
    echo "local-cluster.sh: jobs not COMPLETED: $bad" >&2
    tail -n 20 "$work"/logs/*.log >&2 || true
    exit 1
  fi
}

# --- 2. the table build: local, then as an array job plus a dependent merge ---
echo "== local build: tablegen build --preset $preset" >&2
t0=$(date +%s.%N)
RAYON_NUM_THREADS=$cpus "$tg" build --preset "$preset" --out "$work/out/local.h5" --quiet
t1=$(date +%s.%N)
prefix=$work/out/$preset
echo "== array build: $shards shards + dependent merge" >&2
t2=$(date +%s.%N)
array=$(sbatch --parsable --array=1-"$shards" --cpus-per-task=1 --time=00:30:00 \
  --output="$work/logs/build-%A_%a.log" --export=ALL,TABLEGEN="$tg" \
  scripts/slurm-build-table.sh "$preset" "$prefix" --quiet)
merge=$(sbatch --parsable --dependency=afterok:"$array" --cpus-per-task=1 --time=00:30:00 \
  --output="$work/logs/merge-%j.log" --export=ALL,TABLEGEN="$tg",MERGE=1 \
  scripts/slurm-build-table.sh "$preset" "$prefix")
wait_jobs "$array" "$merge"
t3=$(date +%s.%N)
[[ -s $prefix.h5 ]] || { echo "local-cluster.sh: the merge wrote no $prefix.h5" >&2; exit 1; }
local_s=$(awk "BEGIN{print $t1 - $t0}")
array_s=$(awk "BEGIN{print $t3 - $t2}")
printf 'build %s: local %.2f s (%d threads); SLURM array of %d shards + merge %.2f s (submission to merged table)\n' \
  "$preset" "$local_s" "$cpus" "$shards" "$array_s"
for f in "$work"/logs/build-*.log "$work"/logs/merge-*.log; do
  sed -n '/interpolation error/,$p' "$f" | head -n 4 | sed "s|^|  $(basename "$f"): |"
done
# Every dataset (values, shapes, types) with h5diff, and every attribute but `command`, the
# command line that built the file (tablegen build ... vs tablegen merge ...), which is the one
# thing that is meant to differ.
for g in /axes /data; do
  if ! h5diff "$work/out/local.h5" "$prefix.h5" "$g" "$g" > "$work/logs/h5diff$(tr / _ <<< "$g").txt" 2>&1; then
    echo "local-cluster.sh: h5diff found differences in $g:" >&2
    head -n 30 "$work/logs/h5diff$(tr / _ <<< "$g").txt" >&2
    exit 1
  fi
done
attrs() { h5dump -A "$1" | awk '/^   ATTRIBUTE "command" \{/{skip=1} skip&&/^   \}$/{skip=0;next} !skip' | tail -n +2; }
if ! diff <(attrs "$work/out/local.h5") <(attrs "$prefix.h5") > "$work/logs/attrs.diff"; then
  echo "local-cluster.sh: attributes differ:" >&2
  head -n 30 "$work/logs/attrs.diff" >&2
  exit 1
fi
n_attr=$(h5dump -A "$prefix.h5" | grep -c 'ATTRIBUTE ')
echo "h5diff: every dataset of /axes and /data equal; all $((n_attr - 1)) other attributes equal; 'command' differs as it should:"
cmdline() { h5dump -a /command "$1" | sed -n 's/.*(0): "\(.*\)"$/\1/p' | sed 's/\\000//g'; }
echo "  local: $(cmdline "$work/out/local.h5")"
echo "  array: $(cmdline "$prefix.h5")"
if cmp -s "$work/out/local.h5" "$prefix.h5"; then
  echo "cmp: the files are the same bytes ($(stat -c %s "$prefix.h5") bytes)"
else
  echo "cmp: not the same bytes ($(stat -c %s "$work/out/local.h5") and $(stat -c %s "$prefix.h5") bytes: the longer 'command' string shifts what follows it); the data are equal (h5diff above)"
fi

# --- 3. a batch of packings as an array job ---
ls "$root"/tests/data/packings/yade-*.spheres > "$work/packings.txt"
np=$(wc -l < "$work/packings.txt")
echo "== evaluator curve on $np packings as an array job" >&2
t4=$(date +%s.%N)
curves=$(sbatch --parsable --array=1-"$np" --cpus-per-task=1 --time=00:10:00 \
  --output="$work/logs/curve-%A_%a.log" --export=ALL,EVALUATOR="$ev" \
  scripts/slurm/curve-array.sh "$work/packings.txt" "$work/curves")
wait_jobs "$curves"
t5=$(date +%s.%N)
fails=0
while read -r p; do
  name=$(basename "$p" .spheres)
  "$ev" curve "$p" --out "$work/out/$name.local.csv"
  if cmp -s "$work/out/$name.local.csv" "$work/curves/$name.csv"; then
    echo "curve $name: array task output is the same bytes as a local run"
  else
    echo "local-cluster.sh: curve $name differs from a local run" >&2
    fails=1
  fi
done < "$work/packings.txt"
printf 'curves: %d packings as an array job in %.2f s\n' "$np" "$(awk "BEGIN{print $t5 - $t4}")"
[[ $fails == 0 ]] || exit 1
echo "local-cluster.sh: all checks passed" >&2
