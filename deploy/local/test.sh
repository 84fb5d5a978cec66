#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs every test (unit, integration,
# multiprocess). CI runs exactly this (.ci/run). Extra arguments go to ctest, e.g. -L unit.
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

ctest --test-dir "$ribo_build" --output-on-failure --parallel "$(nproc)" "$@"
