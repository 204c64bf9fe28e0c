#!/usr/bin/env bash
# The layers (docs/architecture.md): kkt <- core <- case <- results_schema <- sweep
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
exit $fail
