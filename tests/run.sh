#!/bin/sh
# Runs every test binary and the CLI test, sums the individual test counts
# and ends with one summary line; exits non-zero on any failure.
#   usage: run.sh GLINT_CLI TEST_BIN...
# TEST_WRAPPER (e.g. a valgrind command line) prefixes each test binary.
cli=$1; shift
log=$(mktemp); trap 'rm -f "$log"' EXIT
passed=0; failed=0; broken=""
run() { # name command...
  name=$1; shift
  if "$@" > "$log" 2>&1; then rc=0; else rc=$?; fi
  cat "$log"
  p=$(sed -n 's/^\[  PASSED  \] \([0-9]*\) test.*/\1/p; s/^\([0-9]*\) passed, [0-9]* failed$/\1/p' "$log" | tail -n1)
  f=$(sed -n 's/^\[  FAILED  \] \([0-9]*\) test.*/\1/p; s/^[0-9]* passed, \([0-9]*\) failed$/\1/p' "$log" | tail -n1)
  passed=$((passed + ${p:-0})); failed=$((failed + ${f:-0}))
  if [ "$rc" -ne 0 ]; then broken="$broken $name"; [ "${f:-0}" -gt 0 ] || failed=$((failed + 1)); fi
}
for t in "$@"; do run "$(basename "$t")" ${TEST_WRAPPER:-} "$t"; done
run test_cli.sh sh tests/test_cli.sh "$cli" scenes
run include_graph python3 tests/include_graph.py host
[ -z "$broken" ] || echo "failing:$broken"
echo "tests: $passed passed, $failed failed"
[ -z "$broken" ]
