#!/usr/bin/env bash
# A real SLURM for paper/sweep/slurm_array.sh (paper/reliability.md, SLURM):
#   bash scripts/slurm_selftest.sh
# Installs Debian's slurm-wlm and munge with apt-get when missing (root, or sudo), starts a
# one-node cluster on localhost by hand (no systemd: munged, slurmctld, slurmd on private
# sockets, ports and state under a scratch folder), and checks that
#  1. a tiny plan (300 particles, dry and 0.1 % wet, 2 and 5.2 m/s: 4 cases, one per shard)
#     runs as a 4-task job array (`sbatch --array=1-4 paper/sweep/slurm_array.sh`);
#  2. one array task, cancelled (scancel) during its impact, leaves its case unfinished
#     (collect refuses the sweep and names the case); resubmitted alone, it finishes;
#  3. the collected sweep has the same bytes (results.csv, every summary.json and
#     timeseries.csv) as `capdem sweep run` of the same plan in one process.
# Every daemon it started is stopped at the end, pass or fail. Exit status 0: passed.
# Environment: CAPDEM (binary; default target/release/capdem, built first), KEEP=1
# keeps the scratch folder, SLURM_SELFTEST_TIMEOUT (seconds per wait, default 1800).
set -euo pipefail
SELF=$(realpath "$0")
cd "$(dirname "$SELF")/.."
REPO=$PWD
# Without CAPDEM, the binary of this tree (cargo build: nothing to do when it is fresh).
if [ -z "${CAPDEM:-}" ]; then
  cargo build --release --quiet --bin capdem
fi
BIN=${CAPDEM:-$REPO/target/release/capdem}
[ -x "$BIN" ] || { echo "slurm_selftest: no binary $BIN" >&2; exit 1; }
BIN=$(realpath "$BIN")
TIMEOUT=${SLURM_SELFTEST_TIMEOUT:-1800}
say() { echo "slurm_selftest: $*" >&2; }
fail() { say "FAILED: $*"; exit 1; }
T0=$(date +%s)

# --- install -------------------------------------------------------------------------
if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null ||
  ! command -v sbatch >/dev/null || ! command -v munged >/dev/null; then
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || fail "slurm-wlm and munge missing: not root and no sudo"
    SUDO=sudo
  fi
  command -v apt-get >/dev/null || fail "slurm-wlm and munge missing and no apt-get"
  say "installing slurm-wlm and munge with apt-get"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi
# The daemons are started by hand, as root.
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || fail "the daemons are started by hand and need root (or sudo)"
  exec sudo -E CAPDEM="$BIN" bash "$SELF" "$@"
fi
say "$(dpkg-query -W -f '${Package} ${Version}  ' slurm-wlm munge 2>/dev/null || sinfo --version)"

# --- a one-node cluster on localhost ---------------------------------------------------
WORK=$(mktemp -d /tmp/capdem-slurm.XXXXXX)
chmod 0755 "$WORK"
mkdir -p "$WORK"/{munge,state,spool,log}
cleanup() {
  local rc=$?
  set +e
  if [ -n "${SLURM_CONF:-}" ] && [ -f "$WORK/slurmctld.pid" ]; then
    # Our own cluster (SLURM_CONF): cancel what is left, and let slurmd end its tasks.
    scancel --quiet --user=root 2>/dev/null
    for _ in $(seq 50); do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.2
    done
  fi
  for pidfile in "$WORK/slurmd.pid" "$WORK/slurmctld.pid" "$WORK/munge/munged.pid"; do
    if [ -f "$pidfile" ]; then
      pid=$(cat "$pidfile")
      kill "$pid" 2>/dev/null
      for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -9 "$pid" 2>/dev/null
    fi
  done
  if [ "${KEEP:-0}" = 1 ] || [ $rc -ne 0 ]; then
    say "scratch folder kept: $WORK (logs in $WORK/log)"
  else
    rm -rf "$WORK"
  fi
  say "daemons stopped; $(($(date +%s) - T0)) s in all"
  exit $rc
}
trap cleanup EXIT

# munged on its own socket, with the key the package made (one is made if it is missing).
KEY=/etc/munge/munge.key
if [ ! -s "$KEY" ]; then
  mkdir -p /etc/munge
  dd if=/dev/urandom of="$KEY" bs=1 count=1024 status=none
  chown munge:munge "$KEY"
  chmod 0400 "$KEY"
fi
chown munge:munge "$WORK/munge"
chmod 0755 "$WORK/munge"
SOCKET=$WORK/munge/munge.socket
runuser -u munge -- /usr/sbin/munged --socket="$SOCKET" --key-file="$KEY" \
  --pid-file="$WORK/munge/munged.pid" --log-file="$WORK/munge/munged.log" \
  --seed-file="$WORK/munge/munged.seed" || fail "munged did not start ($WORK/munge/munged.log)"
munge --socket="$SOCKET" -n | unmunge --socket="$SOCKET" >/dev/null || fail "munge round trip"

HOST=$(hostname -s)
# The node line as slurmd sees this machine (CPUs, sockets, cores, memory).
NODE=$(slurmd -C | head -1)
[[ $NODE == NodeName=* ]] || fail "slurmd -C gave '$NODE'"
NODE=${NODE/NodeName=$HOST/NodeName=$HOST NodeAddr=127.0.0.1}
# Ports away from the defaults (6817/6818), so a real cluster on this machine is left alone.
PORT=$((20000 + RANDOM % 20000))
export SLURM_CONF=$WORK/slurm.conf
cat >"$SLURM_CONF" <<EOF
ClusterName=capdem-selftest
SlurmctldHost=$HOST(127.0.0.1)
SlurmctldPort=$PORT
SlurmdPort=$((PORT + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$SOCKET
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/log/slurmctld.log
SlurmdLogFile=$WORK/log/slurmd.log
# No cgroups, no accounting: a container without systemd.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
MinJobAge=3600
$NODE State=UNKNOWN
PartitionName=selftest Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -f "$SLURM_CONF" || fail "slurmctld did not start ($WORK/log)"
slurmd -f "$SLURM_CONF" || fail "slurmd did not start ($WORK/log)"
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -qx idle && break
  sleep 0.2
done
sinfo -h -o %T | grep -qx idle || fail "the node is not idle: $(sinfo -h -o '%T %E')"
CPUS=$(sinfo -h -o %c)
say "cluster up on $HOST: $CPUS CPUs ($(($(date +%s) - T0)) s)"

# Waits until no task of job $1 is pending or running.
wait_job() {
  local t=0
  while [ -n "$(squeue -h -j "$1" -o %i 2>/dev/null)" ]; do
    sleep 1
    t=$((t + 1))
    [ $t -lt "$TIMEOUT" ] || fail "job $1 still queued after $TIMEOUT s"
  done
}
# The state of array task $1 (JOB_TASK), as the controller keeps it.
task_state() { scontrol show job "$1" 2>/dev/null | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p' | head -1; }

# --- the plan, and the reference in one process -----------------------------------------
SHARDS=4
# Wet impacts with the validated wet settings of paper/performance.md (implicit CG, 1e-4).
"$BIN" sweep plan --particles 300 --liquid-contents 0,0.001 --velocities 2,5.2 --seeds 1 \
  --viscous-integration implicit_global_iterative --cg-tolerance 1e-4 \
  --output "$WORK/reference" >/dev/null
[ "$(grep -c '"id"' "$WORK/reference/plan.json")" -eq $SHARDS ] || fail "the plan is not 4 cases"
t=$(date +%s)
"$BIN" sweep run "$WORK/reference" 2>"$WORK/log/reference.log"
"$BIN" sweep collect "$WORK/reference" >/dev/null
say "reference: sweep run in one process, $(($(date +%s) - t)) s"

# Same bytes as the reference in sweep $1: results.csv, every case's summary and time series.
compare() {
  cmp "$WORK/reference/results.csv" "$WORK/$1/results.csv" || fail "$1: results.csv differs"
  local n=0
  for f in "$WORK"/reference/cases/*/{summary.json,timeseries.csv}; do
    cmp "$f" "$WORK/$1/${f#"$WORK"/reference/}" || fail "$1: ${f#"$WORK"/} differs"
    n=$((n + 1))
  done
  [ $n -eq $((2 * SHARDS)) ] || fail "$1: $n files compared"
  say "$1: results.csv and $n case files identical to the one-process run"
}
# Submits slurm_array.sh over sweep $1 with --array=$2, one CPU per task; prints the job id.
submit() {
  (cd "$WORK" && SWEEP_DIR="$WORK/$1" CAPDEM="$BIN" SHARDS=$SHARDS \
    sbatch --parsable --array="$2" --cpus-per-task=1 "$REPO/paper/sweep/slurm_array.sh")
}
# Fails unless every task $2… of job $1 COMPLETED.
completed() {
  local job=$1 k s
  shift
  for k in "$@"; do
    s=$(task_state "${job}_$k")
    [ "$s" = COMPLETED ] || fail "task ${job}_$k: $s (log: $WORK/capdem-sweep-${job}_$k.log)"
  done
}

# --- 1. the job array from nothing (each task forms or wets the agglomerate it needs) ---
mkdir -p "$WORK/array"
cp "$WORK/reference/plan.json" "$WORK/array/"
t=$(date +%s)
# SHARDS unset here: the script takes the array's task count.
JOB=$(cd "$WORK" && SWEEP_DIR="$WORK/array" CAPDEM="$BIN" \
  sbatch --parsable --array=1-$SHARDS --cpus-per-task=1 "$REPO/paper/sweep/slurm_array.sh")
wait_job "$JOB"
completed "$JOB" $(seq $SHARDS)
say "job array $JOB (tasks 1-$SHARDS): $(($(date +%s) - t)) s"
"$BIN" sweep collect "$WORK/array" >/dev/null
compare array

# --- 2. one task cancelled in the middle of its impact, then resubmitted alone ---------
# A fresh sweep of the same plan with the agglomerates of 1 (so the impacts start at once).
mkdir -p "$WORK/cancelled"
cp "$WORK/reference/plan.json" "$WORK/cancelled/"
cp -r "$WORK/array/agglomerates" "$WORK/cancelled/"
# The task to cancel: shard 3 (the wet impact at 2 m/s, the longest of the four).
VICTIM=3
CASE=$(grep '"id"' "$WORK/cancelled/plan.json" | sed -n "${VICTIM}p" | sed 's/.*"id": *"\([^"]*\)".*/\1/')
t=$(date +%s)
JOB=$(submit cancelled 1-$SHARDS)
# `sweep run` writes the case's settings.json just before its impact starts.
w=0
until [ -f "$WORK/cancelled/cases/$CASE/settings.json" ]; do
  sleep 0.2
  w=$((w + 1))
  [ $w -lt $((5 * TIMEOUT)) ] || fail "task $VICTIM never started its impact"
done
sleep 1
[ ! -f "$WORK/cancelled/cases/$CASE/summary.json" ] ||
  fail "task $VICTIM finished before it was cancelled"
scancel "${JOB}_$VICTIM"
for _ in $(seq 50); do
  [ "$(task_state "${JOB}_$VICTIM")" = CANCELLED ] && break
  sleep 0.2
done
[ "$(task_state "${JOB}_$VICTIM")" = CANCELLED ] || fail "task $VICTIM: $(task_state "${JOB}_$VICTIM")"
wait_job "$JOB"
completed "$JOB" $(seq $SHARDS | grep -vx $VICTIM)
[ ! -f "$WORK/cancelled/cases/$CASE/summary.json" ] || fail "the cancelled case has a summary"
say "job array $JOB: task $VICTIM ($CASE) CANCELLED 1 s into its impact" \
  "(the reference's: $(grep "^$CASE:" "$WORK/log/reference.log" | grep -o '[0-9.]* s wall')), the others done: $(($(date +%s) - t)) s"
# Collect refuses a sweep with an unfinished case, and names it.
if "$BIN" sweep collect "$WORK/cancelled" >/dev/null 2>"$WORK/log/collect.err"; then
  fail "collect accepted the sweep without the cancelled case"
fi
grep -q "$CASE" "$WORK/log/collect.err" || fail "collect: $(cat "$WORK/log/collect.err")"
# The one task again: SHARDS keeps its shard 3/4 (a one-task array counts 1 task).
t=$(date +%s)
JOB2=$(submit cancelled $VICTIM)
wait_job "$JOB2"
completed "$JOB2" $VICTIM
grep -q "shard $VICTIM/$SHARDS: 1 run(s) to do" "$WORK/capdem-sweep-${JOB2}_$VICTIM.log" ||
  fail "the resubmitted task did not run its one case: $(cat "$WORK/capdem-sweep-${JOB2}_$VICTIM.log")"
say "task $VICTIM resubmitted alone as job $JOB2: $(($(date +%s) - t)) s"
"$BIN" sweep collect "$WORK/cancelled" >/dev/null
compare cancelled
say "PASSED"
