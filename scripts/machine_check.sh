#!/usr/bin/env bash
# How much does a study's answer hang on the BLAS kernels? cavopt pins
# OpenBLAS's Haswell kernels (cli/blas_kernel.hpp), so every AVX2/FMA machine
# computes the same; this runs the study twice, once so and once pinned to
# another CPU's kernels (CAVOPT_BLAS_KERNEL; Debian's OpenBLAS carries them
# all), so MUMPS's dense steps round as on a machine left to OpenBLAS's own
# choice; then compares the chosen optima case by case
# (scripts/compare_runs.py; exit 1 if any moved).
#   scripts/machine_check.sh studies/qmax.toml [out_dir] [other_kernel]
# The other kernel defaults to SkylakeX (what OpenBLAS picks on Intel Xeons;
# needs AVX-512); Prescott (SSE3) runs on any x86-64 CPU.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
study="$1"
out="${2:-$root/results/machine_check}"
other="${3:-SkylakeX}"
cavopt="$root/build/cli/cavopt"
name="$(basename "$study" .toml)"
mkdir -p "$out"
rm -rf "$out/$name.own.db"* "$out/$name.$other.db"*
"$cavopt" run "$study" --db "$out/$name.own.db" > "$out/$name.own.log" 2>&1 || [ $? -eq 1 ]
CAVOPT_BLAS_KERNEL="$other" "$cavopt" run "$study" --db "$out/$name.$other.db" \
  > "$out/$name.$other.log" 2>&1 || [ $? -eq 1 ]
/usr/bin/python3 "$root/scripts/compare_runs.py" --db "$out/$name.own.db" --db "$out/$name.$other.db"
