#!/usr/bin/env bash
# `boomtab synth`, `diagnose`, `validate-diagnosis` and `bench-diagnose` end
# to end: the report's provenance and per-row keys, observations of another
# spacecraft refused naming the file and line, every hostile option refused
# naming the option (never clamped, never a library's own text), and writes
# that cannot happen failing with the file named.
# Usage: diagnose.sh [build/boomtab]   (from the repo root; needs jq)
set -u
B=${1:-build/boomtab}
command -v jq >/dev/null || { echo "diagnose-cli-check: jq is needed"; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ok()  { echo "diagnose-cli-check: ok   $*"; }
bad() { echo "diagnose-cli-check: FAIL $*"; fail=1; }
# refused NAME PATTERN COMMAND...: exits non-zero, says PATTERN, no bare library text
refused() {
  local name=$1 pat=$2 out
  shift 2
  if out=$("$@" 2>&1); then bad "$name: exit 0"; return; fi
  if ! grep -qF -- "$pat" <<<"$out"; then bad "$name: no \"$pat\" in: $(head -c 300 <<<"$out")"; return; fi
  if grep -qE 'terminate called|stol|stod|basic_filebuf|what\(\)|Aborted' <<<"$out"; then
    bad "$name: library text: $(head -c 300 <<<"$out")"; return
  fi
  ok "$name"
}

O="$tmp/o.csv"
"$B" synth --effect body_cm_offset --param dx=0.003 --param dy=-0.002 --random 30 --seed 2 \
  --time-span 100 --spin-rpm 2.5,3.5 --out "$O" --truth "$tmp/t.json" >/dev/null || bad "synth failed"
if grep -q '^# spacecraft_hash: 0x' "$O" && jq -e '.spacecraft_hash | startswith("0x")' "$tmp/t.json" >/dev/null
then ok "synth declares the spacecraft"; else bad "synth: no spacecraft_hash"; fi

"$B" diagnose --obs "$O" --json "$tmp/d.json" --threads 2 >"$tmp/d.txt" || bad "diagnose failed"
if jq -e --arg o "$O" '.format == "boomtab.diagnosis/2" and (.tool.version | length) > 0
      and (.spacecraft.hash | startswith("0x")) and .inputs[0] == $o and (.rows | length) == 30
      and (.rows[0].before_deg | length) == 2 and (.rows[0].after_deg | length) == 2
      and (.verdict.explained | type) == "boolean" and .verdict.effect == "body_cm_offset"
      and .gap.time.has_time' "$tmp/d.json" >/dev/null
then ok "diagnose: provenance, per-row residuals, verdict, time axis"
else bad "diagnose json: $(jq -c '{format, tool, spacecraft, verdict: .verdict.effect}' "$tmp/d.json" | head -c 300)"; fi
grep -q '^verdict: explained by body_cm_offset' "$tmp/d.txt" && ok "diagnose: text verdict" \
  || bad "diagnose text: $(grep verdict "$tmp/d.txt")"

# Observations of another spacecraft (the same four booms): the hash line.
"$B" synth --spacecraft tests/data/spacecraft/cluster-like.json --effect none --random 20 \
  --out "$tmp/c.csv" >/dev/null || bad "synth cluster-like failed"
line=$(grep -n '^# spacecraft_hash' "$tmp/c.csv" | cut -d: -f1)
refused "another spacecraft's observations" "c.csv:$line: spacecraft_hash" "$B" diagnose --obs "$tmp/c.csv"

refused "--threads 100000" "--threads: \"100000\": must be an integer in 1.." "$B" diagnose --obs "$O" --threads 100000
refused "--threads 0" "--threads: \"0\": must be an integer in 1.." "$B" diagnose --obs "$O" --threads 0
refused "--folds 0" "--folds" "$B" diagnose --obs "$O" --folds 0
refused "--folds above rows" "--folds 31: must be in 2..30" "$B" diagnose --obs "$O" --folds 31
refused "--effects trailing comma" "--effects" "$B" diagnose --obs "$O" --effects mpa_bias,
refused "--effects empty item" "empty item" "$B" diagnose --obs "$O" --effects mpa_bias,,body_products
refused "--effects twice" "listed twice" "$B" diagnose --obs "$O" --effects mpa_bias,mpa_bias
refused "--effects unknown" "unknown effect" "$B" diagnose --obs "$O" --effects tilt
refused "--max-added -1" "--max-added" "$B" diagnose --obs "$O" --max-added -1
refused "--json unwritable" "$tmp/missing/d.json" "$B" diagnose --obs "$O" --json "$tmp/missing/d.json"
refused "--obs a directory" "$tmp" "$B" diagnose --obs "$tmp"
refused "synth --noise-deg inf" "--noise-deg" "$B" synth --effect none --random 5 --noise-deg inf --out "$tmp/x.csv"
refused "synth --noise-deg nan" "--noise-deg" "$B" synth --effect none --random 5 --noise-deg nan --out "$tmp/x.csv"
refused "synth --noise-deg 0" "--noise-deg" "$B" synth --effect none --random 5 --noise-deg 0 --out "$tmp/x.csv"
refused "synth --random 0" "--random" "$B" synth --effect none --random 0 --out "$tmp/x.csv"
refused "synth --fuel-range trailing comma" "--fuel-range" "$B" synth --effect none --random 5 --fuel-range 0.1, --out "$tmp/x.csv"
refused "synth --broken-fraction nan" "--broken-fraction" "$B" synth --effect none --random 5 --broken-fraction nan --out "$tmp/x.csv"
refused "synth --out unwritable" "$tmp/missing/x.csv" "$B" synth --effect none --random 5 --out "$tmp/missing/x.csv"
refused "synth --truth unwritable" "$tmp/missing/t.json" "$B" synth --effect none --random 5 --out "$tmp/y.csv" --truth "$tmp/missing/t.json"
refused "validate --threads 0" "--threads: \"0\": must be an integer in 1.." "$B" validate-diagnosis --quick --threads 0
refused "bench --rows trailing comma" "--rows" "$B" bench-diagnose --rows 100,

"$B" validate-diagnosis --quick --only 0 --threads 1 >"$tmp/v.txt" 2>&1 || bad "validate-diagnosis --only 0 failed: $(tail -3 "$tmp/v.txt")"
grep -q '^validate-diagnosis: 1 data sets' "$tmp/v.txt" && ok "validate-diagnosis --only 0" \
  || bad "validate-diagnosis --only: $(head -2 "$tmp/v.txt")"

[ "$fail" = 0 ] && echo "diagnose-cli-check: all passed"
exit "$fail"
