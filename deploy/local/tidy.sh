#!/usr/bin/env bash
# clang-tidy with the checks of .clang-tidy over the project's own sources (common/, master/,
# worker/; benchmarks and tests left out), on every core. Needs a configured build (its
# compile_commands.json and generated headers): run deploy/local/setup.sh first. Prints what it
# finds and fails when it finds anything.
#   tidy.sh                 every source (about 25 CPU minutes)
#   tidy.sh --since REV     the sources changed since REV, and those beside a changed header
#   tidy.sh FILE...         these files
#   RIBO_BUILD_DIR          build directory (default: build)
# CI runs `--since` the commit in .ci/tidy-clean, at which every source passed; after a clean
# run over every source, write the commit there.
set -euo pipefail
ribo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
ribo_build=${RIBO_BUILD_DIR:-$ribo_root/build}
cd "$ribo_root"

if [[ ! -f "$ribo_build/compile_commands.json" ]]; then
  echo "tidy: $ribo_build/compile_commands.json is missing; build first (deploy/local/setup.sh)" >&2
  exit 2
fi
sources() { git ls-files 'common/*.cc' 'master/*.cc' 'worker/*.cc'; }
if [[ "${1:-}" == "--since" ]]; then
  [[ $# -eq 2 ]] || { echo "tidy: --since takes one revision" >&2; exit 2; }
  if ! git cat-file -e "$2^{commit}" 2>/dev/null; then
    echo "tidy: $2 is not in this clone's history; checking every source"
    mapfile -t files < <(sources)
  else
    changed=$(git diff --name-only "$2" -- 'common/*' 'master/*' 'worker/*')
    mapfile -t files < <(sources | while read -r f; do
      grep -qxF -e "$f" -e "${f%.cc}.h" <<<"$changed" && echo "$f"
    done)
  fi
elif [[ $# -gt 0 ]]; then
  files=("$@")
else
  mapfile -t files < <(sources)
fi
if [[ ${#files[@]} -eq 0 ]]; then
  echo "tidy: no source to check"
  exit 0
fi

report=$(mktemp)
trap 'rm -f "$report"' EXIT
started=$SECONDS
printf '%s\n' "${files[@]}" |
  xargs -P "$(nproc)" -n 1 clang-tidy -p "$ribo_build" --quiet 2>/dev/null >"$report" || true
found=$(grep -c ': warning: \|: error: ' "$report" || true)
echo "tidy: ${#files[@]} files in $((SECONDS - started)) s, $found findings"
if [[ "$found" != "0" ]]; then
  grep -A3 ': warning: \|: error: ' "$report" | head -200
  exit 1
fi
