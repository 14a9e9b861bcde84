#!/usr/bin/env bash
# make quality-valgrind: each library test program under valgrind memcheck;
# a program's log and output are kept beside it (<bin>.valgrind, <bin>.out).
# Usage: mk/valgrind-suites.sh "VALGRIND COMMAND" BINARY...
set -u
vg=$1; shift
fail=0
for t in "$@"; do
  if $vg --log-file="$t.valgrind" "$t" > "$t.out" 2>&1; then
    echo "valgrind: $(basename "$t"): 0 errors"
  else
    echo "valgrind: $(basename "$t"): FAILED"; cat "$t.valgrind"; tail -20 "$t.out"; fail=1
  fi
done
[ $fail = 0 ]
