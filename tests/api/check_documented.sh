#!/usr/bin/env bash
# Fails unless docs/api.md documents, under a heading (`## name`, `### name`
# or `#### name`, the name may be in backticks or followed by "()"), every
#   - global symbol the archive defines (nm --defined-only -g, types T/D/R;
#     B too, so a global variable could not slip in undocumented), and
#   - every function include/boomtab.h declares (read from the preprocessed
#     header, so comments and macros cannot fool it),
# and every function the header declares is defined in the archive.
# Usage: check_documented.sh [build/libboomtab.a] [include/boomtab.h] [docs/api.md]
set -u
lib=${1:-build/libboomtab.a}
hdr=${2:-include/boomtab.h}
doc=${3:-docs/api.md}
cc=${CC:-cc}

for f in "$lib" "$hdr" "$doc"; do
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
missing=$(comm -23 <(printf '%s\n' $symbols $decls | sort -u) <(printf '%s\n' $headed))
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
n_sym=$(printf '%s\n' $symbols | wc -l)
n_dec=$(printf '%s\n' $decls | wc -l)
if [ $fail = 0 ]; then
  echo "api-check: $n_sym exported symbols and $n_dec header functions, all documented in $doc"
fi
exit $fail
