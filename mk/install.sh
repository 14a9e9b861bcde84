#!/usr/bin/env bash
# make install: the header, the static and shared libraries (with their
# soname links), the pkg-config file and the tool, into PREFIX_DIR.
# Usage: mk/install.sh PREFIX_DIR VERSION SOMAJOR LIB_A LIB_SO PC_FILE TOOL   ($INSTALL: install(1))
set -eu
d=$1 version=$2 somajor=$3 lib_a=$4 lib_so=$5 pc=$6 tool=$7
INSTALL=${INSTALL:-install}
$INSTALL -d "$d/include" "$d/lib/pkgconfig" "$d/bin"
$INSTALL -m 644 include/boomtab.h "$d/include/boomtab.h"
$INSTALL -m 644 "$lib_a" "$d/lib/libboomtab.a"
$INSTALL -m 755 "$lib_so" "$d/lib/libboomtab.so.$version"
ln -sf "libboomtab.so.$version" "$d/lib/libboomtab.so.$somajor"
ln -sf "libboomtab.so.$somajor" "$d/lib/libboomtab.so"
$INSTALL -m 644 "$pc" "$d/lib/pkgconfig/boomtab.pc"
$INSTALL -m 755 "$tool" "$d/bin/boomtab"
echo "install: boomtab $version into $d (7 files)"
