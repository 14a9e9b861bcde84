#!/usr/bin/env bash
# `boomtab simulate-attitude` / `attitude` / `locate --att` end to end: a
# simulated break (ISO times, gyro, a gap in the nutation decay, sign flips,
# fuel column) gives two segments and one event within a spin period of the
# truth, each MPA within 4 sigma of the simulator's truth (the model's MPA);
# --obs-out writes boomtab.obs/1 rows that diagnose takes unchanged; locate
# --att names the boom that broke; a pulse file has no event; bad rows and
# options are refused naming the line or option; --plots writes three PNGs;
# validate-attitude --short passes.
# Usage: attitude.sh [build/boomtab]   (from the repo root; needs jq)
set -u
B=${1:-build/boomtab}
command -v jq >/dev/null || { echo "attitude-cli-check: jq is needed"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ok()  { echo "attitude-cli-check: ok   $*"; }
bad() { echo "attitude-cli-check: FAIL $*"; fail=1; }

"$B" simulate-attitude --fuel 0.3 --event 2500.7 --booms 1,1,0.55,1 --duration 7000 --rate-hz 2 \
  --tau-s 700 --sigma-arcsec 12 --gyro --gap 2700,150 --sign-flips 0.2 --fuel-column --iso-time \
  --seed 5 --out "$tmp/brk.csv" --truth "$tmp/brk.json" 2>/dev/null || bad "simulate-attitude failed"
"$B" attitude --att "$tmp/brk.csv" --json > "$tmp/est.json" || bad "attitude failed"
if jq -e --slurpfile t "$tmp/brk.json" '
     (.segments | length) == 2 and (.events | length) == 1 and .gyro != null
     and ((.events[0].time_s - $t[0].event_time_s) | fabs) < 20' "$tmp/est.json" >/dev/null; then
  ok "break: two segments, one event within a spin period (20 s)"
else bad "break: $(jq -c '{s: (.segments|length), e: .events}' "$tmp/est.json" | head -c 300)"; fi
# Each MPA against the truth, per axis of the segment's frame, in its reported sigma.
for k in 0 1; do
  z=$(jq -r --slurpfile t "$tmp/brk.json" --argjson k $k '
        .segments[$k] as $s | $t[0].phases[$k].mpa as $m | $s.frame["e1"] as $a | $s.frame["e2"] as $b
        | ($m[0]*$s.mpa[0] + $m[1]*$s.mpa[1] + $m[2]*$s.mpa[2]) as $z
        | [ ($m[0]*$a[0] + $m[1]*$a[1] + $m[2]*$a[2]) / $z / ($s.sigma_random_deg[0] * 0.017453292519943295),
            ($m[0]*$b[0] + $m[1]*$b[1] + $m[2]*$b[2]) / $z / ($s.sigma_random_deg[1] * 0.017453292519943295) ]
        | map(fabs) | max' "$tmp/est.json")
  if awk -v z="$z" 'BEGIN { exit !(z ~ /^[0-9.e+-]+$/ && z < 4) }'; then ok "segment $((k + 1)): MPA within 4 sigma_random of the truth ($z)"
  else bad "segment $((k + 1)): MPA $z sigma from the truth"; fi
done

"$B" attitude --att "$tmp/brk.csv" --booms-after 1,1,0.55,1 --obs-out "$tmp/obs.csv" \
  --plots "$tmp/plots" > /dev/null 2>&1 || bad "attitude --obs-out/--plots failed"
if [ "$(grep -vc '^#' "$tmp/obs.csv")" = 3 ] && head -3 "$tmp/obs.csv" | grep -q '^id,fuel_fraction'; then
  ok "--obs-out: header and two rows"
else bad "--obs-out: $(cat "$tmp/obs.csv" | head -c 400)"; fi
if "$B" diagnose --obs "$tmp/obs.csv" --effects mpa_bias --folds 2 > "$tmp/diag.txt" 2>&1; then
  ok "diagnose takes the --obs-out rows unchanged"
else bad "diagnose on --obs-out rows: $(head -c 300 "$tmp/diag.txt")"; fi
for p in spin_axis nutation mpa; do
  [ -s "$tmp/plots/attitude_$p.png" ] && ok "--plots: attitude_$p.png" || bad "--plots: attitude_$p.png missing"
done

T=(--table tables/mms-like-f0.20.btab --table tables/mms-like-f0.30.btab --table tables/mms-like-f0.40.btab)
"$B" locate "${T[@]}" --att "$tmp/brk.csv" --json > "$tmp/loc.json" 2>/dev/null || bad "locate --att failed"
if jq -e '.candidates[0].boom == 3 and .no_break_probability < 0.01 and .attitude.file != null
          and ([.candidates[] | select(.mode == "severed")][0].f_b - 0.55 | fabs) < 0.01' \
     "$tmp/loc.json" >/dev/null; then ok "locate --att: boom 3 named, severed at f_b 0.55"
else bad "locate --att: $(jq -c '.candidates[:2]' "$tmp/loc.json" | head -c 400)"; fi

"$B" simulate-attitude --fuel 0.3 --kick-time 1500 --kick-deg 0.4 --duration 5000 --tau-s 600 \
  --seed 9 --out "$tmp/kick.csv" 2>/dev/null || bad "simulate-attitude (pulse) failed"
"$B" attitude --att "$tmp/kick.csv" --json > "$tmp/kick.json" || bad "attitude (pulse) failed"
if jq -e '(.events | length) == 0 and (.disturbances | length) == 1 and (.segments | length) == 1' \
     "$tmp/kick.json" >/dev/null; then ok "pulse: a nutation without an MPA change, no event"
else bad "pulse: $(jq -c '{e: .events, d: .disturbances}' "$tmp/kick.json" | head -c 300)"; fi
# No event: said so, and located as a zero shift: no break and the tips
# stay consistent, a cut half-way along a boom does not.
if ! "$B" locate "${T[@]}" --att "$tmp/kick.csv" --fuel 0.3 --json --min-probability 0 > "$tmp/nev.json" 2> "$tmp/err" ||
   ! grep -q "no event" "$tmp/err"; then bad "locate --att on a file without an event: $(cat "$tmp/err")"
elif jq -e '.attitude.event_seen == false and .no_break_probability > 0.5 and
            ([.candidates[] | .f_b] | min) == 1 and
            ([.candidates[] | [.interval_m] | flatten | min / .[-1]] | min) > 0.5' \
     "$tmp/nev.json" >/dev/null; then ok "locate --att without an event: no event said, zero shift located"
else bad "locate --att without an event: $(jq -c '{a: .attitude.event_seen, p: .no_break_probability, c: .candidates[:2]}' "$tmp/nev.json" | head -c 400)"; fi

refuse() { # what expected-substring args...
  local what=$1 want=$2; shift 2
  if "$B" "$@" > "$tmp/out" 2> "$tmp/err"; then bad "$what: accepted"
  elif grep -q -- "$want" "$tmp/err"; then ok "$what: refused ($(head -2 "$tmp/err" | tail -1 | head -c 100))"
  else bad "$what: message lacks '$want': $(cat "$tmp/err")"; fi
}
sed '40s/,0\./,0.9/' "$tmp/kick.csv" > "$tmp/norm.csv"
refuse "non-unit quaternion" "norm.csv:40: quaternion norm" attitude --att "$tmp/norm.csv"
sed '60s/^[0-9.]*,/10.000000,/' "$tmp/kick.csv" > "$tmp/order.csv"
refuse "time going back" "order.csv:60: column time" attitude --att "$tmp/order.csv"
sed 's/,[^,]*$//' "$tmp/brk.csv" > "$tmp/nofuel.csv"   # fuel_fraction is the last column
refuse "no fuel for locate --att" "give --fuel" locate "${T[@]}" --att "$tmp/nofuel.csv"
refuse "--att with --before" "--before" locate "${T[@]}" --att "$tmp/brk.csv" --before 0,0,1 --after 0,0,1
refuse "--fuel out of range" "--fuel" attitude --att "$tmp/kick.csv" --fuel 1.5
refuse "a missing file" "nosuch.csv" attitude --att "$tmp/nosuch.csv"

if "$B" validate-attitude --short > "$tmp/val.txt" 2>&1; then ok "$(tail -1 "$tmp/val.txt")"
else bad "validate-attitude --short: $(tail -5 "$tmp/val.txt")"; fi

[ $fail = 0 ] && echo "attitude-cli-check: all passed" || echo "attitude-cli-check: FAILED"
exit $fail
