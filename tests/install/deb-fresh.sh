#!/usr/bin/env bash
# deb-fresh-check: the .deb on a fresh minimal Debian of this machine's
# release (debootstrap --variant=minbase): `apt-get install ./boomtab.deb`
# pulls its dependencies from the archive; then, with nothing else set up,
# the tool runs from / on its installed data, the man page and completion
# are there, Python imports the module and agrees with the tool, a program
# builds with pkg-config and runs; `apt-get purge` leaves none of the
# package's files.  Slow (a few minutes; downloads), needs root: not part of
# make test.
# Usage: tests/install/deb-fresh.sh PACKAGE.deb   (KEEP=1 keeps the chroot)
set -euo pipefail
deb=$(readlink -f "$1")
fail() { echo "deb-fresh-check: FAIL: $*"; exit 1; }
ok() { echo "   $*"; }
[ "$(id -u)" = 0 ] || fail "needs root (debootstrap, chroot)"
command -v debootstrap >/dev/null || { apt-get update -qq && apt-get install -y -qq debootstrap >/dev/null; }
mirror=$(awk '/^URIs:/ { print $2; exit }' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)
[ -n "$mirror" ] || mirror=$(awk '/^deb / { print $2; exit }' /etc/apt/sources.list 2>/dev/null)
suite=$(. /etc/os-release; echo "${VERSION_CODENAME:-bookworm}")
root=$(mktemp -d "${TMPDIR:-/tmp}/boomtab-fresh.XXXXXX")
cleanup() { umount "$root/proc" 2>/dev/null || true; [ -n "${KEEP:-}" ] || rm -rf --one-file-system "$root"; }
trap cleanup EXIT
echo "deb-fresh-check: fresh $suite (minbase) in $root"
# downloaded packages are kept for the next run (not the chroot: it is fresh each time)
cache=${DEBOOTSTRAP_CACHE:-$PWD/build/deb/debootstrap-cache}
mkdir -p "$cache"
debootstrap --variant=minbase --cache-dir="$cache" "$suite" "$root" "$mirror" > "$root.log" 2>&1 ||
  { tail -3 "$root.log"; fail "debootstrap (log $root.log)"; }
rm -f "$root.log"
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
cp "$deb" "$root/tmp/boomtab.deb"
inroot() { chroot "$root" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root LANG=C.UTF-8 bash -c "$1"; }
inroot 'apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends /tmp/boomtab.deb' \
  > "$root/tmp/install.log" 2>&1 || { tail -20 "$root/tmp/install.log"; fail "apt-get install ./boomtab.deb"; }
ok "apt-get install: $(inroot 'dpkg-query -W -f="\${Version}" boomtab'), $(inroot 'dpkg-query -W -f="\${Package}\n"' | wc -l) packages in the chroot"
inroot 'cd / && boomtab report' > "$root/tmp/report" 2>&1 || { cat "$root/tmp/report"; fail "boomtab report"; }
grep -q 'Tables in /usr/share/boomtab' "$root/tmp/report" || fail "the tool did not find /usr/share/boomtab"
[ "$(grep -c '/usr/share/boomtab/.*\.btab .*fuel' "$root/tmp/report")" = "$(ls tables/*.btab | wc -l)" ] ||
  fail "report did not list every table"
inroot 'boomtab --version | head -1 | grep -q "^boomtab "' || fail "boomtab --version"
inroot 'test -s /usr/share/man/man1/boomtab.1.gz && test -s /usr/share/bash-completion/completions/boomtab' ||
  fail "man page or completion missing"
ok "tool: report on /usr/share/boomtab from /, --version, man page, completion"
ref=$(inroot 'boomtab eval --table /usr/share/boomtab/mms-like-f0.30.btab --booms 0.5,1,1,1 --json' |
      /usr/bin/python3 -c 'import json, sys; print(repr(json.load(sys.stdin)["mpa"]))')
got=$(inroot 'cd / && python3 -c "
import boomtab
t = [x for x in boomtab.load_default_tables() if abs(x.fuel_fraction - 0.3) < 1e-12][0]
print(repr(list(t.eval([0.5, 1, 1, 1]).mpa)))"') || fail "python3 -c 'import boomtab'"
[ "$got" = "$ref" ] || fail "python eval $got differs from the tool's $ref"
ok "python: import boomtab, default tables, eval equals the tool's"
cp tests/install/hello.c "$root/tmp/hello.c"
inroot 'DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends gcc libc6-dev pkg-config' \
  > "$root/tmp/gcc.log" 2>&1 || { tail -5 "$root/tmp/gcc.log"; fail "installing gcc in the chroot"; }
inroot 'cd /tmp && gcc hello.c $(pkg-config --cflags --libs boomtab) -o hello && ./hello' > "$root/tmp/hello.out" 2>&1 ||
  { cat "$root/tmp/hello.out"; fail "a program built with pkg-config"; }
ok "library: $(cat "$root/tmp/hello.out")"
inroot 'dpkg -L boomtab | sort' > "$root/tmp/files"
inroot 'DEBIAN_FRONTEND=noninteractive apt-get purge -y -qq boomtab' > "$root/tmp/purge.log" 2>&1 ||
  { cat "$root/tmp/purge.log"; fail "apt-get purge boomtab"; }
! grep -qi 'warning' "$root/tmp/purge.log" || { cat "$root/tmp/purge.log"; fail "apt-get purge warned"; }
left=""
while read -r f; do
  [ -f "$root$f" ] || [ -L "$root$f" ] && left="$left $f"
  case $f in /usr/share/boomtab|/usr/lib/python3/dist-packages/boomtab) [ -d "$root$f" ] && left="$left $f/";; esac
done < "$root/tmp/files"
[ -z "$left" ] || fail "left after purge:$left"
ok "apt-get purge: none of its $(wc -l < "$root/tmp/files") paths left"
echo "deb-fresh-check: $(basename "$deb") installs, works and purges cleanly on a fresh $suite: PASS"
