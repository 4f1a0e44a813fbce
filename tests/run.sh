#!/bin/sh
# Runs each cmocka test binary; prints a summary line; exits non-zero on any failure.
# usage: run.sh BUILD_DIR TEST_BIN...
build=$1; shift
pass=0; fail=0; failed=""
for t in "$@"; do
  if "$t"; then pass=$((pass + 1)); else fail=$((fail + 1)); failed="$failed $(basename "$t")"; fi
done
echo "test binaries: $pass passed, $fail failed"
[ "$fail" -eq 0 ] || { echo "failed:$failed"; exit 1; }
