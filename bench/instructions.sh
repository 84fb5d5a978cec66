#!/usr/bin/env bash
# Instructions per evaluation, which do not depend on how busy the machine is, next to the
# milliseconds of the same evaluations run natively. For every configuration it runs
# ribo-bench-eval twice on the same seeded random patterns: once under callgrind, which counts
# each marked evaluation on its own, and once natively for the time.
#   bench/instructions.sh [--engine fast|reference] [--patterns N] [--config SxK ...]
#                                [--quickstep-iterations N]
# Defaults: fast, 15 patterns, the four configurations of the targets (60x30 150x30 300x30
# 300x10). Rejected designs (random CPPNs that the fold check discards) are counted too.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bench=${RIBO_BUILD_DIR:-$root/build}/bench/ribo-bench-eval
engine=fast
patterns=15
configs=()
extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --engine) engine=$2; shift 2 ;;
    --patterns) patterns=$2; shift 2 ;;
    --config) configs+=("$2"); shift 2 ;;
    --quickstep-iterations) extra+=("$1" "$2"); shift 2 ;;
    *) echo "instructions.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ ${#configs[@]} -gt 0 ]] || configs=(60x30 150x30 300x30 300x10)
command -v valgrind >/dev/null || { echo "instructions.sh: valgrind is not installed" >&2; exit 2; }
[[ -x "$bench" ]] || { echo "instructions.sh: $bench is missing; build first" >&2; exit 2; }

# The authors' 2013 simulator, counted the same way, and the targets (a fifth of it, rounded as
# the issue states them); million instructions per passing evaluation.
declare -A anchor=([60x30]=700 [150x30]=1730 [300x30]=3620 [300x10]=4360)
declare -A target=([60x30]=140 [150x30]=350 [300x30]=720 [300x10]=870)

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '%-7s %-9s %11s %9s %9s %11s %12s %12s\n' config engine "M instr" anchor target "ms" \
  "eval/s/core" "reject M"
for config in "${configs[@]}"; do
  args=(--engine "$engine" --patterns "$patterns" --config "$config" --rejected "${extra[@]}")
  valgrind --tool=callgrind --dump-instr=no --callgrind-out-file="$work/cg.$config.%p" \
    "$bench" "${args[@]}" --instructions >/dev/null 2>"$work/valgrind.$config.log" ||
    { cat "$work/valgrind.$config.log" >&2; exit 1; }
  native=$("$bench" "${args[@]}")
  # Each dump names its trigger ("Client Request: ribo pass 60x30") and its total.
  median() {
    local kind=$1
    for f in "$work"/cg."$config".*; do
      if grep -q "^desc: Trigger: Client Request: ribo $kind $config\$" "$f"; then
        awk '/^(summary|totals):/ { print $2; exit }' "$f"
      fi
    done | sort -n | awk '{ v[NR] = $1 } END { if (NR == 0) { print "-"; exit }
      m = NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2; printf "%.1f", m / 1e6 }'
  }
  pass=$(median pass)
  reject=$(median reject)
  ms=$(sed -n 's/.*passing: n= *[0-9]* median *\([0-9.]*\) ms.*/\1/p' <<<"$native")
  rate=$(awk -v ms="$ms" 'BEGIN { printf "%.1f", 1000 / ms }')
  a=${anchor[$config]:-}
  printf '%-7s %-9s %11s %9s %9s %11s %12s %12s\n' "$config" "$engine" "$pass" "${a:--}" \
    "${target[$config]:--}" "$ms" "$rate" "$reject"
done
