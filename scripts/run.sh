#!/usr/bin/env bash
# The main job: install, build, then run every design study of the thesis
# (studies/thesis.toml: 31 cases at up to 100 nodes, ~5 minutes on 2 cores
# with neighbour polishing) and the same studies on adaptive meshes
# (studies/thesis_adaptive.toml, whose cases also start from the optima the
# first study stored: seeds_from), then the closed-loop guidance study
# (studies/guidance.toml, 21 flights, ~2.5 minutes) and the design searches
# (studies/design.toml: the smallest Q_max with J <= 0.01 by SLSQP, CCSA
# and COBYLA, feasibility frontiers; issue 36), each into its own database,
# and write
# their CSVs, figures, tables, status (with the trend checks) and HTML
# report (cavopt report); then check
# that docs/results.md's tables agree with this run (exit 4 if not) and
# that no thesis case is above the lowest J any committed version of
# docs/results.md printed for it (exit 5 if one is; it wins over 4), and
# that the design searches agree with their references (exit 6 if not).
#   scripts/run.sh                      # the thesis, global and adaptive, and guidance
#   scripts/run.sh studies/quick.toml   # any other study
# Re-running resumes: solved cases are kept, only missing ones are solved.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ $# -gt 0 ]; then studies=("$1"); else
  studies=("$root/studies/thesis.toml" "$root/studies/thesis_adaptive.toml"
           "$root/studies/guidance.toml" "$root/studies/design.toml"); fi
"$root/scripts/install-deps.sh"
# The program only: the tests and the benchmarks are scripts/test.sh's.
"$root/scripts/build.sh" -DCAVOPT_BUILD_TESTS=OFF -DCAVOPT_BUILD_BENCH=OFF
out="$root/results"
mkdir -p "$out"
cavopt="$root/build/cli/cavopt"
for study in "${studies[@]}"; do
  name="$(basename "$study" .toml)"
  db="$out/$name.db"
  rc=0
  "$cavopt" run "$study" --db "$db" || rc=$?
  # 1: some cases failed; they are recorded and the tables show them.
  if [ "$rc" -gt 1 ]; then exit "$rc"; fi
  "$cavopt" export --db "$db" --what summary -o "$out/${name}_summary.csv"
  if [ "$(sqlite3 "$db" "SELECT count(*) FROM design_search" 2>/dev/null || echo 0)" -gt 0 ]; then
    "$cavopt" export --db "$db" --what search -o "$out/${name}_search.csv"
    "$cavopt" export --db "$db" --what frontier -o "$out/${name}_frontier.csv"
  fi
  /usr/bin/python3 "$root/scripts/tables.py" --db "$db" > "$out/${name}_tables.md"
  "$cavopt" status --db "$db" > "$out/${name}_status.txt"
  figures="$out/figures"
  [ "$name" = "thesis" ] || figures="$out/figures_$name"
  /usr/bin/python3 "$root/scripts/figures.py" --db "$db" --out "$figures" --cavopt "$cavopt" > /dev/null
  "$cavopt" report --db "$db" -o "$out/${name}_report.html"
  echo
  echo "Database:  $db   (sqlite3 $db 'select * from solution_summary')"
  echo "CSV:       $out/${name}_summary.csv and $figures/csv/ (per study: samples, summary, nodes)"
  echo "Tables:    $out/${name}_tables.md"
  echo "Status:    $out/${name}_status.txt (optima found, trend checks)"
  echo "Figures:   $figures/*.png"
  echo "Report:    $out/${name}_report.html (open in any browser; no network needed)"
  echo "Ipopt logs: $db.logs/"
done
dbs=()
for study in "${studies[@]}"; do dbs+=(--db "$out/$(basename "$study" .toml).db"); done
echo
status=0
if ! /usr/bin/python3 "$root/scripts/check_results_doc.py" --doc "$root/docs/results.md" "${dbs[@]}"; then
  echo "docs/results.md disagrees with this run (above): regenerate it from $out/*_tables.md" >&2
  status=4
fi
# The thesis's cases (fixed meshes, the same NLP in every version) against
# the best J the document's history printed for them (issue 13).
if [ -f "$out/thesis.db" ] && [[ " ${studies[*]} " == *"/studies/thesis.toml "* ]]; then
  if ! /usr/bin/python3 "$root/scripts/check_best_known.py" --doc "$root/docs/results.md" --db "$out/thesis.db"; then
    echo "this run is above optima docs/results.md once printed (above)" >&2
    status=5
  fi
fi
# The design searches against the trade curve and their reference grid.
if [ -f "$out/design.db" ] && [[ " ${studies[*]} " == *"/studies/design.toml "* ]]; then
  if ! /usr/bin/python3 "$root/scripts/check_design.py" --db "$out/design.db" --bracket 1300 1400; then
    echo "a design search disagrees with its reference (above)" >&2
    [ "$status" -ne 0 ] || status=6
  fi
fi
exit "$status"
