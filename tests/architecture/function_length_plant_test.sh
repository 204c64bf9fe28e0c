#!/usr/bin/env bash
# The function-length check fails on a planted long function: in a temporary
# folder, a 121-line function must make check_function_length.py exit 1 and
# name it with its line and length, and a 120-line one must pass. The planted
# functions carry what the count must see through: a signature over two
# lines, braces in strings, chars and comments, a lambda, a preprocessor
# brace, a digit separator, a class around a member function.
# Usage: function_length_plant_test.sh SOURCE_DIR
set -uo pipefail
root="$1"
check="$root/scripts/check_function_length.py"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"
mkdir plant
fail=0

# free_function NAME LINES: a .cpp whose function NAME spans LINES lines,
# from its signature's first line (line 4) to its closing brace.
free_function() {
  {
    echo '#include <cstdio>'
    echo '#define OPEN {'
    echo 'namespace {'
    echo "int $1(int a,"
    echo '    int b) {'
    echo '  const char* s = "}{\"}";'
    echo "  char c = '}';"
    echo '  auto f = [&](int x) {'
    echo '    return x + a;  /* } */'
    echo '  };'
    echo "  int n = 1'000;  // {"
    for ((k = 0; k < $2 - 10; ++k)); do echo '  n += 1;'; done
    echo '  return f(n) + b + s[0] + c;'
    echo '}'
    echo '}  // namespace'
  } > plant/free.cpp
}
# member_function NAME LINES: the same as a member defined in its class in a
# .hpp, its signature on line 5.
member_function() {
  {
    echo 'namespace plant {'
    echo '// a brace in a comment }'
    echo 'class Holder {'
    echo ' public:'
    echo "  static int $1(int a,"
    echo '                int b) {'
    echo '    const char* s = R"x(}{)" })x";'
    echo "    char c = '{';"
    echo '    auto f = [&](int x) { return x + a; };'
    echo '    int n = 0;'
    for ((k = 0; k < $2 - 8; ++k)); do echo '    n += 1;'; done
    echo '    return f(n) + b + s[0] + c;'
    echo '  }'
    echo '};'
    echo '}  // namespace plant'
  } > plant/member.hpp
}

expect() {  # expect LABEL RC OUTPUT: runs the check on plant/ at 120 lines
  local label="$1" want_rc="$2" want_out="$3" out rc
  out=$(python3 "$check" --limit 120 plant 2>/dev/null); rc=$?
  if [ "$rc" = "$want_rc" ] && [ "$out" = "$want_out" ]; then
    echo "ok: $label"
  else
    echo "FAIL: $label: exit $rc (want $want_rc), output:"; echo "$out"
    echo "want:"; echo "$want_out"; fail=1
  fi
}

free_function PlantedFree 120; member_function PlantedMember 120
expect "two 120-line functions pass" 0 ""
free_function PlantedFree 121
expect "a 121-line free function is named" 1 "plant/free.cpp:4: PlantedFree (121 lines)"
free_function PlantedFree 120; member_function PlantedMember 121
expect "a 121-line member function is named" 1 "plant/member.hpp:5: PlantedMember (121 lines)"
free_function PlantedFree 121
expect "both are named" 1 "plant/free.cpp:4: PlantedFree (121 lines)
plant/member.hpp:5: PlantedMember (121 lines)"
exit $fail
