#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in their own build directory and runs each on its seed
# corpus (tests/fuzz/corpus/TARGET) for a fixed number of inputs. The test command runs it with
# the default; a longer run: RIBO_FUZZ_RUNS=2000000 bash tests/fuzz/run.sh (docs/reliability.md).
#   RIBO_FUZZ_BUILD_DIR  build directory (default: build-fuzz)
#   RIBO_FUZZ_RUNS       inputs per target (default 3000)
#   RIBO_FUZZ_TARGETS    which targets (default: envelope job genome sweep)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
build=${RIBO_FUZZ_BUILD_DIR:-$root/build-fuzz}
runs=${RIBO_FUZZ_RUNS:-3000}
targets=${RIBO_FUZZ_TARGETS:-envelope job genome sweep}

CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DRIBO_FUZZ=ON -DRIBO_BUILD_TESTS=OFF -DRIBO_BUILD_BENCHMARKS=OFF \
  "-DRIBO_SANITIZE=address;undefined;fuzzer-no-link" >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" --parallel "$(nproc)" --target $(for t in $targets; do echo "ribo-fuzz-$t"; done)

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for t in $targets; do
  # New inputs go to a scratch directory; the committed seed corpus is only read.
  mkdir -p "$work/$t"
  if ! "$build/tests/fuzz/ribo-fuzz-$t" -runs="$runs" -max_len=8192 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$work/$t-" "$work/$t" "$root/tests/fuzz/corpus/$t" >"$work/$t.log" 2>&1; then
    tail -40 "$work/$t.log" >&2
    for crash in "$work/$t-"*; do
      [[ -e "$crash" ]] && cp "$crash" "$root/" && echo "fuzz: $t: input kept as $(basename "$crash")" >&2
    done
    echo "fuzz: ribo-fuzz-$t failed" >&2
    exit 1
  fi
  echo "fuzz: ribo-fuzz-$t: $(grep -E '^Done' "$work/$t.log" | tail -1), $(grep -oE 'cov: [0-9]+' "$work/$t.log" | tail -1)"
done
