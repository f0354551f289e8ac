#!/usr/bin/env bash
# Installs every Debian package the build, the tests and the demo need. Idempotent; run as root
# (or with sudo available). Packages already present are not reinstalled.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev libsundials-dev libsqlite3-dev sqlite3 libnlopt-cxx-dev libfmt-dev libcli11-dev
  nlohmann-json3-dev libtomlplusplus-dev libpagmo-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-pandas python3-psycopg2
  chromium python3-websocket
  libpq-dev postgresql-15
  munge slurmctld slurmd slurm-client
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "bootstrap: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "bootstrap: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
