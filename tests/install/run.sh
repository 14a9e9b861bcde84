#!/usr/bin/env bash
# install-check: `make install` into a fresh temporary prefix and check all
# of it: the library (hello.c built with pkg-config only, shared and static,
# running without LD_LIBRARY_PATH), the tool (stripped, rpath $ORIGIN/../lib,
# runs from anywhere and after the prefix is moved, finds its installed data,
# BOOMTAB_DATA and a table given by path win), the man page, the bash
# completion, the Python package (its library and data found from the
# prefix, its answers the tool's); then `make uninstall` leaves no file.
# Run from the top of the tree (make install-check).
set -euo pipefail
MAKE=${MAKE:-make}
CC=${CC:-cc}
here=$(pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/boomtab-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
fail() { echo "install-check: FAIL: $*"; exit 1; }
ok() { echo "   $*"; }
unset LD_LIBRARY_PATH BOOMTAB_DATA BOOMTAB_LIBRARY PYTHONPATH PYTHONDONTWRITEBYTECODE

"$MAKE" --no-print-directory -s install PREFIX="$prefix" >"$tmp/install.log" 2>&1 ||
  { cat "$tmp/install.log"; fail "make install"; }
n_files=$(find "$prefix" \( -type f -o -type l \) | wc -l)
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
version=$(pkg-config --modversion boomtab) || fail "pkg-config does not find boomtab.pc"

# ---- the library through pkg-config
cd "$tmp"
cp "$here/tests/install/hello.c" .
# shared: the default when both libraries are there; the .pc's rpath makes
# it run without LD_LIBRARY_PATH
$CC hello.c $(pkg-config --cflags --libs boomtab) -o hello_shared || fail "build against libboomtab.so"
out=$(./hello_shared) || fail "hello (shared) does not run without LD_LIBRARY_PATH"
ok "shared: $out"
# (ldd's output is kept first: grep -q closing the pipe early would make
# ldd die of SIGPIPE, which pipefail turns into a failure)
deps=$(ldd ./hello_shared)
case $deps in *"$prefix/lib/libboomtab.so"*) ;; *) fail "hello_shared did not load the installed libboomtab.so";; esac
case $out in "boomtab $version:"*) ;; *) fail "header version differs from boomtab.pc ($version)";; esac
# static: Libs.private must be enough
$CC -static hello.c $(pkg-config --static --cflags --libs boomtab) -o hello_static ||
  fail "static build against libboomtab.a"
out=$(./hello_static) || fail "hello (static) exited non-zero"
ok "static: $out"
# the shared library exports the API and nothing else
api=$(printf '#include <boomtab.h>\n' | $CC -E -P $(pkg-config --cflags boomtab) -x c - |
      grep -oE '\bbt_[A-Za-z0-9_]+[[:space:]]*\(' | tr -d ' \t(' | sort -u)
extra=$(comm -23 <(nm -D --defined-only "$prefix/lib/libboomtab.so" | awk '$2 ~ /^[TDRB]$/ { sub(/@.*/, "", $3); print $3 }' | sort -u) \
                 <(printf '%s\n' $api))
[ -z "$extra" ] || fail "libboomtab.so exports internal symbols: $extra"

# ---- the tool: stripped, rpath, data
tool=$prefix/bin/boomtab
sections=$(readelf -S "$tool")
case $sections in *.debug_info*) fail "installed boomtab carries debug information";; esac
case $sections in *.gnu_debuglink*) ;; *) fail "installed boomtab has no debuglink to its split debug information";; esac
built=$(stat -c %s "$here/build/boomtab") inst=$(stat -c %s "$tool")
[ "$inst" -lt $((built / 20)) ] || fail "installed boomtab is $inst bytes (build tree: $built)"
ok "tool: $inst bytes stripped (build tree $built bytes; debug information in build/install/boomtab.debug)"
dyn=$(readelf -d "$tool")
case $dyn in *'RUNPATH'*'[$ORIGIN/../lib]'*) ;; *) fail "installed boomtab has no RUNPATH \$ORIGIN/../lib";; esac
case $dyn in *'libboomtab.so.'*) ;; *) fail "installed boomtab does not use the shared library";; esac
cd /
"$tool" --version | grep -q "^boomtab " || fail "boomtab --version"
"$tool" report > "$tmp/report.txt" 2>&1 || { cat "$tmp/report.txt"; fail "installed boomtab report (run from /)"; }
grep -q "Tables in $prefix/share/boomtab" "$tmp/report.txt" || fail "report did not read the installed data: $(grep Tables "$tmp/report.txt")"
n_listed=$(grep -c "$prefix/share/boomtab/.*\.btab .*fuel" "$tmp/report.txt" || true)
[ "$n_listed" = "$(ls "$here"/tables/*.btab | wc -l)" ] || fail "report listed $n_listed installed tables"
! grep -q STALE "$tmp/report.txt" || fail "installed tables are stale for the built-in spacecraft"
ok "tool: report from / reads $n_listed tables in PREFIX/share/boomtab"
mkdir "$tmp/data"
cp "$prefix/share/boomtab/mms-like-f0.30.btab" "$tmp/data/"
BOOMTAB_DATA=$tmp/data "$tool" report > "$tmp/report2.txt"
grep -q "Tables in $tmp/data" "$tmp/report2.txt" || fail "BOOMTAB_DATA not used"
[ "$(grep -c '\.btab .*fuel' "$tmp/report2.txt")" = 1 ] || fail "BOOMTAB_DATA: expected one table"
"$tool" report --tables "$tmp/data" | grep -q "Tables in $tmp/data" || fail "--tables does not win"
if BOOMTAB_DATA=$tmp/none "$tool" report > /dev/null 2> "$tmp/err.txt"; then fail "a wrong BOOMTAB_DATA was accepted"; fi
grep -q "BOOMTAB_DATA=$tmp/none: not a directory" "$tmp/err.txt" || fail "wrong BOOMTAB_DATA: $(cat "$tmp/err.txt")"
ok "tool: BOOMTAB_DATA and --tables win over the installed data; a wrong BOOMTAB_DATA is an error naming it"
eval_args=(eval --table "$prefix/share/boomtab/mms-like-f0.30.btab" --booms 0.5,1,1,1 --json)
ref=$("$here/build/boomtab" "${eval_args[@]}")
[ "$("$tool" "${eval_args[@]}")" = "$ref" ] || fail "installed eval differs from the build tree's"
# the spacecraft file installed beside the tables is the built-in default one
[ "$("$tool" solve --fuel 0.3 --booms 0.5,1,1,1 --json --spacecraft "$prefix/share/boomtab/mms-like.json")" = \
  "$("$tool" solve --fuel 0.3 --booms 0.5,1,1,1 --json)" ] || fail "installed mms-like.json is not the built-in spacecraft"
# any PREFIX: the installed tree moved elsewhere still runs and finds its data
mv "$prefix" "$tmp/moved"
"$tmp/moved/bin/boomtab" report 2>&1 | grep -q "Tables in $tmp/moved/share/boomtab" ||
  fail "moved prefix: the tool does not run or does not find its data"
mv "$tmp/moved" "$prefix"
ok "tool: runs without LD_LIBRARY_PATH, also after the prefix is moved"

# ---- man page and bash completion
man=$prefix/share/man/man1/boomtab.1.gz
page=$(gzip -dc "$man")
case $page in *'.TH BOOMTAB "1"'*) ;; *) fail "man page has no .TH header";; esac
for s in $("$tool" --help | awk '/^Subcommands:/ { on = 1; next } on && /^  [a-z]/ { print $1 }'); do
  grep -q "^\.SS \"boomtab $s\"" <<<"$page" || fail "man page lacks subcommand $s"
done
grep -q BOOMTAB_DATA <<<"$page" || fail "man page does not document BOOMTAB_DATA"
comp=$prefix/share/bash-completion/completions/boomtab
got=$(bash -c 'source "$1"; COMP_WORDS=(boomtab ev); COMP_CWORD=1; _boomtab; echo "${COMPREPLY[*]}";
  COMP_WORDS=(boomtab locate --fuel-s); COMP_CWORD=2; _boomtab; echo "${COMPREPLY[*]}";
  cd "$2"; COMP_WORDS=(boomtab eval --table mms-like-f0.3); COMP_CWORD=3; _boomtab; echo "${COMPREPLY[*]}"' _ "$comp" "$prefix/share/boomtab")
[ "$got" = $'eval\n--fuel-sigma\nmms-like-f0.30.btab' ] || fail "bash completion gave: $got"
ok "man page (every subcommand, BOOMTAB_DATA) and bash completion (subcommands, options, table files)"

# ---- the Python package, from the prefix alone
py=$prefix/lib/python3/dist-packages
pyout=$(cd / && PYTHONPATH=$py /usr/bin/python3 -c '
import boomtab, json, sys
t = boomtab.load_default_tables()
r = [x for x in t if abs(x.fuel_fraction - 0.3) < 1e-12][0].eval([0.5, 1, 1, 1])
print(boomtab.__file__, boomtab.LIBRARY_PATH, boomtab.data_dir(), len(t), json.dumps(list(r.mpa)))') ||
  fail "python3 -c 'import boomtab' from the prefix"
read -r pyfile pylib pydata pyn pympa <<<"$pyout"
case $pyfile in "$py/boomtab/"*) ;; *) fail "python imported $pyfile, not the installed package";; esac
[ "$pylib" = "$prefix/lib/libboomtab.so.${version%%.*}" ] || fail "python opened $pylib"
n_shipped=$(ls "$here"/tables/*.btab | wc -l)   # every shipped table is installed
[ "$pydata" = "$prefix/share/boomtab" ] && [ "$pyn" = "$n_shipped" ] ||
  fail "python data: $pydata ($pyn tables, $n_shipped shipped)"
/usr/bin/python3 -c 'import json, sys; a = json.loads(sys.argv[1]); b = json.loads(sys.argv[2])["mpa"]
sys.exit(0 if a == b else "mpa %s != %s" % (a, b))' "$pympa" "$ref" || fail "python eval differs from the tool"
ok "python: package, library and data from the prefix; eval equals the tool's"
cd "$here"

"$MAKE" --no-print-directory -s uninstall PREFIX="$prefix" >"$tmp/uninstall.log" 2>&1 ||
  { cat "$tmp/uninstall.log"; fail "make uninstall"; }
left=$(find "$prefix" \( -type f -o -type l \) -print)
[ -z "$left" ] || fail "left after uninstall: $left"
echo "install-check: boomtab $version: $n_files files installed and checked (library, tool, data, man page, completion, Python), uninstall left nothing: PASS"
