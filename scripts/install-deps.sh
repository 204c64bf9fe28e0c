#!/usr/bin/env bash
# Installs cavopt's build and test dependencies from Debian 12's packages.
# Idempotent; needs root (or sudo). Nothing is downloaded at build time.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev coinor-libipopt-dev libmumps-seq-dev libopenblas-dev
  libnlopt-cxx-dev libsqlite3-dev sqlite3 nettle-dev
  nlohmann-json3-dev libcli11-dev libtoml11-dev
  libgtest-dev libbenchmark-dev
  python3 python3-matplotlib gnuplot-nox
  slurmctld slurmd slurm-client munge procps
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
