#!/usr/bin/env bash
# The main job: installs what is missing, builds, and evaluates example robots with a local
# worker, printing one JSON result per robot.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

worker="$ribo_build/worker/ribo-worker"
example="$ribo_root/deploy/examples/symmetric-legs.txtpb"
straight=$(printf '.%.0s' $(seq 60))
echo "== The example CPPN on a 60-segment ribbon, motors every 10, 15 and 30 segments"
for spacing in 10 15 30; do
  "$worker" eval "$example" --segments 60 --spacing "$spacing"
done
echo "== A straight ribbon (5 motors), and a design that folds back across two motors"
"$worker" eval --spacing 10 --folds "$straight" --folds "...........LLLL......LL....................................."
echo "== The same design with the collision rule off (paper, Fig. 7)"
"$worker" eval --spacing 10 --no-collisions --folds "...........LLLL......LL....................................."
