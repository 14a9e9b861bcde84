#!/usr/bin/env bash
# `boomtab locate` end to end on the shipped tables: the single-boom keys,
# two booms from a sequence (identified, near the truth), an opposite pair
# from one observation (a consistent curve, two booms preferred over one),
# and the refusals (--after three times, --pair i,i, a spacecraft that is not
# the tables'), each naming the option.  Truth: `boomtab solve`, noise-free.
# Usage: locate.sh [build/boomtab]   (from the repo root; needs jq)
set -u
B=${1:-build/boomtab}
command -v jq >/dev/null || { echo "locate-cli-check: jq is needed"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ok()  { echo "locate-cli-check: ok   $*"; }
bad() { echo "locate-cli-check: FAIL $*"; fail=1; }
mpa() { "$B" solve --fuel 0.3 --booms "$1" --json | jq -r '.mpa | map(tostring) | join(",")'; }
L=58.901   # boom length of the default spacecraft (m)
M0=$(mpa 1,1,1,1)
M1=$(mpa 0.5093,1,1,1)              # boom 1 at 30.0 m
M2=$(mpa 0.5093,0.6791,1,1)         # then boom 2 at 40.0 m
T=(--table tables/mms-like-f0.20.btab --table tables/mms-like-f0.30.btab --table tables/mms-like-f0.40.btab
   --fuel 0.3 --fuel-sigma 0.01)

"$B" locate "${T[@]}" --before "$M0" --after "$M1" --json > "$tmp/one.json" || bad "single-boom locate failed"
if jq -e '(.no_break_probability < 0.01) and (.candidates[0] | has("boom") and has("mode") and has("probability")
          and has("x_m") and has("f_b") and has("interval_m")) and (.candidates[0].boom == 1) and (.pairs == [])' \
     "$tmp/one.json" >/dev/null; then ok "single boom: keys, boom 1, no pairs unless asked"
else bad "single boom: $(head -c 300 "$tmp/one.json")"; fi

"$B" locate "${T[@]}" --before "$M0" --after "$M1" --after "$M2" --json > "$tmp/seq.json" || bad "sequence failed"
if jq -e --argjson L "$L" '.sequence and ([.pairs[] | select(.booms == [1,2] and .modes == ["severed","severed"])][0]
          | .identifiable and (.x_m[0] - 30.0 | fabs) < 0.05 and (.x_m[1] - 40.0 | fabs) < 0.05
          and .fisher.rank == 2 and (.interval_m | length) == 2)' "$tmp/seq.json" >/dev/null; then
  ok "sequence: booms 1 then 2 identified at (30, 40) m"
else bad "sequence: $(jq -c '.pairs[0]' "$tmp/seq.json" | head -c 400)"; fi

"$B" locate "${T[@]}" --before "$M0" --after "$M2" --pair 2,1 --json > "$tmp/opp.json" || bad "opposite pair failed"
if jq -e '(.pairs | length) == 4 and all(.pairs[]; .identifiable == false and (.consistent_curve | length) >= 20
          and .x_m == null and (.best_on_curve_m | length) == 2)
          and .two_boom_probability > 0.5' "$tmp/opp.json" >/dev/null; then
  ok "opposite pair, one observation: consistent curves (no point answer), two booms preferred"
else bad "opposite pair: $(jq -c '{p: .two_boom_probability, i: [.pairs[].identifiable]}' "$tmp/opp.json")"; fi

refuse() { # what expected-substring args...
  local what=$1 want=$2; shift 2
  if "$B" locate "$@" > "$tmp/out" 2> "$tmp/err"; then bad "$what: accepted"
  elif grep -q -- "$want" "$tmp/err"; then ok "$what: refused ($(head -c 120 "$tmp/err"))"
  else bad "$what: message lacks '$want': $(cat "$tmp/err")"; fi
}
refuse "--after three times" "--after" "${T[@]}" --before "$M0" --after "$M1" --after "$M2" --after "$M2"
refuse "--pair 1,1" "--pair" "${T[@]}" --before "$M0" --after "$M2" --pair 1,1
jq '.body.dry_mass_kg += 1' tables/mms-like.json > "$tmp/other.json"
refuse "another spacecraft" "hash differs" "${T[@]}" --before "$M0" --after "$M2" --two-boom --spacecraft "$tmp/other.json"
refuse "sigma 0" "sigma" "${T[@]}" --before "$M0" --after "$M2" --sigma-deg 0

[ $fail = 0 ] && echo "locate-cli-check: all passed"
exit $fail
