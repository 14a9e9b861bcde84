#!/usr/bin/env bash
# The test run of `make test`: every test binary, then every check target,
# all of them even after a failure, each with its time; the last line is the
# overall count, and the exit status is non-zero if anything failed.
# Usage: mk/run-suites.sh "MAKE" "BINARY..." "CHECK..."   ($BOOMTAB: the tool)
set -u
make=$1 bins=$2 checks=$3
pass=0 fail=0 failed=""
step() {  # name command...
  local name=$1 t0 t1 r
  shift
  echo "== $name"
  t0=$(date +%s.%N)
  if "$@"; then pass=$((pass + 1)); r=ok; else fail=$((fail + 1)); failed="$failed $name"; r=FAILED; fi
  t1=$(date +%s.%N)
  printf '== %s: %s in %.1f s\n' "$name" "$r" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')"
}
for t in $bins; do step "$t" "$t"; done
for c in $checks; do step "make $c" $make "$c"; done
[ -z "$failed" ] || echo "failed:$failed"
echo "suites: $pass passed, $fail failed"
[ "$fail" = 0 ]
