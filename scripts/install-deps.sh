#!/usr/bin/env bash
# Installs cavopt's build and test dependencies from Debian 12's packages,
# and the HTML report's browser-side packages (plotly.js, and playwright-core
# for the report's browser test) from the npm registry at the versions
# report/package-lock.json pins. Idempotent; needs root (or sudo). Nothing is
# downloaded at build time.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev coinor-libipopt-dev libmumps-seq-dev libopenblas-dev
  libnlopt-cxx-dev libsqlite3-dev sqlite3 nettle-dev
  nlohmann-json3-dev libcli11-dev libtoml11-dev
  libgtest-dev libbenchmark-dev
  python3 python3-matplotlib gnuplot-nox
  slurmctld slurmd slurm-client munge procps
  chromium
)
# Node.js and npm: Debian's, unless the machine has its own already.
command -v node > /dev/null || packages+=(nodejs)
command -v npm > /dev/null || packages+=(npm)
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

# The report's npm packages, exactly as locked; again only when the lock
# changed since the last install (a copy of the lock marks what is installed).
report="$(cd "$(dirname "${BASH_SOURCE[0]}")/../report" && pwd)"
if ! cmp -s "$report/package-lock.json" "$report/node_modules/.cavopt-installed-lock.json"; then
  (cd "$report" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$report/package-lock.json" "$report/node_modules/.cavopt-installed-lock.json"
fi
