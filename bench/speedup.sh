#!/usr/bin/env bash
# The speed-up of N local workers over 1 on a sweep: runs it with 1 and with N workers, checks
# that both wrote the same files, and prints the wall times and their ratio.
#   bench/speedup.sh [SWEEP] [N]     (defaults: deploy/sweeps/quick.txtpb, 2)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
master=${RIBO_BUILD_DIR:-$root/build}/master/ribo-master
sweep=${1:-$root/deploy/sweeps/quick.txtpb}
n=${2:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
declare -A seconds
for workers in 1 "$n"; do
  start=$(date +%s.%N)
  "$master" run "$sweep" --out "$work/w$workers" --quiet --log-level warn --local-workers "$workers"
  seconds[$workers]=$(awk -v a="$(date +%s.%N)" -v b="$start" 'BEGIN { print a - b }')
  printf '%2d worker(s): %6.1f s\n' "$workers" "${seconds[$workers]}"
done
diff -r -x state -x endpoint "$work/w1" "$work/w$n" >/dev/null && echo "same files: yes" || echo "same files: NO"
printf 'speed-up of %d workers over 1: %.2f\n' "$n" "$(awk -v a="${seconds[1]}" -v b="${seconds[$n]}" 'BEGIN { print a / b }')"
