#!/usr/bin/env bash
# The master's metrics and health for real: `ribo-master run --metrics-bind` on loopback, its
# /metrics checked by `promtool check metrics`, and scraped by a Prometheus server (Debian's
# prometheus) while a sweep runs. With the only worker stopped (kill -STOP), no generation can
# complete; Prometheus's query API must then give the run CSVs' figures: run-generations done,
# each treatment's best fitness, and evaluations at least those the CSVs record. kill -STOP of
# the master makes /healthz fail and kill -CONT heals it; /readyz answers once the sweep loaded.
# Everything listens on 127.0.0.1 and is killed on exit.
#   Usage: metrics_test.sh BUILD_DIR
set -euo pipefail
build=$(realpath "${1:?usage: metrics_test.sh BUILD_DIR}")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
master_bin=$build/master/ribo-master
worker_bin=$build/worker/ribo-worker

say() { echo "metrics_test: $*"; }
fail() { say "FAILED: $*" >&2; exit 1; }
for tool in prometheus promtool curl; do
  command -v "$tool" >/dev/null || fail "needs $tool (deploy/debian-packages.txt: prometheus, curl)"
done

T=$(mktemp -d /tmp/ribo-metrics-test-XXXXXX)
pids=()
cleanup() {
  local status=$?
  set +e
  for pid in "${pids[@]}"; do
    kill -CONT "$pid" 2>/dev/null
    kill -KILL "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  if (( status != 0 )); then
    for f in "$T"/*.log; do echo "----- $f (last 20 lines)"; tail -20 "$f"; done
  fi
  rm -rf "$T"
}
trap cleanup EXIT

# A free port on loopback, for Prometheus's own web server.
free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])'; }
wait_for() {  # wait_for SECONDS COMMAND...: until the command succeeds.
  local limit=$1; shift
  for (( i = 0; i < limit * 4; ++i )); do "$@" >/dev/null 2>&1 && return 0; sleep 0.25; done
  return 1
}

"$master_bin" run "$here/two-ribbons.txtpb" --out "$T/sweep" --quiet --bind tcp://127.0.0.1:* \
  --local-workers 0 --metrics-bind 127.0.0.1:0 --health-stale-s 2 --log-file "$T/master.log" \
  2>"$T/master-stderr.log" &
master=$!
pids+=("$master")
wait_for 20 grep -q "metrics on http" "$T/master.log" || fail "the master serves no metrics"
url=$(grep -o 'http://127\.0\.0\.1:[0-9]*' "$T/master.log" | head -1)
wait_for 20 test -s "$T/sweep/endpoint" || fail "the master does not listen for workers"
[[ "$(curl -s -o /dev/null -w '%{http_code}' "$url/readyz")" == 200 ]] || fail "/readyz is not 200"
curl -sf "$url/metrics" >"$T/metrics.txt" || fail "no /metrics"
promtool check metrics <"$T/metrics.txt" >"$T/promtool.log" 2>&1 ||
  fail "promtool check metrics: $(cat "$T/promtool.log")"
grep -q '^ribo_run_generations 40$' "$T/metrics.txt" || fail "ribo_run_generations is not 40"

prom_port=$(free_port)
cat >"$T/prometheus.yml" <<EOF
global: { scrape_interval: 1s, scrape_timeout: 1s }
scrape_configs:
  - job_name: ribo-master
    static_configs: [ { targets: ["${url#http://}"] } ]
EOF
prometheus --config.file="$T/prometheus.yml" --storage.tsdb.path="$T/tsdb" \
  --web.listen-address="127.0.0.1:$prom_port" >"$T/prometheus.log" 2>&1 &
pids+=("$!")
query() {  # query PROMQL: the first result's value, or nothing.
  curl -sf "http://127.0.0.1:$prom_port/api/v1/query" --data-urlencode "query=$1" |
    /usr/bin/python3 -c 'import json,sys; r=json.load(sys.stdin)["data"]["result"]; print(r[0]["value"][1] if r else "")'
}
scraped() { [[ -n "$(query ribo_runs)" ]]; }
wait_for 60 scraped || fail "Prometheus scraped nothing"

"$worker_bin" --connect "$(cat "$T/sweep/endpoint")" --exit-with-master \
  --metrics-bind 127.0.0.1:0 >"$T/worker.log" 2>&1 &
worker=$!
pids+=("$worker")
wait_for 20 grep -q "metrics on http" "$T/worker.log" || fail "the worker serves no metrics"
worker_url=$(grep -o 'http://127\.0\.0\.1:[0-9]*' "$T/worker.log" | head -1)
welcomed() { curl -sf "$worker_url/readyz" >/dev/null; }
wait_for 20 welcomed || fail "the worker's /readyz never said a master welcomed it"
curl -sf "$worker_url/metrics" >"$T/worker-metrics.txt" || fail "no /metrics from the worker"
promtool check metrics <"$T/worker-metrics.txt" >"$T/promtool.log" 2>&1 ||
  fail "promtool check metrics (worker): $(cat "$T/promtool.log")"
grep -q '^ribo_worker_welcomed 1$' "$T/worker-metrics.txt" || fail "ribo_worker_welcomed is not 1"
[[ "$(curl -s -o /dev/null -w '%{http_code}' "$worker_url/healthz")" == 200 ]] ||
  fail "the worker's /healthz is not 200"
written() { (( $(cat "$T"/sweep/runs/*/run-*.csv 2>/dev/null | grep -vc '^treatment,') >= 6 )); }
wait_for 60 written || fail "no generations written"
kill -STOP "$worker"
sleep 2  # A generation whose last result was in flight completes now, or never.

# The run CSVs' figures: rows (run-generations), each treatment's best, the evaluations recorded.
csv=$(/usr/bin/python3 - "$T/sweep/runs" <<'PY'
import csv, glob, os, sys
rows, evaluations, best = 0, 0, {}
for path in glob.glob(os.path.join(sys.argv[1], "*", "run-*.csv")):
    treatment = os.path.basename(os.path.dirname(path))
    records = list(csv.DictReader(open(path)))
    rows += len(records)
    if records:
        evaluations += int(records[-1]["evaluations"])
        best[treatment] = max([best.get(treatment, float("-inf"))] +
                              [float(r["best_fitness"]) for r in records])
print(rows, evaluations, " ".join(f"{t}={v!r}" for t, v in sorted(best.items())))
PY
)
read -r rows evaluations bests <<<"$csv"
caught_up() { [[ "$(query ribo_run_generations_done)" == "$rows" ]]; }
wait_for 20 caught_up ||
  fail "Prometheus has $(query ribo_run_generations_done) run-generations, the CSVs $rows"
for pair in $bests; do
  treatment=${pair%%=*}
  scraped=$(query "ribo_best_fitness{treatment=\"$treatment\"}")
  /usr/bin/python3 -c "import sys; sys.exit(abs(float('$scraped') - float('${pair#*=}')) > 1e-9)" ||
    fail "best fitness of $treatment: Prometheus $scraped, the CSVs ${pair#*=}"
done
scraped_evaluations=$(query ribo_evaluations_total)
(( ${scraped_evaluations%.*} >= evaluations )) ||
  fail "Prometheus has $scraped_evaluations evaluations, fewer than the CSVs' $evaluations"
[[ "$(query ribo_workers_connected)" == 1 ]] || fail "ribo_workers_connected is not 1"
say "Prometheus's figures are the CSVs': $rows run-generations, best $bests, $scraped_evaluations >= $evaluations evaluations"

# The worker's counters: every job it took, and a result for each but those in flight.
curl -sf -m 2 "$worker_url/healthz" >/dev/null 2>&1 && fail "a stopped worker answered /healthz"
kill -CONT "$worker"
kill -STOP "$master"  # Nothing more reaches the worker; what it has, it finishes.
sleep 3
curl -sf "$worker_url/metrics" >"$T/worker-metrics.txt" || fail "no /metrics from the worker"
kill -CONT "$master"
jobs=$(sed -n 's/^ribo_worker_jobs_total //p' "$T/worker-metrics.txt")
results=$(sed -n 's/^ribo_worker_results_total //p' "$T/worker-metrics.txt")
(( jobs >= ${scraped_evaluations%.*} - $(query ribo_cache_hits_total | sed 's/\..*//') )) ||
  fail "the worker took $jobs jobs, fewer than the master's evaluations without cache hits"
(( results <= jobs && results > 0 )) || fail "the worker sent $results results for $jobs jobs"
say "the worker: $jobs jobs, $results results"

# A master that does not turn fails its liveness probe, and heals.
kill -STOP "$master"
sleep 3
code=$(curl -s -m 2 -o /dev/null -w '%{http_code}' "$url/healthz" || true)
[[ "$code" != 200 ]] || fail "/healthz answered 200 from a stopped master"
kill -CONT "$master"
wait_for 10 curl -sf -m 1 "$url/healthz" || fail "/healthz did not heal after kill -CONT"
say "/healthz: $code while stopped, 200 after kill -CONT"

kill -CONT "$worker"
wait "$master" || fail "the sweep did not finish (exit $?)"
[[ -f "$T/sweep/summary.csv" ]] || fail "no summary.csv"
say "passed"
