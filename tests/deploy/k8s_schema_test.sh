#!/usr/bin/env bash
# deploy/k8s/ribo.yaml against the Kubernetes API's schema, every kind (the Job and the Service
# among them, which podman cannot run: tests/deploy/container_test.sh). The validator's npm
# packages (k8s-schema/package-lock.json) are installed into the build tree. A copy with a string
# where the schema wants an integer must fail, or the check checks nothing.
#   Usage: k8s_schema_test.sh BUILD_DIR
set -euo pipefail
build=$(realpath "${1:?usage: k8s_schema_test.sh BUILD_DIR}")
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
say() { echo "k8s_schema_test: $*"; }
fail() { say "FAILED: $*" >&2; exit 1; }

dir=$build/k8s-schema
mkdir -p "$dir"
cp "$here/k8s-schema/package.json" "$here/k8s-schema/package-lock.json" "$here/k8s-schema/validate.mjs" "$dir/"
if ! cmp -s "$dir/package-lock.json" "$dir/node_modules/.package-lock.json.source" 2>/dev/null; then
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error) || fail "npm ci of the validator failed"
  cp "$dir/package-lock.json" "$dir/node_modules/.package-lock.json.source"
fi
node "$dir/validate.mjs" "$root/deploy/k8s/ribo.yaml" || fail "deploy/k8s/ribo.yaml does not match the schema"

broken=$(mktemp /tmp/ribo-k8s-broken-XXXXXX.yaml)
trap 'rm -f "$broken"' EXIT
sed 's/^\(  replicas:\) [0-9]*/\1 "four"/' "$root/deploy/k8s/ribo.yaml" >"$broken"
grep -q 'replicas: "four"' "$broken" || fail "no replicas: line to break in deploy/k8s/ribo.yaml"
if node "$dir/validate.mjs" "$broken" >/dev/null; then
  fail "the validator took replicas: \"four\""
fi
say "every document valid; a broken copy is refused"
