#!/usr/bin/env bash
# The main job: install, build, then run every design study of the thesis
# (studies/thesis.toml: 31 cases at up to 100 nodes, ~2 minutes on 2 cores)
# into one database, and write its CSVs, figures and tables.
#   scripts/run.sh                 # the thesis
#   scripts/run.sh studies/quick.toml   # any other study
# Re-running resumes: solved cases are kept, only missing ones are solved.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
study="${1:-$root/studies/thesis.toml}"
name="$(basename "$study" .toml)"
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
out="$root/results"
mkdir -p "$out"
db="$out/$name.db"
cavopt="$root/build/cli/cavopt"
"$cavopt" run "$study" --db "$db"
"$cavopt" export --db "$db" --what summary -o "$out/${name}_summary.csv"
/usr/bin/python3 "$root/scripts/tables.py" --db "$db" > "$out/${name}_tables.md"
/usr/bin/python3 "$root/scripts/figures.py" --db "$db" --out "$out/figures" --cavopt "$cavopt" > /dev/null
echo
echo "Database:  $db   (sqlite3 $db 'select * from solution_summary')"
echo "CSV:       $out/${name}_summary.csv and $out/figures/csv/ (per study: samples, summary, nodes)"
echo "Tables:    $out/${name}_tables.md"
echo "Figures:   $out/figures/*.png"
echo "Ipopt logs: $db.logs/"
