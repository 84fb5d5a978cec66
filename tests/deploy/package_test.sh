#!/usr/bin/env bash
# The Debian package as a user gets it: cpack makes the .deb from the build's install rules into
# a temp dir; its Depends must name the package of every library the installed programs link
# (readelf -d, dpkg -S); it is unpacked with dpkg -x into a scratch root, and the installed
# programs run from there: ribo-worker --version and eval, a tiny sweep by ribo-master run with
# one local worker, and ribo-master report on it. The master finds ribo-worker, the report's
# viewer and the claims file beside itself, so the report succeeding means the package holds
# them where it looks. Everything is removed on exit. Skipped (exit 77) without cpack or
# dpkg-deb.   Usage: package_test.sh BUILD_DIR [CPACK]
set -euo pipefail
build=$(realpath "${1:?usage: package_test.sh BUILD_DIR [CPACK]}")
cpack=${2:-$(command -v cpack || true)}
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)

say() { echo "package_test: $*"; }
fail() { say "FAILED: $*" >&2; exit 1; }

if [[ -z "$cpack" || ! -x "$cpack" ]] || ! command -v dpkg-deb >/dev/null; then
  say "skipped: needs cpack and dpkg-deb"
  exit 77
fi
for tool in readelf ldd dpkg; do command -v "$tool" >/dev/null || fail "needs $tool"; done
[[ -f "$build/CPackConfig.cmake" ]] || fail "$build has no CPackConfig.cmake (configure it again)"

T=$(mktemp -d /tmp/ribo-package-test-XXXXXX)
cleanup() {
  local status=$?
  set +e
  trap - EXIT
  if (( status != 0 )); then
    for f in "$T"/*.log "$T"/sweep/report/*.log; do
      [[ -f "$f" ]] || continue
      echo "----- $f (last 30 lines)"
      tail -n 30 "$f"
    done
  fi
  rm -rf "$T"
  exit "$status"
}
trap cleanup EXIT
trap 'exit 143' TERM
trap 'exit 130' INT
start=$SECONDS

# 1. The package, from what the build installs.
(cd "$build" && "$cpack" -G DEB -B "$T/pkg") >"$T/cpack.log" 2>&1 || fail "cpack failed"
debs=("$T"/pkg/*.deb)
(( ${#debs[@]} == 1 )) && [[ -f "${debs[0]}" ]] || fail "cpack made no single .deb: ${debs[*]}"
deb=${debs[0]}
[[ "$(dpkg-deb -f "$deb" Package)" == ribo ]] || fail "the package is not named ribo"
dpkg -x "$deb" "$T/root" || fail "dpkg -x failed"
bin=$T/root/usr/bin
for f in bin/ribo-master bin/ribo-worker share/ribo/report-viewer.js \
    share/ribo/claims/ribosomal-robots.txtpb; do
  [[ -f "$T/root/usr/$f" ]] || fail "the package has no /usr/$f: $(dpkg-deb -c "$deb")"
done
ls "$T"/root/usr/share/ribo/sweeps/quick.txtpb >/dev/null || fail "no sweep files in share/ribo"
say "1. $(basename "$deb"): $(du -k "$deb" | cut -f1) KiB ($(( SECONDS - start )) s)"

# 2. Depends names the package of each library the programs link, and the version is theirs.
depends=$(dpkg-deb -f "$deb" Depends)
declare -A listed=()
IFS=',|' read -ra alternatives <<<"$depends"
for dep in "${alternatives[@]}"; do
  read -r name _ <<<"$dep"
  [[ -n "$name" ]] && listed[$name]=1
done
declare -A path_of=() linked_by=()
for program in "$bin/ribo-master" "$bin/ribo-worker"; do
  libraries=$(ldd "$program")
  for soname in $(readelf -d "$program" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
    path=$(awk -v so="$soname" '$1 == so && $2 == "=>" {print $3}' <<<"$libraries")
    [[ -n "$path" ]] || fail "$(basename "$program"): $soname is not found here"
    path_of[$soname]=$path
    linked_by[$soname]=$(basename "$program")
  done
done
(( ${#path_of[@]} > 0 )) || fail "readelf found no libraries the programs link"
# Their packages, in one dpkg -S (a path may be known with or without /usr, or as its target).
candidates=()
for path in "${path_of[@]}"; do candidates+=("$path" "$(realpath "$path")" "/usr$path"); done
declare -A owner_of=()
while IFS= read -r line; do
  owner=${line%%: *}
  owner_of[${line#*: }]=${owner%%:*}
done < <(dpkg -S "${candidates[@]}" 2>/dev/null | grep -v '^diversion' || true)
for soname in "${!path_of[@]}"; do
  path=${path_of[$soname]}
  owner=""
  for candidate in "$path" "$(realpath "$path")" "/usr$path"; do
    owner=${owner_of[$candidate]:-}
    [[ -n "$owner" ]] && break
  done
  [[ -n "$owner" ]] || fail "$soname ($path) belongs to no Debian package"
  [[ -n "${listed[$owner]:-}" ]] ||
    fail "${linked_by[$soname]} links $soname of $owner, which Depends does not name: $depends"
done
[[ "$(dpkg-deb -f "$deb" Recommends)" == *gnuplot-nox* ]] || fail "gnuplot-nox is not recommended"
[[ "$(dpkg-deb -f "$deb" Recommends)" == *ffmpeg* ]] || fail "ffmpeg (for the videos) is not recommended"
version=$(dpkg-deb -f "$deb" Version)
"$bin/ribo-worker" --version >"$T/version.log" 2>&1 || fail "ribo-worker --version failed"
[[ "$(cat "$T/version.log")" == "ribo-worker $version (protocol "* ]] ||
  fail "ribo-worker --version says '$(cat "$T/version.log")', the package $version"
say "2. Depends: $depends"

# 3. The installed worker evaluates a robot.
"$bin/ribo-worker" eval "$root/deploy/examples/symmetric-legs.txtpb" --segments 60 --spacing 10 \
  >"$T/eval.json" 2>"$T/eval.log" || fail "ribo-worker eval failed"
grep -q '"fitness"' "$T/eval.json" || fail "ribo-worker eval printed no fitness: $(cat "$T/eval.json")"
say "3. ribo-worker eval: $(head -c 200 "$T/eval.json")"

# 4. A tiny sweep with the installed master and one local worker (the one beside it), and its
# report with the default claims, viewer and replay.
cat >"$T/sweep.txtpb" <<'SWEEP'
name: "package"
base_seed: 3
generations: 2
runs_per_treatment: 1
defaults { simulation { steps: 300 } neat { population_size: 8 } }
treatment { name: "60x30" ribbon { segments: 60 motor_spacing: 30 } }
SWEEP
sweep_start=$SECONDS
# A PATH of gnuplot alone, so that no other ribo-worker can stand in for the one beside the master.
gnuplot=$(command -v gnuplot) || fail "needs gnuplot (gnuplot-nox) for the report"
mkdir "$T/path"
ln -s "$gnuplot" "$T/path/gnuplot"
env PATH="$T/path" "$bin/ribo-master" run "$T/sweep.txtpb" --out "$T/sweep" \
  --local-workers 1 --quiet >"$T/run.log" 2>&1 || fail "ribo-master run failed"
[[ -f "$T/sweep/summary.csv" ]] || fail "the sweep wrote no summary.csv"
env PATH="$T/path" "$bin/ribo-master" report "$T/sweep" \
  >"$T/report.out" 2>"$T/report.log" || fail "ribo-master report failed"
[[ -s "$T/sweep/report/index.html" ]] || fail "the report has no index.html"
[[ -f "$T/sweep/report/claims.csv" ]] || fail "the report checked no claims"
[[ -f "$T/sweep/report/replay.json" ]] || fail "the report has no replay"
say "4. ribo-master run and report: $(cat "$T/report.out") ($(( SECONDS - sweep_start )) s)"
say "passed ($(( SECONDS - start )) s)"
