#!/usr/bin/env bash
# The main job: install, build, then solve the nominal case at 100 nodes
# (from the program's own guess), verify it by RK4, and write the results.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
out="$root/results"
mkdir -p "$out"
"$root/build/cli/cavopt" solve --nodes 100 --verify \
  --json "$out/nominal.json" --csv "$out/nominal.csv" --ipopt-log "$out/nominal.ipopt.log"
echo
echo "Summary (JSON): $out/nominal.json"
echo "Nodes (CSV):    $out/nominal.csv"
echo "Ipopt log:      $out/nominal.ipopt.log"
