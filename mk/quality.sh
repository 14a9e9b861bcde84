#!/usr/bin/env bash
# make quality: each check target one after another (so the timings mean
# something), all of them even after a failure, with a summary of each
# step's log; the last line says which failed.
# Usage: mk/quality.sh "MAKE" BUILD_DIR STEP...
set -u
make=$1 build=$2; shift 2
failed=""
for step in "$@"; do
  t0=$(date +%s.%N)
  if $make "$step" > "$build/$step.log" 2>&1; then r=ok; else r=FAILED; failed="$failed $step"; fi
  t1=$(date +%s.%N)
  if [ $r = ok ]; then grep -E '^(cppcheck|valgrind|api-check):|^Done [0-9]+ runs' "$build/$step.log" | sed 's/^/   /'
  else tail -40 "$build/$step.log"; fi
  printf 'quality: %-18s %-6s %5.1f s\n' "$step" "$r" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')"
done
if [ -z "$failed" ]; then echo "quality: all checks passed"; else echo "quality: failed:$failed"; exit 1; fi
