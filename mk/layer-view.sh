#!/usr/bin/env bash
# The include view of one generator layer: a directory holding a link to
# each layer it may see (gen/<layer>), to the C library's public header when
# it may use the library and to the table layout (lib/bt_format.h) when it
# may write table bytes, so `#include "<layer>/x.hpp"` of any other layer
# does not resolve.  Rewritten only when the list changes.
# Usage: mk/layer-view.sh VIEW_DIR TOP ENTRY...
#        (ENTRY: a layer, or a header of include/ or lib/ such as boomtab.h)
set -eu
dir=$1 top=$2; shift 2
want="$*"
[ -f "$dir/.view" ] && [ "$(cat "$dir/.view")" = "$want" ] && exit 0
rm -rf "$dir"
mkdir -p "$dir"
for e in "$@"; do
  case $e in
    *.h) if [ -e "$top/include/$e" ]; then ln -s "$top/include/$e" "$dir/$e"
         else ln -s "$top/lib/$e" "$dir/$e"; fi ;;
    *) ln -s "$top/gen/$e" "$dir/$e" ;;
  esac
done
echo "$want" > "$dir/.view"
