#!/usr/bin/env bash
# The layering test's parameter-table checks fail on a planted literal: a
# copy of the sources passes, then each plant (one at a time, in the copy)
# must make layering_test.sh fail under its check's label, and removing it
# must make it pass again.
# Usage: layering_plant_test.sh SOURCE_DIR
set -uo pipefail
root="$1"
check_script="$root/tests/architecture/layering_test.sh"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
(cd "$root" && tar -c --exclude=node_modules core case results_schema sweep report cli bench) | tar -x -C "$work"
fail=0

if bash "$check_script" "$work" > "$work/clean.log"; then
  echo "ok: the copy passes"
else
  echo "FAIL: the unplanted copy fails"; cat "$work/clean.log"; exit 1
fi

plant() {  # plant FILE LINE LABEL: appends LINE to FILE, expects LABEL to fail
  local file="$work/$1" line="$2" label="$3"
  cp "$file" "$work/saved"
  printf '%s\n' "$line" >> "$file"
  if bash "$check_script" "$work" > "$work/planted.log"; then
    echo "FAIL: planting in $1 went unnoticed: $line"; fail=1
  elif grep -qF "FAIL: $label" "$work/planted.log" && grep -qF "$1:" "$work/planted.log"; then
    echo "ok: \"$label\" names the plant in $1"
  else
    echo "FAIL: planting in $1 failed elsewhere:"; cat "$work/planted.log"; fail=1
  fi
  cp "$work/saved" "$file"
}
plant sweep/trend_check.cpp '// double q = spec.Real("q_min_kpa") * 1e3;' \
  "the kPa and MJ/m^2 factors of the case keys only in the case table"
plant report/assets/report.js '// const q = row.heat_load_max_mj_m2 * 1e6;' \
  "the kPa and MJ/m^2 factors of the case keys only in the case table"
plant core/derived_outputs.cpp '// const double q_kpa = n.path[kPathQ] * 10.0;' \
  "the NLP's q and heat-load row scales only in core/node_functions.hpp"
plant cli/solve_command.cpp '// if (segments > 200) return 2;' \
  "the segments maximum only in MeshOptions::kMaxSegments"
plant sweep/study_file.cpp '// if (polish_passes > 20) return fail("polish_passes: must lie in [0, 20]");' \
  "the [study] key ranges only in study_file.cpp's KeyRange constants"

if bash "$check_script" "$work" > "$work/after.log"; then
  echo "ok: the copy passes again with the plants removed"
else
  echo "FAIL: the copy fails after the plants were removed"; cat "$work/after.log"; fail=1
fi
exit $fail
