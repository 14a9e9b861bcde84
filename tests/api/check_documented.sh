#!/usr/bin/env bash
# The library's symbols against its header and its manual.  Fails unless
#   - every function include/boomtab.h declares (read from the preprocessed
#     header, so comments and macros cannot fool it) is defined in the
#     archive and documented in docs/api.md under a heading (`## name`,
#     `### name` or `#### name`; the name may be in backticks or followed by
#     "()");
#   - every other global symbol of the archive (nm --defined-only -g, types
#     T/D/R/B) is internal: prefixed bti_ (lib/bt_internal.h), so nothing
#     else can slip into the archive's namespace;
#   - the shared library, when given, exports exactly the header's functions
#     (its version script hides the bti_ ones).
# Usage: check_documented.sh [build/libboomtab.a] [include/boomtab.h] [docs/api.md] [libboomtab.so]
set -u
lib=${1:-build/libboomtab.a}
hdr=${2:-include/boomtab.h}
doc=${3:-docs/api.md}
so=${4:-}
cc=${CC:-cc}

for f in "$lib" "$hdr" "$doc" $so; do
  [ -r "$f" ] || { echo "api-check: cannot read $f"; exit 1; }
done

symbols=$(nm --defined-only -g "$lib" | awk 'NF == 3 && $2 ~ /^[TDRB]$/ { print $3 }' | sort -u)
decls=$(printf '#include "%s"\n' "$(basename "$hdr")" |
        $cc -E -P -I"$(dirname "$hdr")" -x c - |
        grep -oE '\bbt_[A-Za-z0-9_]+[[:space:]]*\(' | tr -d ' \t(' | sort -u)
[ -n "$symbols" ] || { echo "api-check: no global symbols in $lib"; exit 1; }
[ -n "$decls" ] || { echo "api-check: no functions found in $hdr"; exit 1; }

# Names that appear in a Markdown heading.
headed=$(grep -E '^#{2,4}[[:space:]]' "$doc" | grep -oE '\bbt_[A-Za-z0-9_]+' | sort -u)

fail=0
missing=$(comm -23 <(printf '%s\n' $decls) <(printf '%s\n' $headed))
if [ -n "$missing" ]; then
  echo "api-check: not documented in $doc (add a '### name' heading):"
  printf '  %s\n' $missing
  fail=1
fi
undefined=$(comm -23 <(printf '%s\n' $decls) <(printf '%s\n' $symbols))
if [ -n "$undefined" ]; then
  echo "api-check: declared in $hdr but not defined in $lib:"
  printf '  %s\n' $undefined
  fail=1
fi
internal=$(comm -23 <(printf '%s\n' $symbols) <(printf '%s\n' $decls))
stray=$(printf '%s\n' $internal | grep -v '^bti_' || true)
if [ -n "$stray" ]; then
  echo "api-check: global in $lib but neither declared in $hdr nor prefixed bti_:"
  printf '  %s\n' $stray
  fail=1
fi
if [ -n "$so" ]; then
  exported=$(nm -D --defined-only "$so" | awk '$2 ~ /^[TDRB]$/ { print $3 }' | sed 's/@.*//' |
             grep -v '^BOOMTAB_' | sort -u)
  diff_so=$(comm -3 <(printf '%s\n' $exported) <(printf '%s\n' $decls))
  if [ -n "$diff_so" ]; then
    echo "api-check: $so exports other symbols than the header's functions (left: only exported," \
         "right: only declared):"
    comm -3 <(printf '%s\n' $exported) <(printf '%s\n' $decls) | sed 's/^/  /'
    fail=1
  fi
fi
n_dec=$(printf '%s\n' $decls | wc -l)
n_int=$(printf '%s\n' $internal | grep -c . || true)
if [ $fail = 0 ]; then
  echo "api-check: $n_dec header functions defined and documented in $doc;" \
       "$n_int internal bti_ symbols${so:+, hidden from $so}"
fi
exit $fail
