#!/usr/bin/env bash
# The uplink example end to end: its product on the shipped tables against
# the full model (`boomtab solve --json`) within the stated budget, and its
# refusals of stale or mismatched tables, each naming the file.
# Usage: run.sh [build/examples/uplink] [build/boomtab]   (from the repo root)
# Needs jq to read the solver's JSON.
set -u
UPLINK=${1:-build/examples/uplink}
BOOMTAB=${2:-build/boomtab}
command -v jq >/dev/null || { echo "examples-check: jq is needed (apt-get install jq)"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ok()  { echo "examples-check: ok   $*"; }
bad() { echo "examples-check: FAIL $*"; fail=1; }

# Budget: the tables' own fit budget (~1.5e-4 deg) plus the interpolation
# budget of 5e-4 deg (tests/gen/test_fuel_interp.cpp); CM and inertia from
# the same test with margin.
MPA_TOL_DEG=0.00065
CM_TOL_M=1e-5
J_TOL_REL=1e-5

val() { awk -F, -v k="$1" '$1 == k { print $2 }' "$2"; }

check_state() { # fuel booms [undeployed]
  local fuel=$1 booms=$2 und=${3:-} out="$tmp/p.csv" extra=() sx=()
  [ -n "$und" ] && { extra=(--undeployed "$und"); sx=(--undeployed "$und"); }
  if ! "$UPLINK" --fuel "$fuel" --booms "$booms" "${extra[@]}" --out "$out" --tables tables/ >/dev/null; then
    bad "uplink failed for fuel $fuel booms $booms $und"; return
  fi
  "$BOOMTAB" solve --fuel "$fuel" --booms "$booms" "${sx[@]}" --json > "$tmp/s.json" || { bad "solve failed"; return; }
  local p=() i
  for i in mpa_x mpa_y mpa_z cm_x cm_y cm_z inertia_xx inertia_yy inertia_zz inertia_xy inertia_xz inertia_yz; do
    p+=("$(val $i "$out")")
  done
  local s
  s=$(jq -r '[.mpa[], .cm_m[], .inertia_kgm2[0][0], .inertia_kgm2[1][1], .inertia_kgm2[2][2],
              .inertia_kgm2[0][1], .inertia_kgm2[0][2], .inertia_kgm2[1][2]] | map(tostring) | join(" ")' "$tmp/s.json")
  awk -v p="${p[*]}" -v s="$s" -v tm="$MPA_TOL_DEG" -v tc="$CM_TOL_M" -v tj="$J_TOL_REL" \
      -v what="fuel $fuel booms $booms ${und:+undeployed $und}" 'BEGIN {
    split(p, a, " "); split(s, b, " ");
    dot = a[1]*b[1] + a[2]*b[2] + a[3]*b[3];
    cx = a[2]*b[3]-a[3]*b[2]; cy = a[3]*b[1]-a[1]*b[3]; cz = a[1]*b[2]-a[2]*b[1];
    ang = atan2(sqrt(cx*cx+cy*cy+cz*cz), dot) * 57.29577951308232;
    cm = 0; for (i = 4; i <= 6; i++) { d = a[i]-b[i]; if (d < 0) d = -d; if (d > cm) cm = d }
    jn = 0; for (i = 7; i <= 12; i++) jn += b[i]*b[i]; jn = sqrt(jn);
    jr = 0; for (i = 7; i <= 12; i++) { d = a[i]-b[i]; if (d < 0) d = -d; if (d/jn > jr) jr = d/jn }
    okk = (ang <= tm && cm <= tc && jr <= tj);
    printf "examples-check: %s %s: MPA %.2e deg, CM %.2e m, J %.2e rel\n", okk ? "ok  " : "FAIL", what, ang, cm, jr;
    exit okk ? 0 : 1 }' || fail=1
}

check_state 0.35 1,1,1,1
check_state 0.35 1,0.6,1,1
check_state 0.15 0.3,1,1,1
check_state 0.85 1,1,1,0.9 4
check_state 0.5 1,1,0.5,1        # exactly on a table

# The product's identity lines.
"$UPLINK" --fuel 0.35 --booms 1,1,1,1 --out "$tmp/p.csv" --tables tables/ >/dev/null
for k in spacecraft_name spacecraft_hash generator_version table_1_fuel_fraction table_1_crc32 tables_used; do
  [ -n "$(val $k "$tmp/p.csv")" ] && ok "product has $k" || bad "product lacks $k"
done
[ "$(val tables_used "$tmp/p.csv")" = 4 ] && ok "4 tables used at fuel 0.35" || bad "tables_used is not 4"
if awk -F, 'NF != 3 { exit 1 }' "$tmp/p.csv"; then ok "every line is key,value,unit"; else bad "a line is not key,value,unit"; fi

# Refusals: exit status non-zero and the message names the file.
refuse() { # description expected-file-in-message args...
  local what=$1 name=$2; shift 2
  if "$UPLINK" "$@" --out "$tmp/r.csv" >"$tmp/out" 2>"$tmp/err"; then
    bad "$what: accepted"; return
  fi
  if grep -qF -- "$name" "$tmp/err"; then ok "$what: refused ($(head -1 "$tmp/err"))"
  else bad "$what: message does not name $name: $(cat "$tmp/err")"; fi
}
H=$(val spacecraft_hash "$tmp/p.csv")
first=$(ls tables/mms-like-f*.btab | sort | head -1)   # the lowest fuel: checked first
refuse "expected hash differs" "$first" \
  --fuel 0.35 --booms 1,1,1,1 --spacecraft-hash 0x1234 --tables tables/
"$UPLINK" --fuel 0.35 --booms 1,1,1,1 --spacecraft-hash "$H" --out "$tmp/p.csv" --tables tables/ >/dev/null \
  && ok "expected hash $H accepted" || bad "expected hash $H refused"
refuse "fuel outside range" "outside" --fuel 0.05 --booms 1,1,1,1 \
  --tables tables/mms-like-f0.20.btab tables/mms-like-f0.30.btab tables/mms-like-f0.40.btab

# A table of another spacecraft: one heavier dry mass, generated here.
jq '.body.dry_mass_kg += 10' tables/mms-like.json > "$tmp/other.json"
mkdir -p "$tmp/other"
if "$BOOMTAB" gen --spacecraft "$tmp/other.json" --fuel 0.4 --out "$tmp/other/" >/dev/null 2>&1; then
  o=$(ls "$tmp"/other/*.btab | head -1)
  refuse "table of another spacecraft" "$o" --fuel 0.35 --booms 1,1,1,1 \
    --tables tables/mms-like-f0.20.btab tables/mms-like-f0.30.btab "$o" tables/mms-like-f0.50.btab
else
  bad "could not generate a table for another spacecraft"
fi
# A corrupted table (one byte flipped: CRC).
cp tables/mms-like-f0.30.btab "$tmp/corrupt.btab"
printf '\x55' | dd of="$tmp/corrupt.btab" bs=1 seek=400 conv=notrunc 2>/dev/null
refuse "corrupted table" "$tmp/corrupt.btab" --fuel 0.35 --booms 1,1,1,1 \
  --tables tables/mms-like-f0.20.btab "$tmp/corrupt.btab" tables/mms-like-f0.40.btab
# The same table twice.
refuse "duplicate fuel" tables/mms-like-f0.30.btab --fuel 0.35 --booms 1,1,1,1 \
  --tables tables/mms-like-f0.30.btab tables/mms-like-f0.40.btab tables/mms-like-f0.30.btab

[ $fail = 0 ] && echo "examples-check: all passed" || echo "examples-check: failures above"
exit $fail
