#!/usr/bin/env bash
# Every table-reading command on spacecraft other than the shipped one
# (tests/data/spacecraft: THEMIS-like 4 booms of 20/25 m, Cluster-like 4 x
# 44 m, duo-short 2 booms of 5/6.5 m): tables generated into a temporary
# directory (never tables/), their budgets against the goals, locate finding
# a break from the model's own MPAs with the spacecraft named in its answer,
# a spacecraft file that is not the tables' refused naming both, invert
# refusing the wrong boom, report and plots for the spacecraft, and a short
# validate-locate run on the smallest one (regions from its own parts, no
# failed trial, the adjacent two-boom classes n/a on a two-boom spacecraft).
# Usage: spacecraft.sh [build/boomtab]   (from the repo root; needs jq)
set -u
B=${1:-build/boomtab}
command -v jq >/dev/null || { echo "spacecraft-cli-check: jq is needed"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ok()  { echo "spacecraft-cli-check: ok   $*"; }
bad() { echo "spacecraft-cli-check: FAIL $*"; fail=1; }
D=tests/data/spacecraft

for sc in themis-like cluster-like duo-short; do
  S=$D/$sc.json
  mkdir -p "$tmp/$sc"
  if ! "$B" gen --spacecraft "$S" --fuel 0.2 0.4 --out "$tmp/$sc/" --no-c-source > "$tmp/$sc/gen.txt"; then
    bad "$sc: gen failed: $(tail -3 "$tmp/$sc/gen.txt")"; continue
  fi
  T=(--table "$tmp/$sc/$sc-f0.20.btab" --table "$tmp/$sc/$sc-f0.40.btab")
  if "$B" inspect "$tmp/$sc/$sc-f0.40.btab" --json | jq -e --arg n "$sc" '.spacecraft_name == $n
       and (.spacecraft_hash | startswith("0x")) and all(.budget_goals[]; .met)
       and .single_break_goal_bytes == null' >/dev/null; then ok "$sc: tables meet every budget goal"
  else bad "$sc: inspect: $("$B" inspect "$tmp/$sc/$sc-f0.40.btab" | head -12)"; fi

  # Boom 2 broken at 60 % of its length, the MPAs from the full model.
  nb=$(jq '.booms | length' "$S")
  fr=$(jq -nr --argjson n "$nb" '[range($n)] | map(if . == 1 then 0.6 else 1 end) | map(tostring) | join(",")')
  ones=$(jq -nr --argjson n "$nb" '[range($n)] | map(1) | map(tostring) | join(",")')
  M0=$("$B" solve --spacecraft "$S" --fuel 0.3 --booms "$ones" --json | jq -r '.mpa | map(tostring) | join(",")')
  M2=$("$B" solve --spacecraft "$S" --fuel 0.3 --booms "$fr" --json | jq -r '.mpa | map(tostring) | join(",")')
  X2=$(jq '.booms[1].parts | map(.length_m // .diameter_m) | add * 0.6' "$S")
  if "$B" locate "${T[@]}" --fuel 0.3 --fuel-sigma 0.01 --before "$M0" --after "$M2" --json > "$tmp/$sc/loc.json" \
     && jq -e --arg n "$sc" --argjson x "$X2" '.candidates[0].boom == 2 and .consistent
          and (.candidates[] | select(.boom == 2 and .mode == "severed") | .interval_m[0] <= $x and $x <= .interval_m[1])
          and .provenance.spacecraft.name == $n and .fuel.fraction == 0.3' "$tmp/$sc/loc.json" >/dev/null; then
    ok "$sc: locate finds boom 2 at $X2 m inside its 3-sigma set, spacecraft named"
  else bad "$sc: locate: $(jq -c '{c: .candidates[0], s: .provenance.spacecraft}' "$tmp/$sc/loc.json" | head -c 500)"; fi
  if "$B" locate "${T[@]}" --fuel 0.3 --before "$M0" --after "$M2" --spacecraft tables/mms-like.json \
       > /dev/null 2> "$tmp/$sc/err"; then bad "$sc: the shipped spacecraft accepted for its tables"
  elif grep -q "'$sc'" "$tmp/$sc/err" && grep -q "'mms-like'" "$tmp/$sc/err"; then
    ok "$sc: the shipped spacecraft file refused for its tables, both named"
  else bad "$sc: refusal: $(cat "$tmp/$sc/err")"; fi
  if "$B" invert --table "$tmp/$sc/$sc-f0.40.btab" --boom 1 --before "$M0" --after "$M2" > /dev/null 2> "$tmp/$sc/err"; then
    bad "$sc: invert --boom 1 accepted a boom-2 shift"
  elif grep -q "boom 1's predicted direction\|outside the boom's curve" "$tmp/$sc/err"; then
    ok "$sc: invert refuses a boom-2 shift for boom 1 ($(grep -o "predicted direction\|outside the boom's curve" "$tmp/$sc/err"))"
  else bad "$sc: invert: $(cat "$tmp/$sc/err")"; fi
done

# report and plots for another spacecraft: its own positions, no paper numbers.
if "$B" report --spacecraft $D/themis-like.json --tables "$tmp/themis-like" > "$tmp/report.txt" \
   && grep -q 'spacecraft themis-like (hash 0x' "$tmp/report.txt" && ! grep -q '(paper:' "$tmp/report.txt" \
   && ! grep -q 'Table 1 (boom 1' "$tmp/report.txt"; then ok "report --spacecraft: no paper numbers, its own positions"
else bad "report: $(head -20 "$tmp/report.txt")"; fi
cp "$tmp/cluster-like/cluster-like-f0.20.btab" "$tmp/themis-like/themis-like-f0.30.btab"
if "$B" report --spacecraft $D/themis-like.json --tables "$tmp/themis-like" > "$tmp/report.txt" 2>&1; then
  bad "report: a table of another spacecraft accepted"
elif grep -q "REFUSED: made for spacecraft 'cluster-like' (hash 0x.*), not for 'themis-like'" "$tmp/report.txt"; then
  ok "report: a table of another spacecraft refused, both named"
else bad "report refusal: $(tail -4 "$tmp/report.txt")"; fi
mkdir -p "$tmp/plots"
if "$B" plots --spacecraft $D/duo-short.json --boom 2 --dir "$tmp/plots" > /dev/null \
   && [ -s "$tmp/plots/fig7_mpa_change.png" ] && grep -q 'duo-short boom 2' "$tmp/plots/figs.gp"; then
  ok "plots --spacecraft: figures of duo-short boom 2"
else bad "plots --spacecraft"; fi

# A short validate-locate run on the two-boom spacecraft.
V=(--table "$tmp/duo-short/duo-short-f0.20.btab" --table "$tmp/duo-short/duo-short-f0.40.btab")
"$B" validate-locate --spacecraft $D/duo-short.json "${V[@]}" --trials 400 --noise-trials 100 --pair-trials 4 --pair-search-trials 0 --json \
  > "$tmp/val.json" 2> "$tmp/val.err"
if jq -e '(.regions | map(.name)) == ["main wire, inner 3.5 %", "main wire", "main wire, outer 1.75 %", "sphere"]
     and .all.failed == 0 and .all.n == 400 and (.regions[3].tip_hardware)
     and (.goals[0].measured >= 99.0) and (.all.covered >= 392) and .noise.false_calls <= 2
     and (.pairs[0].possible | not) and .pairs[1].possible and .pairs[1].failed == 0' "$tmp/val.json" >/dev/null; then
  ok "validate-locate on duo-short: regions from its parts, no failed trial, adjacent classes n/a"
else bad "validate-locate: $(jq -c '{r: [.regions[].name], all, g: .goals[0], p: .pairs}' "$tmp/val.json" | head -c 700) $(tail -2 "$tmp/val.err")"; fi
if "$B" validate-locate "${V[@]}" --spacecraft $D/themis-like.json --trials 10 > /dev/null 2> "$tmp/err"; then
  bad "validate-locate: tables of another spacecraft accepted"
elif grep -q "hash differs" "$tmp/err"; then ok "validate-locate: tables of another spacecraft refused"
else bad "validate-locate refusal: $(cat "$tmp/err")"; fi

[ $fail = 0 ] && echo "spacecraft-cli-check: all passed"
exit $fail
