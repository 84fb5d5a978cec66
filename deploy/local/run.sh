#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the quick sweep with one local
# worker per core, into out/quick (or the directory given; run again, it resumes or, when done,
# only reports). Prints the directory and the summary at the end, and writes the sweep's report
# (DIR/report/index.html): the README's next commands use out/quick as well.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"

out=${1:-$ribo_root/out/quick}
"$ribo_build/master/ribo-master" run "$ribo_root/deploy/sweeps/quick.txtpb" --out "$out" \
  --resume-if-exists --log-file "$out.log"
echo "== the sweep's directory: $out"
echo "== $out/summary.csv"
column -s, -t <"$out/summary.csv" 2>/dev/null || cat "$out/summary.csv"
"$ribo_build/master/ribo-master" report "$out" 2>>"$out.log" | sed 's/^/== report: /'
