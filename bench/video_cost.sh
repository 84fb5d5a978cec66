#!/usr/bin/env bash
# What a video of a replay costs: the seconds of `ribo-worker replay --video` per second of
# video, for the report's two kinds (the 640x360 MP4 at real time, the 240x180 GIF thumbnail at
# three times the speed from a still camera), split into the raster's share (ffmpeg replaced by
# a sink that discards the frames) and the rest, and the size of each file. Medians of N runs.
#   bench/video_cost.sh [--runs N] [--terrain FLAT|ROUGH]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
worker=${RIBO_BUILD_DIR:-$root/build}/worker/ribo-worker
runs=5
terrain=FLAT
while [[ $# -gt 0 ]]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --terrain) terrain=$2; shift 2 ;;
    *) echo "video_cost.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[[ -x "$worker" ]] || { echo "video_cost.sh: $worker is missing; build first" >&2; exit 2; }
command -v ffmpeg >/dev/null || { echo "video_cost.sh: ffmpeg is not installed" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# A sink in ffmpeg's place: reads every frame, writes an empty file where ffmpeg would.
printf '#!/bin/sh\nfor a; do last=$a; done\ncat >/dev/null\n: >"$last"\n' >"$work/sink"
chmod +x "$work/sink"

# The tutorial's walker (docs/guide/tutorial.md): 60 segments, a motor every 10, 1,500 steps (15 simulated seconds).
robot=(--spacing 10 --folds "...U...D.......L.........U.......R...........D.............."
       --terrain "$terrain")
[[ "$terrain" == ROUGH ]] && robot+=(--rough-amplitude-m 0.05)
mp4=(--video-size 640x360 --video-fps 25 --video-speed 1)
gif=(--video-size 240x180 --video-fps 10 --video-speed 3 --video-camera still)

median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
seconds() {  # seconds of one command
  local start end
  start=$(date +%s.%N)
  "$@" >/dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}
measure() {  # label, video seconds, file, settings...
  local label=$1 length=$2 file=$3
  shift 3
  local full=() raster=()
  for _ in $(seq "$runs"); do
    full+=("$(seconds "$worker" replay "${robot[@]}" "$@" --video "$work/$file")")
    raster+=("$(RIBO_FFMPEG=$work/sink seconds "$worker" replay "${robot[@]}" "$@" --video "$work/x-$file")")
  done
  local f r
  f=$(printf '%s\n' "${full[@]}" | median)
  r=$(printf '%s\n' "${raster[@]}" | median)
  awk -v label="$label" -v secs="$length" -v f="$f" -v r="$r" -v kb="$(( $(stat -c %s "$work/$file") / 1024 ))" \
    'BEGIN { printf "| %s | %s s | %.2f s | %.3f | %.3f | %s KB |\n", label, secs, f, f / secs, r / secs, kb }' 
}
json=()
for _ in $(seq "$runs"); do json+=("$(seconds "$worker" replay "${robot[@]}" --out "$work/walk.json")"); done
echo "terrain $terrain; $runs runs each; the replay without a video: $(printf '%s\n' "${json[@]}" | median) s"
echo "| video | length | seconds | seconds per video second | of which the raster | file |"
echo "| --- | --- | --- | --- | --- | --- |"
measure "MP4 640x360, 25 fps, real time" 15 walk.mp4 "${mp4[@]}"
measure "GIF 240x180, 10 fps, 3x, still camera" 5 walk.gif "${gif[@]}"
