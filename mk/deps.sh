#!/usr/bin/env bash
# Installs exactly the Debian packages of the list that are missing: one
# `apt-get update`, then one `apt-get install -y` (sudo when not root).
# Usage: mk/deps.sh LABEL PACKAGE...   (LABEL prefixes the messages)
set -u
label=$1; shift
missing=()
for p in "$@"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "$label: all $# packages present"
  exit 0
fi
sudo=""
[ "$(id -u)" = 0 ] || sudo=sudo
echo "$label: installing ${missing[*]}"
$sudo apt-get update -qq &&
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
