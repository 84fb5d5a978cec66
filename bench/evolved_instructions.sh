#!/usr/bin/env bash
# Where the instructions of robots evolution produced go: each recorded robot evaluated under
# callgrind on its own (ribo-bench-eval --robots --instructions), beside its contact joints and
# QuickStep's constraint rows per step (--each). Prints a line per robot and the medians over
# the simulated ones: all instructions, ODE's QuickStep and collision (dCollide) inclusive, and
# QuickStep's instructions per constraint row per step, the figure that makes the cost of a
# robot its rows (docs/performance.md, "Where an evolved robot's instructions go").
#   bench/evolved_instructions.sh FILE.pb [ribo-bench-eval options for recorded robots]
# e.g. --quickstep-iterations 10, --max-contacts-per-pair 1, --sample 8 --seed 3.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bench=${RIBO_BUILD_DIR:-$root/build}/bench/ribo-bench-eval
[[ $# -ge 1 ]] || { echo "usage: evolved_instructions.sh FILE.pb [ribo-bench-eval options]" >&2; exit 2; }
command -v valgrind >/dev/null || { echo "evolved_instructions.sh: valgrind is not installed" >&2; exit 2; }
[[ -x "$bench" ]] || { echo "evolved_instructions.sh: $bench is missing; build first" >&2; exit 2; }
robots=$1
shift

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
valgrind --tool=callgrind --dump-instr=no --callgrind-out-file="$work/cg.%p" \
  "$bench" --robots "$robots" --each --instructions "$@" >"$work/each.txt" 2>"$work/valgrind.log" ||
  { cat "$work/valgrind.log" >&2; exit 1; }

# The inclusive instructions of one ODE function in a dump (0 when it was never called). The
# whole listing is read: leaving early would end callgrind_annotate with SIGPIPE.
inclusive() {
  callgrind_annotate --inclusive=yes "$1" 2>/dev/null |
    awk -v f=":$2 [" '!found && index($0, f) && $1 ~ /^[0-9,]+$/ { gsub(",", "", $1); v = $1; found = 1 }
      END { print found ? v : 0 }'
}

# Dumps in the order of the evaluations, matched with the --each lines, which come in that order.
mapfile -t lines < <(grep ' run [0-9]* individual [0-9]*: ' "$work/each.txt")
dumps=()
for i in "${!lines[@]}"; do
  dump=$(compgen -G "$work/cg.*.$((i + 1))") ||
    { echo "evolved_instructions.sh: no dump for robot $((i + 1))" >&2; exit 1; }
  dumps+=("$dump")
done
printf '%-34s %-15s %8s %9s %10s %10s %10s %12s\n' robot status contacts rows "M instr" \
  "QuickStep" "dCollide" "QS / row-step"
for i in "${!lines[@]}"; do
  line=${lines[$i]}
  name=${line%%:*}
  status=$(sed 's/^[^:]*: \([^,]*\),.*/\1/' <<<"$line")
  contacts=$(sed -n 's/.*per step \([0-9.]*\) contacts.*/\1/p' <<<"$line")
  rows=$(sed -n 's/.*, \([0-9.]*\) rows$/\1/p' <<<"$line")
  steps=$(sed -n 's/.* \([0-9]*\) steps,.*/\1/p' <<<"$line")
  total=$(awk '/^summary:/ { print $2; exit }' "${dumps[$i]}")
  quickstep=$(inclusive "${dumps[$i]}" dWorldQuickStep)
  collide=$(inclusive "${dumps[$i]}" dCollide)
  awk -v n="$name" -v s="$status" -v c="$contacts" -v r="$rows" -v t="$total" -v q="$quickstep" \
    -v d="$collide" -v steps="$steps" 'BEGIN {
      per = (r > 0 && steps > 0) ? q / (r * steps) : 0
      printf "%-34s %-15s %8.1f %9.1f %10.1f %10.1f %10.1f %12.0f\n", n, s, c, r, t / 1e6, q / 1e6, d / 1e6, per }'
done | tee "$work/table.txt"
awk '$0 !~ /fold collision/ && $0 !~ /not ok/ {
    n++; t[n] = $(NF - 3); q[n] = $(NF - 2); d[n] = $(NF - 1); p[n] = $NF; r[n] = $(NF - 4) }
  function median(a, n,   i, j, v, s) {
    for (i = 1; i <= n; i++) s[i] = a[i]
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (s[j] < s[i]) { v = s[i]; s[i] = s[j]; s[j] = v }
    return n % 2 ? s[(n + 1) / 2] : (s[n / 2] + s[n / 2 + 1]) / 2 }
  END {
    if (n == 0) { print "no robot passed the fold check"; exit }
    printf "median of %d simulated: %.1f rows/step, %.1f M instructions, QuickStep %.1f M, dCollide %.1f M, %.0f QuickStep instructions per row-step\n",
      n, median(r, n), median(t, n), median(q, n), median(d, n), median(p, n) }' "$work/table.txt"
