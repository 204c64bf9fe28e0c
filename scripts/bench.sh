#!/usr/bin/env bash
# Builds and runs the benchmarks; prints medians of 5 repetitions.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/build.sh" -DCAVOPT_BUILD_BENCH=ON
"$root/build/bench/cavopt_bench" --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true "$@"
