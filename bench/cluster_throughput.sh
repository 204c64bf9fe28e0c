#!/bin/bash
# Cluster throughput (issue 14): bench/cluster16.toml submitted to the test's
# single-node Slurm cluster (tests/cluster/slurm_cluster.sh) with 1 array task
# per wave and with 2, each task one worker; prints the wall times, the
# speed-up and whether both gave the same answers. Needs root and the Slurm
# packages (scripts/install-deps.sh).
#
#   bench/cluster_throughput.sh [build/cli/cavopt] [work folder]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cavopt=$(readlink -f "${1:-$root/build/cli/cavopt}")
work=${2:-/tmp/cavopt-cluster-bench}
study=$root/bench/cluster16.toml
export CAVOPT_TEST_SLURM_DIR=${CAVOPT_TEST_SLURM_DIR:-/tmp/cavopt-test-slurm}
export SLURM_CONF=$CAVOPT_TEST_SLURM_DIR/slurm.conf
rm -rf "$work" && mkdir -p "$work"
# A copy of the binary: rebuilding the tree during the benchmark must not touch it.
cp "$cavopt" "$work/cavopt"
bash "$root/tests/cluster/slurm_cluster.sh" start
trap 'bash "$root/tests/cluster/slurm_cluster.sh" stop' EXIT
name() { echo "cavopt-$(printf %s "$(readlink -f "$1")" | sha256sum | cut -c1-10)"; }
for tasks in 1 2; do
  db=$work/tasks$tasks.db
  t0=$(date +%s.%N)
  "$work/cavopt" submit "$study" --db "$db" --tasks "$tasks" > /dev/null
  while [ -n "$(squeue --noheader --name="$(name "$db")")" ]; do sleep 0.2; done
  t1=$(date +%s.%N)
  waves=$(ls -d "$db.slurm"/wave-* | wc -l)
  work_s=$(sqlite3 "$db" "SELECT round(sum(wall_seconds), 1) FROM attempt")
  python3 -c "print($t1 - $t0)" > "$work/wall$tasks"
  printf '%d task(s): %.1f s wall, %d waves, %s s of solves\n' "$tasks" "$(cat "$work/wall$tasks")" "$waves" "$work_s"
done
printf 'speed-up, 2 tasks against 1: %.2f\n' "$(python3 -c "print($(cat "$work/wall1") / $(cat "$work/wall2"))")"
python3 "$root/tests/cluster/compare_runs.py" "$work/tasks1.db" "$work/tasks2.db" | tail -1
