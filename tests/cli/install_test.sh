#!/usr/bin/env bash
# Issue 31, "installable": `cmake --install` into a fresh prefix, then, from
# another folder with a bare environment, the installed cavopt runs a tiny
# study (its workers are `cavopt worker`, the installed program), exports it
# to CSV and writes its report with the installed plotting library. A copy
# of the program without its share/ folder says where the library belongs.
# Usage: install_test.sh BUILD_DIR CMAKE
set -uo pipefail
build="$1"
cmake="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail=0
check() {  # check MESSAGE COMMAND...
  local what="$1"; shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi
}

prefix="$work/prefix"
"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log" 2>&1 || { cat "$work/install.log"; exit 1; }
cavopt="$prefix/bin/cavopt"
bundle="$prefix/share/cavopt/plotly-basic.min.js"
check "the program is installed in bin/" test -x "$cavopt"
check "the plotting library is installed in share/cavopt/" test -s "$bundle"

# Elsewhere, nothing of the source or build tree in reach but the program's path.
mkdir "$work/elsewhere"
cd "$work/elsewhere"
cat > tiny.toml <<'EOF'
[study]
name = "tiny"
description = "2 cases at M = 30"
polish_passes = 0

[base]
nodes = 30

[[sweep]]
kind = "grid"
q_min_kpa = [11.97, 17.0]
EOF
run() { env -i PATH=/usr/bin:/bin HOME="$work" OPENBLAS_NUM_THREADS=1 "$@"; }
run "$cavopt" run tiny.toml --db tiny.db --workers 2 > run.log 2>&1
check "the study runs (exit 0)" test $? -eq 0
converged=$(sqlite3 tiny.db "SELECT count(*) FROM solution WHERE converged = 1")
check "both cases converged ($converged)" test "$converged" -eq 2

run "$cavopt" export --db tiny.db --what nodes -o nodes.csv > export.log 2>&1
check "the export writes a CSV (exit 0)" test $? -eq 0
rows=$(($(wc -l < nodes.csv) - 1))
check "the CSV has both cases' 30 nodes ($rows rows)" test "$rows" -eq 60
check "the CSV's header names the case columns" grep -q "^job_id,label,nodes,k1,k2,k3,q_min_kpa," nodes.csv

run "$cavopt" report --db tiny.db -o tiny.html > report.log 2>&1
check "the report is written (exit 0)" test $? -eq 0
check "the report holds the installed plotting library" grep -qF "$(sed -n 2p "$bundle")" tiny.html
check "the report is larger than the library" test "$(wc -c < tiny.html)" -gt "$(wc -c < "$bundle")"

# The program alone: its library is looked for beside it, not in any tree.
mkdir -p "$work/bare/bin"
cp "$cavopt" "$work/bare/bin/"
run "$work/bare/bin/cavopt" report --db tiny.db -o bare.html > bare.log 2>&1
code=$?
check "without share/cavopt the report fails with exit 2 ($code)" test "$code" -eq 2
check "and says where the library belongs" grep -q "bare/share/cavopt/plotly-basic.min.js.*--plotting-library" bare.log
run "$work/bare/bin/cavopt" report --db tiny.db -o bare.html --plotting-library "$bundle" > bare2.log 2>&1
check "--plotting-library still overrides" test $? -eq 0 -a -s bare.html

if [ "$fail" -ne 0 ]; then
  for f in run.log export.log report.log bare.log; do echo "--- $f"; tail -20 "$f"; done
fi
exit $fail
