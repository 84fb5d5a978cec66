#!/usr/bin/env bash
# Network faults between machines, played on one: a master and two workers in three network
# namespaces joined by veth links (10.77.1.0/24 to the first worker, 10.77.2.0/24 to the
# second), with CURVE keys. The first worker's link gets tc netem delay and loss (a tbf rate
# limit where the kernel has no netem), then goes down
# for longer than the heartbeat timeout and comes up again. The sweep must finish with the files
# of a reference run on loopback, bit for bit, and the worker must rejoin. The namespaces and
# every process are removed on exit. Needs root (ip netns); skipped (exit 77) without it.
#   Usage: netns_test.sh BUILD_DIR
set -euo pipefail
build=$(realpath "${1:?usage: netns_test.sh BUILD_DIR}")
master_bin=$build/master/ribo-master
worker_bin=$build/worker/ribo-worker

say() { echo "netns_test: $*"; }
fail() { say "FAILED: $*" >&2; exit 1; }

suffix=$$
ns_m=ribo-m-$suffix
ns_1=ribo-w1-$suffix
ns_2=ribo-w2-$suffix
if [[ $(id -u) -ne 0 ]] || ! ip netns add "$ns_m" 2>/dev/null; then
  say "skipped: needs root and ip netns"
  exit 77
fi
T=$(mktemp -d /tmp/ribo-netns-test-XXXXXX)
pids=()
cleanup() {
  local status=$?
  set +e
  trap - EXIT
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null; done
  for ns in "$ns_m" "$ns_1" "$ns_2"; do
    ip netns pids "$ns" 2>/dev/null | xargs -r kill -KILL 2>/dev/null
    ip netns del "$ns" 2>/dev/null
  done
  if (( status != 0 )); then
    for f in "$T"/*.log; do
      [[ -f "$f" ]] || continue
      echo "----- $f (last 30 lines)"
      tail -30 "$f"
    done
  fi
  rm -rf "$T"
  exit "$status"
}
trap cleanup EXIT

# Three hosts and two links.
ip netns add "$ns_1"
ip netns add "$ns_2"
for i in 1 2; do
  ns_w=ribo-w$i-$suffix
  ip link add "rm$i-$suffix" type veth peer name "rw$i-$suffix"
  ip link set "rm$i-$suffix" netns "$ns_m"
  ip link set "rw$i-$suffix" netns "$ns_w"
  ip -n "$ns_m" addr add "10.77.$i.1/24" dev "rm$i-$suffix"
  ip -n "$ns_w" addr add "10.77.$i.2/24" dev "rw$i-$suffix"
  ip -n "$ns_m" link set "rm$i-$suffix" up
  ip -n "$ns_w" link set "rw$i-$suffix" up
  ip -n "$ns_w" link set lo up
done
ip -n "$ns_m" link set lo up

cat >"$T/sweep.txtpb" <<'EOF'
name: "netns"
base_seed: 11
generations: 20
runs_per_treatment: 2
defaults { simulation { steps: 600 } neat { population_size: 16 } }
treatment { name: "a" ribbon { segments: 60 motor_spacing: 10 } }
treatment { name: "b" ribbon { segments: 60 motor_spacing: 30 } }
EOF

say "the reference, on loopback"
"$master_bin" run "$T/sweep.txtpb" --out "$T/reference" --local-workers 2 --quiet \
  >"$T/reference.log" 2>&1 || fail "the reference run failed"

"$master_bin" keygen --out "$T/master" >/dev/null
"$master_bin" keygen --out "$T/workers" >/dev/null
ip netns exec "$ns_m" "$master_bin" run "$T/sweep.txtpb" --out "$T/out" --quiet \
  --bind "tcp://0.0.0.0:5555" --curve-secret "$T/master.key" --authorized-keys "$T/workers.pub" \
  --heartbeat-s 0.3 --job-deadline-s 5 >"$T/master.log" 2>&1 &
master_pid=$!
pids+=("$master_pid")
for _ in $(seq 100); do [[ -f "$T/out/endpoint" ]] && break; sleep 0.1; done
[[ -f "$T/out/endpoint" ]] || fail "the master wrote no endpoint"
for i in 1 2; do
  ip netns exec "ribo-w$i-$suffix" "$worker_bin" --connect "tcp://10.77.$i.1:5555" \
    --curve-secret "$T/workers.key" --master-key "$T/master.pub" >"$T/worker$i.log" 2>&1 &
  pids+=("$!")
  disown "$!"  # Killed at the end; no job report.
done

# A slow, lossy link to the first worker, then no link at all for 3 s (ten heartbeats). Kernels
# without netem (some VMs) get a token bucket instead: a slow link whose small queue drops.
sleep 1
if ip netns exec "$ns_1" tc qdisc add dev "rw1-$suffix" root netem delay 40ms 10ms loss 5% \
    2>/dev/null; then
  shaped="netem delay 40 ms +-10 ms and 5% loss"
else
  ip netns exec "$ns_1" tc qdisc add dev "rw1-$suffix" root tbf rate 256kbit burst 4kb limit 8kb
  shaped="tbf at 256 kbit/s with an 8 KB queue (this kernel has no netem)"
fi
sleep 2
ip -n "$ns_1" link set "rw1-$suffix" down
sleep 3
ip -n "$ns_1" link set "rw1-$suffix" up
say "link of worker 1: $shaped, then down for 3 s, and up again"

for _ in $(seq 600); do kill -0 "$master_pid" 2>/dev/null || break; sleep 0.5; done
kill -0 "$master_pid" 2>/dev/null && fail "the sweep did not finish in 300 s"
wait "$master_pid" || fail "the master failed"
diff -r -x state -x endpoint -x "results.sqlite*" "$T/reference" "$T/out" >"$T/diff.log" ||
  fail "the files differ from the reference: $(head -c 2000 "$T/diff.log")"
joined=$(grep -c "joined" "$T/master.log" || true)
grep -q "fell silent" "$T/master.log" || fail "the master never lost worker 1"
(( joined >= 3 )) || fail "worker 1 did not rejoin ($joined hellos)"
say "passed: same files as the reference; worker 1 was lost and rejoined ($joined hellos)"
