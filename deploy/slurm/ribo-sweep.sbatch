#!/usr/bin/env bash
# One sweep in one Slurm allocation: one task runs ribo-master, every other task a ribo-worker.
#
#   sbatch --ntasks=65 deploy/slurm/ribo-sweep.sbatch SWEEP_FILE OUT_DIR
#
# OUT_DIR must be on a filesystem every node sees (the master writes its endpoint there, and the
# keys are kept there). The first start runs the sweep, every later one resumes it from its
# checkpoints: a job requeued by Slurm (node failure, preemption, `scontrol requeue`), a job
# that requeues itself near its time limit, or the same command submitted again. A worker step
# that ends while the master runs (a node lost, `scancel JOB.STEP`) is started again.
#
# Environment (all optional):
#   RIBO_ROOT         the checkout (default: the directory sbatch was run from)
#   RIBO_BIN          directory holding ribo-master and ribo-worker (installed), or
#   RIBO_BUILD        a build tree (default: RIBO_ROOT/build), else PATH
#   RIBO_KEYS         directory of master.key/.pub and worker.key/.pub (default:
#                     OUT_DIR/state/keys, made on the first start)
#   RIBO_PORT         the master's TCP port (default: any free one; workers read it from
#                     OUT_DIR/endpoint)
#   RIBO_MASTER_HOST  the name or address workers connect to (default: the master node's
#                     hostname)
#   RIBO_MASTER_ARGS, RIBO_WORKER_ARGS  extra options, e.g. RIBO_MASTER_ARGS="--max-active-runs 128"
#
#SBATCH --job-name=ribo-sweep
#SBATCH --ntasks=9
#SBATCH --cpus-per-task=1
#SBATCH --time=24:00:00
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --signal=B:USR1@300
#SBATCH --output=ribo-sweep-%j.out
set -uo pipefail

log() { echo "$(date '+%F %T') ribo-sweep[${SLURM_JOB_ID:-?}]: $*"; }
die() { log "$*" >&2; exit 2; }

[[ $# -eq 2 ]] || die "usage: sbatch [options] ribo-sweep.sbatch SWEEP_FILE OUT_DIR"
[[ -n "${SLURM_JOB_ID:-}" ]] || die "run me with sbatch"
ntasks=${SLURM_NTASKS:-1}
(( ntasks >= 2 )) || die "needs --ntasks of 2 or more: one master, the rest workers"
sweep=$(realpath -m "$1")
out=$(realpath -m "$2")
root=${RIBO_ROOT:-${SLURM_SUBMIT_DIR:-$PWD}}
find_binary() {  # NAME SUBDIR: RIBO_BIN/NAME, the build tree's, or PATH's.
  local candidate
  for candidate in ${RIBO_BIN:+"$RIBO_BIN/$1"} "${RIBO_BUILD:-$root/build}/$2/$1"; do
    [[ -x "$candidate" ]] && { echo "$candidate"; return; }
  done
  command -v "$1" || die "no $1: set RIBO_BIN"
}
master_bin=$(find_binary ribo-master master) || exit 2
worker_bin=$(find_binary ribo-worker worker) || exit 2

# Keys: the master admits only workers holding worker.key; made once, kept with the sweep.
keys=${RIBO_KEYS:-$out/state/keys}
mkdir -p "$keys" && chmod 700 "$keys" || die "cannot create $keys"
for who in master worker; do
  if [[ ! -f "$keys/$who.key" ]]; then
    "$master_bin" keygen --out "$keys/$who" >/dev/null || die "cannot write keys in $keys"
  fi
done

if [[ -f "$out/summary.csv" ]]; then
  log "$out is complete (summary.csv); nothing to do"
  exit 0
fi
[[ -f "$sweep" ]] || die "no sweep file $sweep"
# The first start runs the sweep; a requeued one resumes it (the master checks it is the same).
command=(run "$sweep" --out "$out" --resume-if-exists)
log "running $sweep into $out (restart ${SLURM_RESTART_COUNT:-0})"
# shellcheck disable=SC2206
master_args=(--bind "tcp://0.0.0.0:${RIBO_PORT:-*}" --curve-secret "$keys/master.key"
  --authorized-keys "$keys/worker.pub" --quiet --log-file "$out/state/master-${SLURM_JOB_ID}.log"
  ${RIBO_MASTER_ARGS:-})
# shellcheck disable=SC2206
worker_args=(--curve-secret "$keys/worker.key" --master-key "$keys/master.pub" --exit-with-master
  ${RIBO_WORKER_ARGS:-})

# The master: one task on this (the first) node. The endpoint of a previous master is stale.
rm -f "$out/endpoint"
srun --ntasks=1 --nodes=1 --nodelist="${SLURMD_NODENAME:-$(hostname -s)}" --exact --mpi=none \
  --job-name=ribo-master "$master_bin" "${command[@]}" "${master_args[@]}" &
master_pid=$!
requeue=0
stop_master() { kill -TERM "$master_pid" 2>/dev/null; }
on_time_limit() { log "time limit near: stopping the master and requeueing"; requeue=1; stop_master; }
trap on_time_limit USR1
trap 'log "terminated: stopping the master"; stop_master' TERM INT

for (( i = 0; i < 600; ++i )); do
  [[ -s "$out/endpoint" ]] && break
  kill -0 "$master_pid" 2>/dev/null || break
  sleep 0.5
done
if [[ ! -s "$out/endpoint" ]]; then
  wait "$master_pid"
  die "the master did not start (exit $?); see $out/state/master-${SLURM_JOB_ID}.log"
fi
port=$(sed -n 's#^tcp://.*:\([0-9][0-9]*\)$#\1#p' "$out/endpoint")
endpoint="tcp://${RIBO_MASTER_HOST:-$(hostname)}:$port"
log "master listening on $(cat "$out/endpoint"); workers connect to $endpoint"

# The workers: the other tasks, one step, started again whenever it ends before the master.
worker_pid=0
start_workers() {
  srun --ntasks=$(( ntasks - 1 )) --exact --mpi=none --kill-on-bad-exit=0 --job-name=ribo-worker \
    "$worker_bin" --connect "$endpoint" "${worker_args[@]}" &
  worker_pid=$!
}
start_workers
while kill -0 "$master_pid" 2>/dev/null; do
  if ! kill -0 "$worker_pid" 2>/dev/null; then
    wait "$worker_pid"
    status=$?
    kill -0 "$master_pid" 2>/dev/null || break
    log "the worker step ended (exit $status) while the master runs; starting another worker step"
    sleep 2
    start_workers
  fi
  sleep 1
done
wait "$master_pid"
master_status=$?
# Workers leave on the master's goodbye; after a failure or a stop they are ended here.
for (( i = 0; i < 20; ++i )); do kill -0 "$worker_pid" 2>/dev/null || break; sleep 0.5; done
kill -TERM "$worker_pid" 2>/dev/null
wait "$worker_pid" 2>/dev/null

case $master_status in
  0) log "sweep done: $out/summary.csv" ;;
  130|143)  # Stopped by SIGINT or SIGTERM: the checkpoints are written.
    if (( requeue )); then
      log "requeueing; the next start resumes from the checkpoints"
      scontrol requeue "$SLURM_JOB_ID"
    else
      log "stopped; submit the same command again to resume"
    fi ;;
  *) log "the master failed (exit $master_status); see $out/state/master-${SLURM_JOB_ID}.log" ;;
esac
exit "$master_status"
