#!/usr/bin/env bash
# The control part of the .deb and the package itself, from a staging root
# that `make install DESTDIR=ROOT PREFIX=/usr` filled.
# Usage: mk/deb.sh ROOT VERSION ARCH MULTIARCH LINK.deb   (from the top of the tree)
# writes boomtab_VERSION_ARCH.deb beside LINK.deb, and LINK.deb a link to it
set -euo pipefail
root=$1 version=$2 arch=$3 multiarch=$4 link=$5
out=$(dirname "$link")/boomtab_${version}_$arch.deb
doc=$root/usr/share/doc/boomtab
here=$(pwd)
somajor=${version%%.*}

# Debian's rules for what ships: stripped ELF files, documentation, overrides
find "$root" -type f \( -name "*.so*" -o -path "*/bin/*" \) -exec strip --strip-unneeded -R .comment {} +
strip --strip-debug -R .comment "$root/usr/lib/$multiarch/libboomtab.a"
install -d "$doc" "$root/usr/share/lintian/overrides" "$root/DEBIAN"
year=$(date -u -d "@${SOURCE_DATE_EPOCH:-$(stat -c %Y include/boomtab.h)}" +%Y)
sed "s/@YEAR@/$year/" mk/deb/copyright > "$doc/copyright"
gzip -9nc CHANGELOG.md > "$doc/changelog.gz"
date=$(date -R -d "@${SOURCE_DATE_EPOCH:-$(stat -c %Y include/boomtab.h)}")
printf 'boomtab (%s) unstable; urgency=medium\n\n  * Built from the boomtab sources (make deb).\n\n -- %s  %s\n' \
  "$version" "$(sed -n 's/^Maintainer: //p' mk/deb/control.in)" "$date" | gzip -9n > "$doc/changelog.Debian.gz"
install -m 644 mk/deb/lintian-overrides "$root/usr/share/lintian/overrides/boomtab"
chmod 644 "$doc"/*

# DEBIAN/: the library's shlibs (for packages built against it), the
# ldconfig trigger, the Python caches removed before removal, md5sums
printf 'libboomtab %s boomtab (>= %s)\n' "$somajor" "${version%-*}" > "$root/DEBIAN/shlibs"
printf 'activate-noawait ldconfig\n' > "$root/DEBIAN/triggers"
install -m 755 mk/deb/prerm "$root/DEBIAN/prerm"
(cd "$root" && find usr -type f -print0 | sort -z | xargs -0 md5sum) > "$root/DEBIAN/md5sums"

# Depends: the shared libraries of the ELF files (dpkg-shlibdeps, which
# wants a debian/control of its own), then the Python interpreter and modules
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/debian"
printf 'Source: boomtab\n\nPackage: boomtab\nArchitecture: any\n' > "$work/debian/control"
elf=$(cd "$root" && find usr -type f \( -path '*/bin/*' -o -name 'libboomtab.so.*' \) | sed "s|^|$here/$root/|")
shlibs=$(cd "$work" && dpkg-shlibdeps -O -xboomtab -S"$here/$root" $elf 2>"$work/warn" | sed -n 's/^shlibs:Depends=//p')
grep -v 'binaries to analyze should already be installed' "$work/warn" >&2 || true
[ -n "$shlibs" ] || { cat "$work/warn" >&2; echo "deb.sh: dpkg-shlibdeps found no dependencies" >&2; exit 1; }
pydeps="python3:any, python3-cffi, python3-numpy"
size=$(du -sk --exclude=DEBIAN "$root" | cut -f1)
sed -e "s/@VERSION@/$version/" -e "s/@ARCH@/$arch/" -e "s/@DEPENDS@/$shlibs, $pydeps/" \
    -e "s/@SIZE@/$size/" mk/deb/control.in > "$root/DEBIAN/control"
find "$root" -type d -exec chmod 755 {} +
dpkg-deb --root-owner-group -Zxz --build "$root" "$out" >/dev/null
ln -sf "$(basename "$out")" "$link"
echo "deb: $out ($(stat -c %s "$out") bytes; Installed-Size $size KiB; Depends: $shlibs, $pydeps)"
