#!/usr/bin/env bash
# install-check: `make install` into a fresh temporary prefix, build
# tests/install/hello.c with the compiler and pkg-config only (shared, then
# static), run it and the installed tool, `make uninstall`, and check no
# file is left behind.  Run from the top of the tree (make install-check).
set -euo pipefail
MAKE=${MAKE:-make}
CC=${CC:-cc}
here=$(pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/boomtab-install.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
prefix=$tmp/prefix
fail() { echo "install-check: FAIL: $*"; exit 1; }

"$MAKE" --no-print-directory -s install PREFIX="$prefix" >"$tmp/install.log" 2>&1 ||
  { cat "$tmp/install.log"; fail "make install"; }
n_files=$(find "$prefix" \( -type f -o -type l \) | wc -l)
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
version=$(pkg-config --modversion boomtab) || fail "pkg-config does not find boomtab.pc"

cd "$tmp"
cp "$here/tests/install/hello.c" .
# shared: the default when both libraries are there
$CC hello.c $(pkg-config --cflags --libs boomtab) -o hello_shared || fail "build against libboomtab.so"
out=$(LD_LIBRARY_PATH=$prefix/lib ./hello_shared) || fail "hello (shared) exited non-zero"
echo "   shared: $out"
# (ldd's output is kept first: grep -q closing the pipe early would make
# ldd die of SIGPIPE, which pipefail turns into a failure)
deps=$(LD_LIBRARY_PATH=$prefix/lib ldd ./hello_shared)
case $deps in *"$prefix/lib/libboomtab.so"*) ;; *) fail "hello_shared did not load the installed libboomtab.so";; esac
case $out in "boomtab $version:"*) ;; *) fail "header version differs from boomtab.pc ($version)";; esac
# static: Libs.private must be enough
$CC -static hello.c $(pkg-config --static --cflags --libs boomtab) -o hello_static ||
  fail "static build against libboomtab.a"
out=$(./hello_static) || fail "hello (static) exited non-zero"
echo "   static: $out"
# the shared library exports the API and nothing else
api=$(printf '#include <boomtab.h>\n' | $CC -E -P $(pkg-config --cflags boomtab) -x c - |
      grep -oE '\bbt_[A-Za-z0-9_]+[[:space:]]*\(' | tr -d ' \t(' | sort -u)
extra=$(comm -23 <(nm -D --defined-only "$prefix/lib/libboomtab.so" | awk '$2 ~ /^[TDRB]$/ { sub(/@.*/, "", $3); print $3 }' | sort -u) \
                 <(printf '%s\n' $api))
[ -z "$extra" ] || fail "libboomtab.so exports internal symbols: $extra"
"$prefix/bin/boomtab" --help >/dev/null 2>&1 || fail "installed boomtab --help"
cd "$here"

"$MAKE" --no-print-directory -s uninstall PREFIX="$prefix" >"$tmp/uninstall.log" 2>&1 ||
  { cat "$tmp/uninstall.log"; fail "make uninstall"; }
left=$(find "$prefix" \( -type f -o -type l \) -print)
[ -z "$left" ] || fail "left after uninstall: $left"
echo "install-check: boomtab $version: $n_files files installed, hello built with pkg-config (shared and static) and ran, uninstall left nothing: PASS"
