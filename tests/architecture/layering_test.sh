#!/usr/bin/env bash
# The layers (docs/architecture.md): kkt <- core <- case <- results_schema <- sweep, design <- sweep
# <- cli, and results_schema <- report <- cli. A lower layer includes nothing of a higher one; the numerical core
# includes no JSON, SQL, hashing, TOML or study-file code; only the job kinds
# (and the case table's generic only_mode rule) look at a case's mode.
# Usage: layering_test.sh SOURCE_DIR
set -uo pipefail
root="$1"
cd "$root"
fail=0
forbid() {  # forbid LABEL DIRS... -- PATTERN
  local label="$1"; shift
  local dirs=()
  while [ "$1" != "--" ]; do dirs+=("$1"); shift; done
  shift
  local hits
  hits=$(grep -rnE "$1" "${dirs[@]}" --include='*.hpp' --include='*.cpp' --include='CMakeLists.txt' || true)
  if [ -n "$hits" ]; then
    echo "FAIL: $label"; echo "$hits"; fail=1
  else
    echo "ok: $label"
  fi
}
forbid "kkt includes no other layer" kkt -- '#include "(core|case|results_schema|sweep|report|cli)/'
forbid "kkt uses no Ipopt" kkt -- '#include <(Ip|HSL)'
forbid "design includes no other layer" design -- '#include "(kkt|core|case|results_schema|sweep|report|cli)/'
forbid "core includes no higher layer" core -- '#include "(case|results_schema|sweep|cli)/'
forbid "core uses no JSON, SQL, hashing or TOML" core -- 'nlohmann|sqlite|toml|nettle|openssl|[Ss]ha256'
forbid "case includes no store, sweep or CLI" case -- '#include "(results_schema|sweep|cli)/'
forbid "case uses no SQL" case -- 'sqlite'
forbid "the store includes no sweep or CLI" results_schema -- '#include "(sweep|cli)/'
forbid "the sweep includes no CLI" sweep -- '#include "cli/'
forbid "only the CLI includes the report" core case results_schema sweep -- '#include "report/'
forbid "the report includes no sweep or CLI" report -- '#include "(sweep|cli)/'
forbid "no IsGuidance anywhere" core case results_schema sweep cli bench -- 'IsGuidance'
# The mode is read by the job-kind registry and the guidance kind (its seed
# check) only, and by the case table's generic per-kind parameter rule.
hits=$(grep -rn 'Text("mode")\|Get("mode")' core case results_schema sweep cli bench --include='*.cpp' --include='*.hpp' \
       | grep -v '^sweep/job_kinds.cpp:\|^sweep/guidance_job.cpp:\|^case/case_spec.cpp:.*only_mode' || true)
if [ -n "$hits" ]; then echo "FAIL: a mode test outside the job kinds"; echo "$hits"; fail=1
else echo "ok: no mode test outside the job kinds"; fi

# One parameter table (issue 31): a unit factor, a row scale or a range is
# written where it is defined and read everywhere else.
only_in() {  # only_in LABEL ALLOWED_FILES_REGEX DIRS... -- NAMES_REGEX LITERAL_REGEX
  local label="$1" allowed="$2"; shift 2
  local dirs=()
  while [ "$1" != "--" ]; do dirs+=("$1"); shift; done
  shift
  local hits
  hits=$(grep -rniE "$1" "${dirs[@]}" --include='*.hpp' --include='*.cpp' --include='*.js' \
           --exclude-dir=node_modules | grep -E "$2" | grep -vE "^($allowed):" || true)
  if [ -n "$hits" ]; then
    echo "FAIL: $label"; echo "$hits"; fail=1
  else
    echo "ok: $label"
  fi
}
upper=(case results_schema sweep report cli bench)
only_in "the kPa and MJ/m^2 factors of the case keys only in the case table" \
  'case/case_spec\.(cpp|hpp)' "${upper[@]}" -- \
  'kpa|mj_m2|q_min|heat_load' '[*/] *\(?(1e\+?0*[36]|1e-0*[36]|1000(\.0*)?|1000000(\.0*)?)\b'
only_in "the NLP's q and heat-load row scales only in core/node_functions.hpp" \
  'core/node_functions\.hpp' core -- \
  'HeatRow|PathRow|kPathQ|heat_load|q_scale|row_unit|q_kpa' \
  '\b(1e\+?0*[349]|1e-0*[349]|10(\.0*)?|1000(\.0*)?|10000(\.0*)?)\b'
only_in "the segments maximum only in MeshOptions::kMaxSegments" \
  'core/case_solver\.hpp' core "${upper[@]}" -- \
  'segments' 'segments *[<>]=? *[0-9]{2,}|\[1, *[0-9]{2,}\]'
only_in "the [study] key ranges only in study_file.cpp's KeyRange constants" \
  'sweep/study_file\.cpp:[0-9]+:constexpr KeyRange' sweep cli -- \
  'polish_passes|plan_width|seed_perturbation' \
  '(polish_passes|plan_width|seed_perturbation) *[<>]=? *([1-9]|0\.|1e)|\[[0-9]+, *[0-9]'
exit $fail
