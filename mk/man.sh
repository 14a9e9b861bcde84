#!/usr/bin/env bash
# The man page boomtab(1), generated from the tool's own help (help2man):
# the top-level --help and --version, then every subcommand's --help as a
# COMMANDS section, and the data directory the tool looks in.
# Usage: mk/man.sh TOOL OUT.1   ($SOURCE_DATE_EPOCH dates the page)
set -euo pipefail
tool=$1 out=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
roff() { sed -e 's/\\/\\e/g' -e "s/^\([.']\)/\\\\\&\1/"; }
subs=$("$tool" --help | awk '/^Subcommands:/ { on = 1; next } on && /^  [a-z]/ { print $1 }')
[ -n "$subs" ] || { echo "man.sh: no subcommands in '$tool --help'" >&2; exit 1; }
{
  echo "[COMMANDS]"
  for s in $subs; do
    echo ".SS \"boomtab $s\""
    echo ".nf"
    "$tool" "$s" --help | roff
    echo ".fi"
  done
  cat <<'TEXT'
[ENVIRONMENT]
.TP
.B BOOMTAB_DATA
The directory of the default tables (report, bench, validate\-locate,
locate\-plots). A table given by path (\fB\-\-table\fR, \fB\-\-tables\fR)
always wins; without BOOMTAB_DATA the tool looks in
\fIPREFIX/share/boomtab\fR beside its own \fIPREFIX/bin\fR, then in the
source tree's \fItables/\fR when run from a build tree.
[FILES]
.TP
.I PREFIX/share/boomtab/
the default spacecraft (mms\-like.json) and its tables, one per fuel state
.TP
.I PREFIX/include/boomtab.h
the C library's API and manual
[SEE ALSO]
The C library's reference, docs/api.md, and the table format,
tables/FORMAT.md, in the boomtab sources.
TEXT
} > "$tmp/include"
help2man --no-info --no-discard-stderr --include="$tmp/include" \
  --name="mass properties, tables and break location for spinning spacecraft with wire booms" \
  "$tool" > "$tmp/page"
grep -q '^\.SS "boomtab eval"' "$tmp/page" || { echo "man.sh: no COMMANDS section" >&2; exit 1; }
mv "$tmp/page" "$out"
