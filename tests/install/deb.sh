#!/usr/bin/env bash
# deb-check: the .deb of `make deb`, checked three ways:
#   1. its contents (every part in its Debian place, root-owned, nothing
#      outside /usr) and control fields;
#   2. lintian, failing on any error or warning (the few overridden tags
#      are in mk/deb/lintian-overrides, each with its reason);
#   3. an install / run / purge cycle into an empty root (dpkg --root, the
#      maintainer scripts run as dpkg runs them): the tool finds its data,
#      Python imports the module and agrees with the tool, and the purge
#      leaves no file behind (also no Python cache).
# The package on a fresh Debian with apt-get: make deb-fresh-check.
# Usage: tests/install/deb.sh PACKAGE.deb MULTIARCH   (from the top of the tree, as root)
set -euo pipefail
deb=$1 ma=$2
fail() { echo "deb-check: FAIL: $*"; exit 1; }
ok() { echo "   $*"; }
tmp=$(mktemp -d "${TMPDIR:-/tmp}/boomtab-deb.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
unset LD_LIBRARY_PATH BOOMTAB_DATA BOOMTAB_LIBRARY PYTHONPATH PYTHONDONTWRITEBYTECODE

# ---- 1. contents
dpkg-deb --contents "$deb" > "$tmp/contents"
files=$(awk '{ print $6 }' "$tmp/contents" | sed 's|^\./|/|')
need=(/usr/bin/boomtab /usr/include/boomtab.h /usr/lib/$ma/libboomtab.a /usr/lib/$ma/libboomtab.so
      /usr/lib/$ma/pkgconfig/boomtab.pc /usr/share/boomtab/mms-like.json
      /usr/share/man/man1/boomtab.1.gz /usr/share/bash-completion/completions/boomtab
      /usr/lib/python3/dist-packages/boomtab/__init__.py /usr/lib/python3/dist-packages/boomtab/_header.py
      /usr/lib/python3/dist-packages/boomtab/_loop.so /usr/share/doc/boomtab/copyright
      /usr/share/doc/boomtab/changelog.Debian.gz)
for f in "${need[@]}"; do grep -qx -- "$f" <<<"$files" || fail "package lacks $f"; done
grep -qE "^/usr/lib/$ma/libboomtab\.so\.[0-9]+\.[0-9]+\.[0-9]+$" <<<"$files" || fail "package lacks the versioned library"
n_tables=$(grep -c '^/usr/share/boomtab/.*\.btab$' <<<"$files" || true)
[ "$n_tables" = "$(ls tables/*.btab | wc -l)" ] || fail "package has $n_tables tables, tables/ $(ls tables/*.btab | wc -l)"
outside=$(grep -vE '^/(usr(/.*)?)?/?$' <<<"$files" || true)
[ -z "$outside" ] || fail "files outside /usr: $outside"
owners=$(awk '{ print $2 }' "$tmp/contents" | sort -u)
[ "$owners" = "root/root" ] || fail "files not owned by root: $owners"
for field in Package Version Architecture Maintainer Depends Description Installed-Size; do
  # not `| grep -q`: grep stops at the first line, dpkg-deb gets SIGPIPE and
  # pipefail turns a multi-line field into a failure (at random)
  [ -n "$(dpkg-deb --field "$deb" "$field")" ] || fail "control field $field is empty"
done
depends=$(dpkg-deb --field "$deb" Depends)
for d in libc6 python3-cffi python3-numpy; do
  case $depends in *"$d"*) ;; *) fail "Depends lacks $d: $depends";; esac
done
ok "contents: $(wc -l <<<"$files") entries in their places under /usr, $n_tables tables, root-owned; Depends: $depends"

# ---- 2. lintian
lintian --fail-on error,warning --suppress-tags no-symbols-control-file "$deb" > "$tmp/lintian" 2>&1 ||
  { grep -v '^running with root' "$tmp/lintian"; fail "lintian"; }
ok "lintian: no error, no warning ($(grep -vc '^running with root' "$tmp/lintian" || true) info lines)"

# ---- 3. install, run, purge in an empty root
root=$tmp/root
mkdir -p "$root/var/lib/dpkg/info" "$root/var/lib/dpkg/updates" "$root/var/lib/dpkg/triggers" "$root/var/log"
touch "$root/var/lib/dpkg/status" "$root/var/lib/dpkg/available"
dpkgr=(dpkg --root="$root" --log="$tmp/dpkg.log" --force-depends --force-script-chrootless)
"${dpkgr[@]}" -i "$deb" > "$tmp/install.log" 2>&1 || { cat "$tmp/install.log"; fail "dpkg -i"; }
status=$(dpkg-query --admindir="$root/var/lib/dpkg" -W -f='${Status}' boomtab)
[ "$status" = "install ok installed" ] || fail "after dpkg -i: $status"
# no rpath in the package: the loader finds /usr/lib/<triplet> on a real system
export LD_LIBRARY_PATH=$root/usr/lib/$ma
(cd / && "$root/usr/bin/boomtab" report) > "$tmp/report" 2>&1 || { cat "$tmp/report"; fail "installed boomtab report"; }
grep -q "Tables in $root/usr/share/boomtab" "$tmp/report" || fail "the tool did not find /usr/share/boomtab"
py=$(cd / && PYTHONPATH=$root/usr/lib/python3/dist-packages /usr/bin/python3 -c '
import boomtab
t = [x for x in boomtab.load_default_tables() if abs(x.fuel_fraction - 0.3) < 1e-12][0]
print(boomtab.data_dir(), repr(list(t.eval([0.5, 1, 1, 1]).mpa)))') || fail "python3 -c 'import boomtab' from the package"
[ "${py%% *}" = "$root/usr/share/boomtab" ] || fail "python data directory: ${py%% *}"
ref=$("$root/usr/bin/boomtab" eval --table "$root/usr/share/boomtab/mms-like-f0.30.btab" --booms 0.5,1,1,1 --json |
      /usr/bin/python3 -c 'import json, sys; print(repr(json.load(sys.stdin)["mpa"]))')
[ "${py#* }" = "$ref" ] || fail "python eval ${py#* } differs from the tool's $ref"
[ -d "$root/usr/lib/python3/dist-packages/boomtab/__pycache__" ] || fail "python wrote no cache (the purge test needs one)"
unset LD_LIBRARY_PATH
ok "install: the tool reads /usr/share/boomtab; Python imports, finds the data and agrees with the tool"
"${dpkgr[@]}" --purge boomtab > "$tmp/purge.log" 2>&1 || { cat "$tmp/purge.log"; fail "dpkg --purge"; }
! grep -qi "warning" "$tmp/purge.log" || { cat "$tmp/purge.log"; fail "dpkg --purge warned"; }
left=$(cd "$root" && find . -mindepth 1 \( -path ./var -prune \) -o -print)
[ -z "$left" ] || fail "left after purge: $left"
ok "purge: nothing left"
echo "deb-check: $(basename "$(readlink -f "$deb")"): contents, lintian and install/run/purge: PASS"
