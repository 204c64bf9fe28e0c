#!/usr/bin/env bash
# Does a study's answer depend on the machine? Runs it twice, once with
# OpenBLAS's kernels for this CPU and once with another CPU's
# (OPENBLAS_CORETYPE; Debian's OpenBLAS carries them all), so MUMPS's dense
# steps round differently, as on another machine; then compares the chosen
# optima case by case (scripts/compare_runs.py; exit 1 if any moved).
#   scripts/machine_check.sh studies/qmax.toml [out_dir] [other_kernel]
# The other kernel defaults to Prescott (SSE3), which any x86-64 CPU runs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
study="$1"
out="${2:-$root/results/machine_check}"
other="${3:-Prescott}"
cavopt="$root/build/cli/cavopt"
name="$(basename "$study" .toml)"
mkdir -p "$out"
rm -rf "$out/$name.own.db"* "$out/$name.$other.db"*
"$cavopt" run "$study" --db "$out/$name.own.db" > "$out/$name.own.log" 2>&1 || [ $? -eq 1 ]
OPENBLAS_CORETYPE="$other" "$cavopt" run "$study" --db "$out/$name.$other.db" \
  > "$out/$name.$other.log" 2>&1 || [ $? -eq 1 ]
/usr/bin/python3 "$root/scripts/compare_runs.py" --db "$out/$name.own.db" --db "$out/$name.$other.db"
