#!/usr/bin/env bash
# `boomtab locate` end to end on the shipped tables: the single-boom keys,
# the fuel used and the provenance (text and JSON), the consistency of the
# shift with the boom, two booms from a sequence (identified, near the
# truth), an opposite pair from one observation (a consistent curve, two
# booms preferred over one), and the refusals (no --fuel with several fuel
# states, --after three times, --pair i,i, a spacecraft that is not the
# tables', naming both hashes), each naming the option; `invert`'s sigma
# convention and its refusal of a shift that is not the boom's; `inspect`'s
# budgets and hash.  Truth: `boomtab solve`, noise-free.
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
M4=$(mpa 1,1,1,0.99)                # boom 4 at 58.31 m
M13=$(mpa 0.5093,1,0.6791,1)        # booms 1 and 3 (90 degrees apart) at once
T=(--table tables/mms-like-f0.20.btab --table tables/mms-like-f0.30.btab --table tables/mms-like-f0.40.btab
   --fuel 0.3 --fuel-sigma 0.01)

"$B" locate "${T[@]}" --before "$M0" --after "$M1" --json > "$tmp/one.json" || bad "single-boom locate failed"
if jq -e '(.no_break_probability < 0.01) and (.candidates[0] | has("boom") and has("mode") and has("probability")
          and has("x_m") and has("f_b") and has("interval_m")) and (.candidates[0].boom == 1) and (.pairs == [])' \
     "$tmp/one.json" >/dev/null; then ok "single boom: keys, boom 1, no pairs unless asked"
else bad "single boom: $(head -c 300 "$tmp/one.json")"; fi

if jq -e '(.fuel.fraction == 0.3) and (.fuel.source == "--fuel") and (.fuel.sigma == 0.01)
          and (.provenance.spacecraft.name == "mms-like") and (.provenance.spacecraft.hash | test("^0x[0-9a-f]{16}$"))
          and (.provenance.tables | length) == 3 and (.provenance.tool | startswith("boomtab "))
          and (.sigma_deg == 0.001) and .consistent and .candidates[0].consistency.consistent' \
     "$tmp/one.json" >/dev/null; then ok "single boom: fuel, provenance, sigma and consistency in the JSON"
else bad "single boom provenance: $(jq -c '{fuel, provenance, consistent}' "$tmp/one.json" | head -c 400)"; fi

"$B" locate "${T[@]}" --before "$M0" --after "$M1" > "$tmp/one.txt" || bad "single-boom text failed"
if grep -q '^fuel          0.300 +- 0.010 (--fuel)' "$tmp/one.txt" && grep -q '^spacecraft    mms-like (hash 0x' "$tmp/one.txt" \
   && grep -Eq '^boom 1 severed .* 3-sigma \[[0-9]+\.[0-9]{3}, [0-9]+\.[0-9]{3}\] m  consistent' "$tmp/one.txt" \
   && grep -Eq '^shift         \(-?[0-9]+\.[0-9]{6}, -?[0-9]+\.[0-9]{6}\) deg' "$tmp/one.txt"; then
  ok "single boom text: fuel, spacecraft and hash, intervals to the mm, angles to the micro-degree"
else bad "single boom text: $(head -c 600 "$tmp/one.txt")"; fi

# Booms 1 and 3 at once: no single boom explains the shift; flagged, and the
# two-boom estimate runs by itself and finds the pair.
"$B" locate "${T[@]}" --before "$M0" --after "$M13" --json > "$tmp/adj.json" || bad "adjacent pair failed"
if jq -e '(.consistent == false or .status != "ok") and (.two_boom_reason | length) > 0
          and (.pairs[0].booms == [1,3]) and .two_boom_probability > 0.5
          and (.two_boom_source | startswith("library"))' "$tmp/adj.json" >/dev/null; then
  ok "two booms 90 degrees apart: single boom flagged, the pair found by itself (in the library)"
else bad "adjacent pair: $(jq -c '{consistent, status, two_boom_reason, p: .two_boom_probability, b: .pairs[0].booms}' "$tmp/adj.json")"; fi

"$B" locate "${T[@]}" --before "$M0" --after "$M1" --after "$M2" --json > "$tmp/seq.json" || bad "sequence failed"
if jq -e --argjson L "$L" '.sequence and (.two_boom_source | startswith("library tilts")) and ([.pairs[] | select(.booms == [1,2] and .modes == ["severed","severed"])][0]
          | .identifiable and (.x_m[0] - 30.0 | fabs) < 0.05 and (.x_m[1] - 40.0 | fabs) < 0.05
          and .fisher.rank == 2 and (.interval_m | length) == 2)' "$tmp/seq.json" >/dev/null; then
  ok "sequence: booms 1 then 2 identified at (30, 40) m (the search on the library's tilts)"
else bad "sequence: $(jq -c '.pairs[0]' "$tmp/seq.json" | head -c 400)"; fi

"$B" locate "${T[@]}" --before "$M0" --after "$M2" --pair 2,1 --json > "$tmp/opp.json" || bad "opposite pair failed"
if jq -e '(.pairs | length) == 4 and all(.pairs[]; .identifiable == false and (.consistent_curve | length) >= 20
          and .x_m == null and (.best_on_curve_m | length) == 2)
          and .two_boom_probability > 0.5 and (.two_boom_source | startswith("library"))' "$tmp/opp.json" >/dev/null; then
  ok "opposite pair, one observation: consistent curves (no point answer), two booms preferred (library)"
else bad "opposite pair: $(jq -c '{p: .two_boom_probability, i: [.pairs[].identifiable]}' "$tmp/opp.json")"; fi

refuse() { # what expected-substring args...
  local what=$1 want=$2; shift 2
  if "$B" locate "$@" > "$tmp/out" 2> "$tmp/err"; then bad "$what: accepted"
  elif grep -q -- "$want" "$tmp/err"; then ok "$what: refused ($(head -c 120 "$tmp/err"))"
  else bad "$what: message lacks '$want': $(cat "$tmp/err")"; fi
}
refuse "no --fuel with three fuel states" "--fuel is required" --table tables/mms-like-f0.20.btab \
  --table tables/mms-like-f0.30.btab --before "$M0" --after "$M1"
refuse "--fuel outside the tables" "outside the tables' fuel" --table tables/mms-like-f0.20.btab \
  --table tables/mms-like-f0.30.btab --fuel 0.05 --before "$M0" --after "$M1"
refuse "--after three times" "--after" "${T[@]}" --before "$M0" --after "$M1" --after "$M2" --after "$M2"
refuse "--pair 1,1" "--pair" "${T[@]}" --before "$M0" --after "$M2" --pair 1,1
jq '.body.dry_mass_kg += 1' tables/mms-like.json > "$tmp/other.json"
refuse "another spacecraft" "hash differs" "${T[@]}" --before "$M0" --after "$M2" --two-boom --spacecraft "$tmp/other.json"
if grep -o '0x[0-9a-f]\{16\}' "$tmp/err" | sort -u | wc -l | grep -q '^2$'; then ok "another spacecraft: both hashes named"
else bad "another spacecraft: $(cat "$tmp/err")"; fi
refuse "another spacecraft, one boom" "hash differs" "${T[@]}" --before "$M0" --after "$M1" --spacecraft "$tmp/other.json"
refuse "sigma 0" "sigma" "${T[@]}" --before "$M0" --after "$M2" --sigma-deg 0

# invert: --sigma-deg is the MPA 1-sigma per axis (Delta PHI = 2 x 3 sigma),
# --phi-3sigma-deg the Delta PHI itself; a shift that is not the boom's is
# refused, or flagged with --force.
INV=(--table tables/mms-like-f0.30.btab)
d1=$("$B" invert "${INV[@]}" --boom 1 --phi-deg 1.0 --sigma-deg 0.001 --json | jq '.dphi_deg')
d2=$("$B" invert "${INV[@]}" --boom 1 --phi-deg 1.0 --phi-3sigma-deg 0.006 --json | jq '.dphi_deg')
if awk -v a="$d1" -v b="$d2" 'BEGIN { exit !((a - 0.006)^2 < 1e-18 && (b - 0.006)^2 < 1e-18) }'; then
  ok "invert: --sigma-deg 0.001 and --phi-3sigma-deg 0.006 both give Delta PHI 0.006 deg"
else bad "invert sigma: $d1 $d2"; fi
if "$B" invert "${INV[@]}" --boom 2 --before "$M0" --after "$M4" > "$tmp/out" 2> "$tmp/err"; then
  bad "invert --boom 2 with boom 4 broken: accepted"
elif grep -q "across boom 2's predicted direction" "$tmp/err"; then ok "invert: a boom-4 shift refused for --boom 2"
else bad "invert wrong boom: $(cat "$tmp/err")"; fi
if "$B" invert "${INV[@]}" --boom 2 --before "$M0" --after "$M4" --force --json | jq -e '.consistency.consistent == false
     and .consistency.chi2_across > 9' >/dev/null \
   && "$B" invert "${INV[@]}" --boom 4 --before "$M0" --after "$M4" --json | jq -e '.consistency.consistent' >/dev/null; then
  ok "invert: --force flags it in the JSON; the right boom is consistent"
else bad "invert --force / right boom"; fi

# inspect: every budget with its goal, the hash with 0x.
"$B" inspect tables/mms-like-f0.30.btab > "$tmp/insp.txt"
if grep -q 'hash 0x[0-9a-f]\{16\})' "$tmp/insp.txt" && [ "$(grep -cE '^  (tilt|cm|inertia) .* goal .* ok$' "$tmp/insp.txt")" = 3 ] \
   && "$B" inspect tables/mms-like-f0.30.btab --json | jq -e '(.spacecraft_hash | startswith("0x")) and all(.budget_goals[]; .met)' >/dev/null; then
  ok "inspect: three budgets against their goals, hash as 0x"
else bad "inspect: $(cat "$tmp/insp.txt")"; fi

[ $fail = 0 ] && echo "locate-cli-check: all passed"
exit $fail
