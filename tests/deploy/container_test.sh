#!/usr/bin/env bash
# The container images and the Kubernetes manifests, run for real with podman:
#   1. both images built with deploy/container/Dockerfile as documented (the worker target too);
#   2. a sweep with the master in one container and two workers in two others on a podman
#      network of the test's own, CURVE keys mounted as files; one worker container is killed
#      mid-sweep and another started; the output is a reference run's on the host, bit for bit;
#   3. the report written inside a container, read from the host's volume;
#   4. deploy/k8s/ribo.yaml through `podman kube play`: podman 4 runs its ConfigMap,
#      PersistentVolumeClaim and Deployment but not a Job or a Service, so the master's Job
#      becomes a Pod of the same name and template (the workers find it by that name, as through
#      the Service), the keys become the two Secrets of deploy/k8s/README.md, and the sweep goes
#      to the end; then `podman kube down`. (tests/deploy/k8s-schema checks every kind against
#      the Kubernetes API's schema.)
# This machine's adjustments, made here and nowhere else: runc as the OCI runtime, default ulimits
# no higher than the host's (CONTAINERS_CONF of the test's own), the Debian base images
# bootstrapped from the package archive where no registry has them, and the host's CA bundle
# given to the build as a secret. Images stay (podman's layer cache makes the next run fast);
# containers, pods, the network and the volumes are removed on exit.
# Installs podman, its runtimes, catatonit, debootstrap and podman's network stack when missing
# (root), then checks each program is there; skipped (exit 77) where podman cannot run a
# container.   Usage: container_test.sh BUILD_DIR
set -euo pipefail
build=$(realpath "${1:?usage: container_test.sh BUILD_DIR}")
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
master_bin=$build/master/ribo-master

say() { echo "container_test: $*"; }
fail() { say "FAILED: $*" >&2; exit 1; }
skip() { say "skipped: $*"; exit 77; }

[[ $(id -u) -eq 0 ]] || skip "needs root (rootful podman, debootstrap)"
# Every program the test runs, with the package that brings it: the whole truth of what it
# needs, since apt installs no recommends here. netavark and aardvark-dns by name: without
# recommends, apt would pick CNI for podman's network stack, where container names do not
# resolve on a network of one's own. catatonit is the pause binary of the pods that
# `podman kube play` makes (a recommend of podman's, so a machine may lack it).
needed=(
  "podman podman"
  "conmon conmon"
  "runc runc"
  "catatonit catatonit"
  "debootstrap debootstrap"
  "/usr/lib/podman/netavark netavark"
  "/usr/lib/podman/aardvark-dns aardvark-dns"
  "iptables iptables"
  "newuidmap uidmap"
)
missing=()
for entry in "${needed[@]}"; do
  pkg=${entry#* }
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  say "installing ${missing[*]}"
  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq \
      --no-install-recommends "${missing[@]}"; } >/dev/null 2>&1 || skip "cannot install ${missing[*]}"
fi
# A package installed is not a program found: podman looks up conmon, runc and catatonit on
# PATH (or in its helper directories), so check each as podman will, before anything starts.
for entry in "${needed[@]}"; do
  bin=${entry%% *}
  if [[ "$bin" == /* ]]; then
    [[ -x "$bin" ]] || fail "$bin is missing though package ${entry#* } is installed"
  else
    command -v "$bin" >/dev/null || [[ -x /usr/libexec/podman/$bin ]] ||
      fail "$bin is not on PATH though package ${entry#* } is installed"
  fi
done

T=$(mktemp -d /tmp/ribo-container-test-XXXXXX)
chmod 755 "$T"
suffix=$$
net=ribo-test-$suffix
kube_yaml=$T/kube.yaml
containers=()  # names of the containers started with podman run

cleanup() {
  local status=$?
  set +e
  trap - EXIT
  if (( status != 0 && status != 77 )); then
    for c in "${containers[@]}" ribo-master-master; do
      podman container exists "$c" 2>/dev/null || continue
      echo "----- podman logs $c (last 30 lines)"
      podman logs "$c" 2>&1 | tail -n 30
    done
    for f in "$T"/*.log; do
      [[ -f "$f" ]] || continue
      echo "----- $f (last 30 lines)"
      tail -n 30 "$f"
    done
  fi
  for c in "${containers[@]}"; do podman rm -f -t 0 "$c" >/dev/null 2>&1; done
  if [[ -f "$kube_yaml" ]]; then
    podman kube down "$kube_yaml" >/dev/null 2>&1
    podman volume rm -f ribo-out ribo-sweep >/dev/null 2>&1
    podman secret rm ribo-master-keys ribo-worker-keys >/dev/null 2>&1
  fi
  podman network rm -f "$net" >/dev/null 2>&1
  rm -rf "$T"
  exit "$status"
}
trap cleanup EXIT

# The ulimits a container asks for: podman's defaults (nofile 1048576, nproc 32768, which podman
# itself also lowers its own to) or the host's hard limits where those are lower.
nofile=$(ulimit -Hn)
nproc=$(ulimit -Hu)
[[ "$nofile" == unlimited || "$nofile" -gt 1048576 ]] && nofile=1048576
[[ "$nproc" == unlimited || "$nproc" -gt 32768 ]] && nproc=32768
cat >"$T/containers.conf" <<CONF
[containers]
default_ulimits = ["nofile=$nofile:$nofile", "nproc=$nproc:$nproc"]
[engine]
runtime = "runc"
CONF
export CONTAINERS_CONF=$T/containers.conf
podman info >"$T/podman-info.log" 2>&1 || skip "podman does not run: $(tail -n 1 "$T/podman-info.log")"

# The reference, on the host, while the images build.
cp "$root/tests/deploy/two-ribbons.txtpb" "$T/sweep.txtpb"
"$master_bin" run "$T/sweep.txtpb" --out "$T/reference" --local-workers 2 --quiet \
  >"$T/reference.log" 2>&1 &
reference_pid=$!

bash "$root/deploy/container/bootstrap-debian-image.sh" || fail "no debian:12 base image"
podman run --rm docker.io/library/debian:12 true >"$T/run.log" 2>&1 ||
  skip "podman cannot start a container: $(tail -n 1 "$T/run.log")"

# 1. The images, as deploy/container/Dockerfile says, with the host's CA bundle for npm.
image=localhost/ribo:test
worker_image=localhost/ribo-worker:test
ca=/etc/ssl/certs/ca-certificates.crt
start=$SECONDS
(cd "$root" && podman build -f deploy/container/Dockerfile --secret "id=ca-certificates,src=$ca" \
  -t "$image" .) >"$T/build.log" 2>&1 || fail "the image did not build: $(tail -n 5 "$T/build.log")"
full_s=$(( SECONDS - start ))
start=$SECONDS
(cd "$root" && podman build -f deploy/container/Dockerfile --target worker -t "$worker_image" .) \
  >"$T/build-worker.log" 2>&1 || fail "the worker image did not build: $(tail -n 5 "$T/build-worker.log")"
size() { podman image inspect --format '{{.Size}}' "$1" | awk '{ printf "%.0f MB", $1 / 1e6 }'; }
say "1. images built: $image $(size "$image") in ${full_s} s, $worker_image $(size "$worker_image") in $(( SECONDS - start )) s"
# The two images carry the same ribo-worker.
sum() { podman run --rm "$1" sha256sum /usr/local/bin/ribo-worker | cut -d' ' -f1; }
[[ "$(sum "$image")" == "$(sum "$worker_image")" ]] || fail "the two images' ribo-worker differ"

# Keys, made in a container, owned by the image's user (10001), as files to mount.
mkdir -p "$T/keys/authorized" "$T/out"
chown -R 10001:10001 "$T/keys" "$T/out"
for who in master worker; do
  podman run --rm -v "$T/keys:/keys" "$image" ribo-master keygen --out "/keys/$who" >/dev/null ||
    fail "keygen in the container failed"
done
cp "$T/keys/worker.pub" "$T/keys/authorized/"

wait "$reference_pid" || fail "the reference run failed"
[[ -f "$T/reference/summary.csv" ]] || fail "the reference wrote no summary"
same_as_reference() {
  diff -r -x state -x endpoint -x "results.sqlite*" "$T/reference" "$1" >"$T/diff.log" ||
    fail "$1 differs from the reference: $(head -c 2000 "$T/diff.log")"
}
checkpoints() { ls "$1"/state/run-*.pb 2>/dev/null | wc -l; }

# 2. Master and workers in containers of their own on a network of the test's own.
podman network create "$net" >/dev/null
master=ribo-test-master-$suffix
start_worker() {
  local name=ribo-test-$1-$suffix
  containers+=("$name")
  podman run -d --name "$name" --network "$net" -v "$T/keys:/keys:ro" "$worker_image" \
    ribo-worker --connect "tcp://$master:5555" --curve-secret /keys/worker.key \
    --master-key /keys/master.pub >/dev/null
}
start=$SECONDS
containers+=("$master")
podman run -d --name "$master" --network "$net" -v "$T/keys:/keys:ro" -v "$T/out:/data/out" \
  -v "$T/sweep.txtpb:/data/sweep.txtpb:ro" "$image" \
  ribo-master run /data/sweep.txtpb --out /data/out/sweep --bind tcp://0.0.0.0:5555 --quiet \
  --curve-secret /keys/master.key --authorized-keys /keys/authorized >/dev/null
start_worker worker-1
start_worker worker-2
out=$T/out/sweep
for _ in $(seq 480); do (( $(checkpoints "$out") >= 1 )) && break; sleep 0.25; done
(( $(checkpoints "$out") >= 1 )) || fail "no checkpoint after 120 s"
[[ ! -f "$out/summary.csv" ]] || fail "the sweep ended before a worker was killed"
podman kill "ribo-test-worker-1-$suffix" >/dev/null
start_worker worker-3
status=$(timeout 600 podman wait "$master") || fail "the master did not finish in 600 s"
[[ "$status" == 0 ]] || fail "the master exited $status"
same_as_reference "$out"
podman logs "$master" 2>&1 | grep -q "sweep done" || fail "no 'sweep done' in the master's log"
say "2. sweep across three containers, one worker killed mid-sweep: same files ($(( SECONDS - start )) s)"

# 3. The report, written in a container, read from the host's directory.
podman run --rm -v "$T/out:/data/out" "$image" ribo-master report /data/out/sweep >"$T/report.log" 2>&1 ||
  fail "the report failed in the container"
grep -q "</html>" "$out/report/index.html" || fail "no report on the host volume"
say "3. report written in the container: $(du -k "$out/report/index.html" | cut -f1) kB on the host"

# 4. The manifests through podman kube play.
for name in ribo-master ribo-worker-pod-0; do
  ! podman pod exists "$name" || fail "a pod $name exists already (podman pod rm -f $name)"
done
for name in ribo-out ribo-sweep; do
  ! podman volume exists "$name" || fail "a volume $name exists already (podman volume rm $name)"
done
# The keys: as the two Secrets of deploy/k8s/README.md where podman mounts a Secret's data
# decoded (4.4 on); podman 4.3 writes it still base64-encoded (podman issue 16625), so there the
# same files are mounted from host directories laid out as the Secrets' items.
version=$(podman version --format '{{.Client.Version}}')
secrets=yes
[[ "$(printf '%s\n4.4.0\n' "$version" | sort -V | head -n 1)" == 4.4.0 ]] || secrets=no
mkdir -p "$T/kube-keys/master/authorized" "$T/kube-keys/worker"
cp "$T/keys/master.key" "$T/kube-keys/master/"
cp "$T/keys/worker.pub" "$T/kube-keys/master/authorized/"
cp "$T/keys/worker.key" "$T/keys/master.pub" "$T/kube-keys/worker/"
chown -R 10001:10001 "$T/kube-keys"
/usr/bin/python3 - "$root/deploy/k8s/ribo.yaml" "$T/sweep.txtpb" "$T/kube-keys" "$image" "$secrets" \
  >"$kube_yaml" <<'PY' ||
import base64, sys, yaml
manifest, sweep, keys, image, secrets = sys.argv[1:]
docs = [d for d in yaml.safe_load_all(open(manifest)) if d]
kinds = sorted(d["kind"] for d in docs)
assert kinds == ["ConfigMap", "Deployment", "Job", "PersistentVolumeClaim", "Service"], kinds
def secret(name, files):
    data = {f.rsplit("/", 1)[-1]: base64.b64encode(open(f"{keys}/{f}", "rb").read()).decode()
            for f in files}
    return {"apiVersion": "v1", "kind": "Secret", "metadata": {"name": name}, "data": data}
out = []
if secrets == "yes":
    out.append(secret("ribo-master-keys", ["master/master.key", "master/authorized/worker.pub"]))
    out.append(secret("ribo-worker-keys", ["worker/worker.key", "worker/master.pub"]))
for d in docs:
    if d["kind"] == "Service":
        continue  # On a podman network a pod's name resolves, as the Service's does.
    if d["kind"] == "ConfigMap":
        d["data"]["sweep.txtpb"] = open(sweep).read()
    if d["kind"] == "Job":  # The Job's pod, as the Job would start it.
        template = d["spec"]["template"]
        d = {"apiVersion": "v1", "kind": "Pod",
             "metadata": {"name": d["metadata"]["name"], "labels": template["metadata"]["labels"]},
             "spec": template["spec"]}
    if d["kind"] == "Deployment":
        d["spec"]["replicas"] = 2
    spec = d["spec"]["template"]["spec"] if d["kind"] == "Deployment" else d.get("spec", {})
    for c in spec.get("containers", []):
        c["image"] = image
        # podman 4 runs HTTP probes as commands inside the image, which has no curl.
        c.pop("livenessProbe", None)
        c.pop("readinessProbe", None)
        # It also publishes every containerPort on the host, where two worker pods' metrics
        # ports would collide; no one scrapes them here.
        c["ports"] = [p for p in c.get("ports", []) if p.get("name") != "metrics"]
        if not c["ports"]:
            c.pop("ports")
    for v in spec.get("volumes", []):
        if "secret" not in v:
            continue
        if secrets == "yes":
            v["secret"]["optional"] = False  # podman 4 dereferences a missing optional.
        else:
            who = "master" if v["secret"]["secretName"] == "ribo-master-keys" else "worker"
            v.pop("secret")
            v["hostPath"] = {"path": f"{keys}/{who}", "type": "Directory"}
    out.append(d)
yaml.safe_dump_all(out, sys.stdout, sort_keys=False)
PY
  fail "cannot turn deploy/k8s/ribo.yaml into what podman kube play runs"
start=$SECONDS
podman kube play --network "$net" "$kube_yaml" >"$T/kube-play.log" 2>&1 ||
  fail "podman kube play failed: $(tail -n 5 "$T/kube-play.log")"
status=$(timeout 600 podman wait ribo-master-master) || fail "the master pod did not finish in 600 s"
[[ "$status" == 0 ]] || fail "the master pod's container exited $status"
mkdir "$T/kube-out"
podman volume export ribo-out | tar -x -C "$T/kube-out" || fail "cannot read the volume ribo-out"
same_as_reference "$T/kube-out/sweep"
workers=$(podman pod ls --format '{{.Name}}' | grep -c '^ribo-worker-pod-' || true)
keys_from=$([[ $secrets == yes ]] && echo "Secrets" || echo "host directories (podman $version)")
say "4. podman kube play of deploy/k8s/ribo.yaml (the Job as a Pod, $workers worker pods, keys from $keys_from): same files ($(( SECONDS - start )) s)"
podman kube down "$kube_yaml" >"$T/kube-down.log" 2>&1 || fail "podman kube down failed: $(tail -n 3 "$T/kube-down.log")"
! podman pod exists ribo-master || fail "podman kube down left the master's pod"
