#!/usr/bin/env bash
# Makes the base images the Dockerfile starts from, debian:12 and debian:12-slim, out of Debian's
# package archive, for machines that reach the archive but no image registry:
# debootstrap --variant=minbase bookworm, brought up to date from bookworm-updates and
# bookworm-security, imported with `podman import` and tagged under both names. Does nothing
# when debian:12 is there already. Needs root (debootstrap) and podman.
#   Usage: bootstrap-debian-image.sh [MIRROR [SECURITY_MIRROR]]
#   (default http://deb.debian.org/debian and http://deb.debian.org/debian-security)
set -euo pipefail
mirror=${1:-http://deb.debian.org/debian}
security=${2:-http://deb.debian.org/debian-security}
say() { echo "bootstrap-debian-image: $*"; }

if podman image exists docker.io/library/debian:12 && podman image exists docker.io/library/debian:12-slim; then
  exit 0
fi
command -v debootstrap >/dev/null || { say "needs debootstrap (apt-get install debootstrap)" >&2; exit 1; }
root=$(mktemp -d /tmp/ribo-debian-root-XXXXXX)
log=$(mktemp /tmp/ribo-debootstrap-XXXXXX.log)
trap 'rm -rf "$root" "$log"' EXIT
quietly() { "$@" >>"$log" 2>&1 || { tail -n 20 "$log" >&2; exit 1; }; }
say "debootstrap bookworm from $mirror"
quietly debootstrap --variant=minbase bookworm "$root" "$mirror"
cat >"$root/etc/apt/sources.list" <<SOURCES
deb $mirror bookworm main
deb $mirror bookworm-updates main
deb $security bookworm-security main
SOURCES
quietly chroot "$root" /usr/bin/env DEBIAN_FRONTEND=noninteractive sh -c \
  'apt-get update && apt-get upgrade -y && apt-get clean'
rm -rf "$root"/var/lib/apt/lists/* "$root"/tmp/* "$root"/var/log/*.log
say "importing as debian:12 and debian:12-slim"
tar -C "$root" --numeric-owner -c . |
  podman import --quiet --change 'ENV PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
    --change 'CMD ["bash"]' - docker.io/library/debian:12 >/dev/null
podman tag docker.io/library/debian:12 docker.io/library/debian:12-slim
