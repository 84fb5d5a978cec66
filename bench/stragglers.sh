#!/usr/bin/env bash
# What a straggling worker costs a sweep, with and without backup copies: the sweep runs with two
# honest local workers and a third started beside them that is honest, ten times slower
# (--test-slowdown 10) or never answers (--test-stall), each with --backup-after A (the default
# 2, or what is given) and 0 (no backups). Prints each wall time, its ratio to the honest run
# with the same setting, the jobs sent twice (backups, and resends after a deadline), and
# whether every run wrote the honest run's files.
#   bench/stragglers.sh [SWEEP] [A] [DEADLINE_S]   (quick.txtpb, 2, 120)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${RIBO_BUILD_DIR:-$root/build}
master=$build/master/ribo-master
worker=$build/worker/ribo-worker
sweep=${1:-$root/deploy/sweeps/quick.txtpb}
after=${2:-2}
deadline=${3:-120}
work=$(mktemp -d)
trap 'kill $(jobs -p) 2>/dev/null || true; rm -rf "$work"' EXIT

run() {  # run NAME BACKUP_AFTER THIRD_WORKER_FLAGS...
  local name=$1 backup=$2
  shift 2
  local out=$work/$name start end
  start=$(date +%s.%N)
  "$master" run "$sweep" --out "$out" --quiet --log-file "$work/$name.log" --log-level info \
    --local-workers 2 --bind 'tcp://127.0.0.1:*' --backup-after "$backup" \
    --job-deadline-s "$deadline" 2>/dev/null &
  local pid=$!
  while [[ ! -s $out/endpoint ]]; do
    kill -0 "$pid" 2>/dev/null || { echo "stragglers: the master of $name exited; see $work/$name.log" >&2; exit 1; }
    sleep 0.05
  done
  "$worker" --connect "$(head -1 "$out/endpoint")" --exit-with-master --log-level warn "$@" &
  wait "$pid"
  end=$(date +%s.%N)
  awk -v a="$end" -v b="$start" 'BEGIN { printf "%.1f", a - b }'
}

counts() {  # The master's last line: backups, backups won, resent.
  grep -o 'resent [0-9]*' "$work/$1.log" | tail -1
  grep -o 'backups [0-9]* (won [0-9]*)' "$work/$1.log" | tail -1
}

printf '%-22s %8s %7s  %s\n' "third worker" "wall s" "ratio" "jobs sent twice"
for backup in "$after" 0; do
  honest=$(run "honest-$backup" "$backup")
  for kind in honest slow stall; do
    case $kind in
      honest) seconds=$honest ;;
      slow) seconds=$(run "slow-$backup" "$backup" --test-slowdown 10) ;;
      stall) seconds=$(run "stall-$backup" "$backup" --test-stall) ;;
    esac
    same=yes
    diff -r -x state -x endpoint -x sweep.txtpb "$work/honest-$after" "$work/$kind-$backup" \
      >/dev/null || same=NO
    printf '%-22s %8s %7.2f  %s; same files: %s\n' "$kind, backup-after $backup" "$seconds" \
      "$(awk -v a="$seconds" -v b="$honest" 'BEGIN { print a / b }')" \
      "$(counts "$kind-$backup" | paste -sd ' ')" "$same"
  done
done
