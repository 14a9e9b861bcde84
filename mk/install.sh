#!/usr/bin/env bash
# make install: header, static and shared libraries (with their soname
# links), pkg-config file, the stripped tool, its data (default spacecraft
# and tables), man page, bash completion and the Python package.
# Usage: mk/install.sh LIB_A LIB_SO PC TOOL MAN COMPLETION PY_PKG_DIR DATA...
# Directories and names from the environment: D (DESTDIR), PREFIX, LIBDIR,
# PYDIR, DATADIR, MANDIR, COMPDIR, VERSION, SOMAJOR; $INSTALL: install(1).
set -eu
lib_a=$1 lib_so=$2 pc=$3 tool=$4 man=$5 comp=$6 py=$7
shift 7
I=${INSTALL:-install}
$I -d "$D$PREFIX/include" "$D$LIBDIR/pkgconfig" "$D$PREFIX/bin" "$D$DATADIR" "$D$MANDIR" \
  "$D$COMPDIR" "$D$PYDIR/boomtab"
$I -m 644 include/boomtab.h "$D$PREFIX/include/boomtab.h"
$I -m 644 "$lib_a" "$D$LIBDIR/libboomtab.a"
$I -m 644 "$lib_so" "$D$LIBDIR/libboomtab.so.$VERSION"
ln -sf "libboomtab.so.$VERSION" "$D$LIBDIR/libboomtab.so.$SOMAJOR"
ln -sf "libboomtab.so.$SOMAJOR" "$D$LIBDIR/libboomtab.so"
$I -m 644 "$pc" "$D$LIBDIR/pkgconfig/boomtab.pc"
$I -m 755 "$tool" "$D$PREFIX/bin/boomtab"
$I -m 644 "$@" "$D$DATADIR/"
$I -m 644 "$man" "$D$MANDIR/boomtab.1.gz"
$I -m 644 "$comp" "$D$COMPDIR/boomtab"
$I -m 644 "$py"/*.py "$D$PYDIR/boomtab/"
$I -m 644 "$py/_loop.so" "$D$PYDIR/boomtab/_loop.so"
n=$(( 10 + $# + $(ls "$py"/*.py | wc -l) ))  # 9 library, tool and doc files + _loop.so
echo "install: boomtab $VERSION into $D$PREFIX ($n files; tool $(stat -c %s "$tool") bytes, stripped)"
