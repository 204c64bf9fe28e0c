#!/usr/bin/env bash
# Installs, builds and runs the whole test suite (what .ci/run calls).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh" -DCAVOPT_BUILD_TESTS=ON
cd "$root/build"
ctest --output-on-failure -j "$(nproc)"
