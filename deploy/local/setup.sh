#!/usr/bin/env bash
# Installs the Debian packages the project needs (only those missing), then configures and
# builds it. Sourced by run.sh and test.sh; safe to run on its own.
#   RIBO_BUILD_DIR   build directory (default: build)
#   RIBO_CMAKE_ARGS  extra CMake arguments
set -euo pipefail
ribo_root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
ribo_build=${RIBO_BUILD_DIR:-$ribo_root/build}

ribo_install_packages() {
  local missing=()
  local pkg _part
  while read -r pkg _part; do
    [[ -z "$pkg" || "$pkg" == \#* ]] && continue
    # Some builds of nodejs (NodeSource's, say) bring their own npm, which Debian's would clash with.
    [[ "$pkg" == npm ]] && command -v npm >/dev/null && continue
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done <"$ribo_root/deploy/debian-packages.txt"
  [[ ${#missing[@]} -eq 0 ]] && return 0
  echo "setup: installing ${missing[*]}"
  local sudo=()
  [[ $(id -u) -ne 0 ]] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

ribo_build() {
  local args=(-G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo)
  [[ "${CI:-}" == "true" ]] && args+=(-DRIBO_WERROR=ON)
  # shellcheck disable=SC2206
  args+=(${RIBO_CMAKE_ARGS:-})
  cmake -S "$ribo_root" -B "$ribo_build" "${args[@]}" >/dev/null
  cmake --build "$ribo_build" --parallel "$(nproc)"
}

ribo_install_packages
ribo_build
