#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs every test (unit, integration,
# multiprocess) and a short run of each fuzz target. CI runs exactly this (.ci/run). Extra
# arguments go to ctest, e.g. -L unit (the fuzz targets are then left out).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

if [[ "${CI:-}" == "true" ]]; then
  # Formatting is part of the build in CI: files that clang-format would change fail it.
  unformatted=$(cd "$ribo_root" && git ls-files '*.cc' '*.h' | xargs clang-format --dry-run 2>&1 | grep -c 'warning:' || true)
  if [[ "$unformatted" != "0" ]]; then
    (cd "$ribo_root" && git ls-files '*.cc' '*.h' | xargs clang-format --dry-run 2>&1 | head -20)
    echo "test: $unformatted formatting differences; run clang-format -i on the files above" >&2
    exit 1
  fi
fi

if [[ "${CI:-}" == "true" ]]; then
  # So are clang-tidy's checks (.clang-tidy): on the sources changed since every one passed.
  bash "$ribo_root/deploy/local/tidy.sh" --since "$(cat "$ribo_root/.ci/tidy-clean")"
fi

ctest --test-dir "$ribo_build" --output-on-failure --parallel "$(nproc)" "$@"

# The whole suite (no ctest arguments) also runs each fuzz target for a few thousand inputs, in
# a clang build of its own (tests/fuzz/run.sh).
if [[ $# -eq 0 ]]; then
  RIBO_FUZZ_BUILD_DIR=${RIBO_FUZZ_BUILD_DIR:-$ribo_root/build-fuzz} bash "$ribo_root/tests/fuzz/run.sh"
fi
