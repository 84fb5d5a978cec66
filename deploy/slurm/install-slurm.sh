#!/usr/bin/env bash
# Installs Debian's Slurm (slurm-wlm: slurmctld, slurmd and the client commands) and munge,
# when missing. Used by tests/deploy/slurm_test.sh; on a real cluster Slurm is the site's.
set -euo pipefail
missing=()
for pkg in slurm-wlm munge; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
done
[[ ${#missing[@]} -eq 0 ]] && exit 0
sudo=()
[[ $(id -u) -ne 0 ]] && sudo=(sudo)
echo "install-slurm: installing ${missing[*]}"
"${sudo[@]}" apt-get update -qq
# Debian's packages start their daemons through systemd where it runs; the test starts its own.
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
