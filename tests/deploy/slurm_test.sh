#!/usr/bin/env bash
# Slurm for real: installs Debian's slurm-wlm and munge if missing, starts a one-node cluster on
# localhost (munged, slurmctld, slurmd as background processes, all state in a temp dir, no
# systemd), then through deploy/slurm/:
#   1. a sweep submitted with sbatch writes the same files as a reference run, bit for bit;
#   2. a sweep whose worker step is cancelled mid-sweep (a new one is started) and whose job is
#      then requeued (it resumes from its checkpoints) still writes the same files;
#   3. a job array of two sweeps writes both, each the same as the reference.
# Every daemon and process it started is stopped on exit, failure or not; on failure the logs
# are printed.   Usage: slurm_test.sh BUILD_DIR
set -euo pipefail
build=$(realpath "${1:?usage: slurm_test.sh BUILD_DIR}")
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
master_bin=$build/master/ribo-master

say() { echo "slurm_test: $*"; }
fail() { say "FAILED: $*" >&2; exit 1; }

bash "$root/deploy/slurm/install-slurm.sh" || fail "cannot install slurm-wlm and munge"

T=$(mktemp -d /tmp/ribo-slurm-test-XXXXXX)
chmod 755 "$T"
mkdir -p "$T/munge" "$T/state" "$T/log" "$T/spool"
export SLURM_CONF=$T/slurm.conf
daemons=()  # pids of slurmctld and slurmd

cleanup() {
  local status=$?
  set +e
  trap - EXIT
  if [[ -f "$SLURM_CONF" ]] && [[ -n "$(squeue -h -o %i 2>/dev/null)" ]]; then
    scancel --full $(squeue -h -o %i) 2>/dev/null
    for _ in $(seq 20); do [[ -z "$(squeue -h -o %i 2>/dev/null)" ]] && break; sleep 0.5; done
  fi
  for pid in "${daemons[@]}"; do kill -TERM "$pid" 2>/dev/null; done
  for pid in "${daemons[@]}"; do
    for _ in $(seq 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
    kill -KILL "$pid" 2>/dev/null
  done
  [[ -f "$T/munge/munged.pid" ]] && kill -TERM "$(cat "$T/munge/munged.pid")" 2>/dev/null
  # Anything left that was started from this test's directory (steps of a killed slurmd).
  for proc in /proc/[0-9]*; do
    if { tr '\0' ' ' <"$proc/cmdline"; } 2>/dev/null | grep -qF -- "$T/"; then
      kill -KILL "${proc#/proc/}" 2>/dev/null
    fi
  done
  if (( status != 0 )); then
    for f in "$T"/log/* "$T"/*.out; do
      [[ -f "$f" ]] || continue
      echo "----- $f (last 40 lines)"
      tail -n 40 "$f"
    done
  fi
  rm -rf "$T"
  exit "$status"
}
trap cleanup EXIT

cp "$root/tests/deploy/two-ribbons.txtpb" "$T/sweep.txtpb"
# The reference, while the daemons start.
"$master_bin" run "$T/sweep.txtpb" --out "$T/reference" --local-workers 2 --quiet \
  >"$T/log/reference.log" 2>&1 &
reference_pid=$!

# munge: a fresh key, its own socket.
dd if=/dev/urandom of="$T/munge/munge.key" bs=1024 count=1 status=none
chmod 400 "$T/munge/munge.key"
chmod 700 "$T/munge"
munged --force --socket="$T/munge/munge.socket" --key-file="$T/munge/munge.key" \
  --pid-file="$T/munge/munged.pid" --log-file="$T/log/munged.log" \
  --seed-file="$T/munge/munged.seed" || fail "munged did not start"

node=$(hostname -s)
port=$(( 20000 + RANDOM % 20000 ))
cat >"$SLURM_CONF" <<CONF
ClusterName=ribotest
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
AuthType=auth/munge
AuthInfo=socket=$T/munge/munge.socket
CredType=cred/munge
SlurmUser=$(id -un)
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
SlurmdParameters=config_overrides
MinJobAge=3600
KillWait=5
NodeName=$node NodeAddr=127.0.0.1 CPUs=4 RealMemory=1000 State=UNKNOWN
PartitionName=ribo Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
slurmctld -D -f "$SLURM_CONF" >"$T/log/slurmctld.out" 2>&1 &
daemons+=($!)
slurmd -D -f "$SLURM_CONF" >"$T/log/slurmd.out" 2>&1 &
daemons+=($!)
for _ in $(seq 120); do
  [[ "$(sinfo -h -o %T 2>/dev/null)" == idle ]] && break
  sleep 0.5
done
[[ "$(sinfo -h -o %T 2>/dev/null)" == idle ]] || fail "the node did not become idle: $(sinfo 2>&1)"
say "slurm up on $node (ports $port, $(( port + 1 )))"

wait "$reference_pid" || fail "the reference run failed"
[[ -f "$T/reference/summary.csv" ]] || fail "the reference wrote no summary"

# A job's state, restarts and exit code, from the controller (no accounting here).
job_field() { scontrol show job -o "$1" | grep -o "$2=[^ ]*" | cut -d= -f2; }
# Waits for job $1 to end; fails unless it completed with exit 0.
wait_job() {
  local state
  for _ in $(seq 480); do
    state=$(job_field "$1" JobState)
    case $state in COMPLETED|FAILED|CANCELLED|TIMEOUT|NODE_FAIL|OUT_OF_MEMORY) break ;; esac
    sleep 0.5
  done
  [[ "$state" == COMPLETED && "$(job_field "$1" ExitCode)" == 0:0 ]] ||
    fail "job $1 ended $state, exit $(job_field "$1" ExitCode)"
}
same_as_reference() {
  diff -r -x state -x endpoint -x "results.sqlite*" "$T/reference" "$1" >"$T/log/diff" ||
    fail "$1 differs from the reference: $(head -c 2000 "$T/log/diff")"
}
checkpoints() { ls "$1"/state/run-*.pb 2>/dev/null | wc -l; }
submit() { (cd "$T" && RIBO_ROOT=$root RIBO_BUILD=$build sbatch --parsable "$@"); }
# Workers connect to the master node's hostname; where it does not resolve, to loopback.
if ! getent hosts "$(hostname)" >/dev/null; then
  say "$(hostname) does not resolve; workers connect to 127.0.0.1"
  export RIBO_MASTER_HOST=127.0.0.1
fi

# 1. One sweep, one master and two workers.
start=$SECONDS
job=$(submit --ntasks=3 -o "$T/plain.out" "$root/deploy/slurm/ribo-sweep.sbatch" \
  "$T/sweep.txtpb" "$T/plain")
wait_job "$job"
same_as_reference "$T/plain"
grep -q "sweep done" "$T/plain.out" || fail "no 'sweep done' in the job's output"
say "1. sbatch sweep: same files as the reference ($(( SECONDS - start )) s)"

# 2. A worker step cancelled mid-sweep, then the whole job requeued.
start=$SECONDS
out=$T/failures
job=$(submit --ntasks=3 -o "$T/failures.out" "$root/deploy/slurm/ribo-sweep.sbatch" \
  "$T/sweep.txtpb" "$out")
for _ in $(seq 240); do (( $(checkpoints "$out") >= 1 )) && break; sleep 0.25; done
(( $(checkpoints "$out") >= 1 )) || fail "no checkpoint after 60 s"
step=$(squeue -h -s -j "$job" -o "%i %j" | awk '$2 == "ribo-worker" {print $1}' | head -n 1)
[[ -n "$step" ]] || fail "no worker step to cancel: $(squeue -s -j "$job")"
[[ ! -f "$out/summary.csv" ]] || fail "the sweep ended before the step was cancelled"
scancel "$step"
for _ in $(seq 120); do grep -q "starting another worker step" "$T/failures.out" && break; sleep 0.25; done
grep -q "starting another worker step" "$T/failures.out" || fail "no new worker step after $step"
[[ ! -f "$out/summary.csv" ]] || fail "the sweep ended before the job was requeued"
scontrol requeue "$job" || fail "cannot requeue $job"
# Slurm holds a requeued job back for a while; let it start at once.
for _ in $(seq 120); do [[ "$(job_field "$job" JobState)" == PENDING ]] && break; sleep 0.25; done
scontrol update JobId="$job" StartTime=now
wait_job "$job"
same_as_reference "$out"
[[ "$(job_field "$job" Restarts)" == 1 ]] || fail "job $job did not restart"
grep -q "into $out (restart 1)" "$T/failures.out" || fail "the requeued job did not start again"
grep -q "holds this sweep already: resuming it" "$out"/state/master-*.log ||
  fail "the requeued job's master did not resume"
say "2. worker step $step cancelled, job requeued: same files ($(( SECONDS - start )) s)"

# 3. Two sweeps as a job array.
start=$SECONDS
cp "$T/sweep.txtpb" "$T/one.txtpb"
cp "$T/sweep.txtpb" "$T/two.txtpb"
printf '# two sweeps\none.txtpb\n\n%s\n' "$T/two.txtpb" >"$T/sweeps.list"
job=$(submit --array=0-1 --ntasks=2 -o "$T/array-%a.out" "$root/deploy/slurm/ribo-sweeps.sbatch" \
  "$T/sweeps.list" "$T/array")
wait_job "${job}_0"
wait_job "${job}_1"
same_as_reference "$T/array/one"
same_as_reference "$T/array/two"
say "3. job array of two sweeps: same files ($(( SECONDS - start )) s)"
say "passed"
