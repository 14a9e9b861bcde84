#!/usr/bin/env bash
# For every generator layer L and every layer M that L may not use, a file
# in L's include view that includes one of M's headers must fail to compile;
# so must boomtab.h for a layer that may not use the C library, and
# bt_format.h for one that may not write table bytes.  Prints one
# line per layer; fails if any backwards include would build.
# Usage: mk/check-layers.sh "CXX FLAGS" VIEW_ROOT "LAYER..."
set -u
cxx=$1 views=$2 layers=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
for l in $layers; do
  refused=0
  for m in $layers boomtab.h bt_format.h; do
    [ "$m" = "$l" ] && continue
    [ -e "$views/$l/$m" ] && continue   # allowed: it is in the view
    if [ "$m" = boomtab.h ] || [ "$m" = bt_format.h ]; then inc=$m
    else
      h=$(cd gen/"$m" && ls *.hpp 2>/dev/null | head -n 1)
      [ -n "$h" ] || continue
      inc=$m/$h
    fi
    printf '#include "%s"\n' "$inc" > "$tmp/probe.cpp"
    if $cxx -I"$views/$l" -fsyntax-only "$tmp/probe.cpp" 2>/dev/null; then
      echo "check-layers: FAIL: layer $l can include $inc"
      fail=1
    else
      refused=$((refused + 1))
    fi
  done
  allowed=$(cd "$views/$l" && ls | tr '\n' ' ')
  echo "check-layers: $l sees ${allowed% }; $refused other headers refused"
done
# A relative path (#include "../x/y.hpp") would get round the views.
if grep -rnE '^[[:space:]]*#[[:space:]]*include[[:space:]]*"\.\.?/' gen; then
  echo "check-layers: FAIL: relative #include paths (above) bypass the layer views"
  fail=1
fi
[ $fail = 0 ] && echo "check-layers: every backwards include fails to compile"
exit $fail
