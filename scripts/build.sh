#!/usr/bin/env bash
# Configures and builds cavopt (Release) into build/, the tests and the
# benchmark program included unless the arguments say otherwise (they come
# last, so -DCAVOPT_BUILD_TESTS=OFF wins). Usage: scripts/build.sh [cmake args]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release -DCAVOPT_BUILD_TESTS=ON \
  -DCAVOPT_BUILD_BENCH=ON "$@" > /dev/null
cmake --build "$root/build" -j "$(nproc)"
