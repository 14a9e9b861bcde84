#!/usr/bin/env bash
# The hostile-input suite (`make hostile-check`, part of `make test`): the
# tool as an adversarial user of a ground pipeline would drive it, one case
# per finding of the hostile-input review, each failing if the finding comes
# back.  Groups (README "Hostile input"):
#   shell   no shell anywhere: hostile directory names for plots, locate-plots
#           and diagnose --plots run nothing and the plots land where asked
#   names   names that become file names are checked at load, before any work
#   json    strict JSON: duplicate keys and out-of-range numbers name the path
#   writes  atomic, unambiguous writes: collisions refused before any work,
#           one run at a time per directory, full disks and signals leave the
#           old files and no temporary, every write failure is an exit != 0
#   reads   bounded reads: directories, devices, FIFOs, oversized files
#   options every numeric option validated: no NaN, no empty value, no
#           trailing comma, threads bounded, nothing clamped or defaulted
#   cli     command-line conventions: --fuel lists, --out forms, help defaults
#   errors  one error path: "boomtab: <command>: ..." on one line, never a
#           library's bare text (checked over every case's stderr at the end)
# Usage: tests/cli/hostile/run.sh [build/boomtab]   (from the repository root)
set -u
B=$(realpath "${1:-build/boomtab}")
ROOT=$(pwd)
T="$ROOT/tables/mms-like-f0.30.btab"
SC="$ROOT/tests/data/spacecraft/duo-short.json"
tmp=$(mktemp -d /tmp/boomtab-hostile.XXXXXX)
mounted=""
cleanup() {
  [ -n "$mounted" ] && umount "$mounted" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT
mkdir -p "$tmp/work" "$tmp/log"
cd "$tmp/work" || exit 1
fails=0 passes=0
ok() { passes=$((passes + 1)); echo "hostile: ok   $*"; }
bad() { fails=$((fails + 1)); echo "hostile: FAIL $*"; }

# run ID CMD...: runs with a time limit; leaves $tmp/log/ID.{out,err}, $rc, $secs.
run() {
  local id=$1 t0 t1
  shift
  t0=$(date +%s.%N)
  timeout 120 "$@" > "$tmp/log/$id.out" 2> "$tmp/log/$id.err"
  rc=$?
  t1=$(date +%s.%N)
  secs=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }')
}
err() { head -c 300 "$tmp/log/$1.err" | tr '\n' '|'; }

# refuse ID WANT CMD...: exit status 1..125 (not a crash, signal or time-out),
# WANT in the last line of stderr (the error; progress lines may come before
# it, CLI11's "Run with --help" after it), which begins with "boomtab: ",
# within 20 s.
refuse() {
  local id=$1 want=$2
  shift 2
  run "$id" "$@"
  local first
  first=$(grep -v "^Run with --help for more information.$" "$tmp/log/$id.err" | tail -n 1)
  if [ "$rc" = 0 ]; then bad "$id: accepted: $*"
  elif [ "$rc" -ge 124 ]; then bad "$id: exit status $rc (crash, signal or time-out): $(err "$id")"
  elif [[ "$first" != "boomtab: "* ]]; then bad "$id: message lacks the 'boomtab: ' prefix: $(err "$id")"
  elif ! grep -qF -- "$want" <<< "$first"; then bad "$id: message lacks '$want': $(err "$id")"
  elif awk -v s="$secs" 'BEGIN { exit !(s > 20) }'; then bad "$id: refused only after $secs s"
  else ok "$id: $(head -c 150 <<< "$first")"; fi
}

# accept ID CMD...: exit status 0.
accept() {
  local id=$1
  shift
  run "$id" "$@"
  if [ "$rc" = 0 ]; then ok "$id"; else bad "$id: exit $rc: $(err "$id")"; fi
}

# A spacecraft description: duo-short with sed expression $2 applied.
sc() { sed -e "$2" "$SC" > "$tmp/$1.json"; echo "$tmp/$1.json"; }

hash_of() { "$B" inspect --json "$1" | sed -n 's/.*"spacecraft_hash": "\(.*\)".*/\1/p'; }

# ===================================================================== shell
# A directory name that would run `touch EXECUTED` if it reached a shell or
# broke a gnuplot string: single and double quotes, $(), backticks, spaces,
# a newline.
H="$tmp/p';touch EXECUTED;' \"q\$(touch EXECUTED)\`touch EXECUTED\`"$'\n'"z"
mkdir -p "$H"
# locate-plots takes about a minute: it runs beside the other cases.
( timeout 600 "$B" locate-plots --dir "$H/lp" $(printf -- '--table %s ' "$ROOT"/tables/mms-like-f*.btab) > "$tmp/log/shell-locate-plots.out" \
    2> "$tmp/log/shell-locate-plots.err"; echo $? > "$tmp/lp.rc" ) &
lp_pid=$!

accept shell-plots "$B" plots --dir "$H/plots"
count() { local n=0 f; for f in "$@"; do [ -f "$f" ] && n=$((n + 1)); done; echo $n; }
n=$(count "$H/plots"/fig3_boom_mass_cm.png "$H/plots"/fig7_mpa_change.png "$H/plots"/fig7_dx_3sigma.png)
[ "$n" = 3 ] && ok "shell-plots: the three PNGs are in the hostile directory" || bad "shell-plots: $n of 3 PNGs"
if grep -q "touch" "$H/plots/figs.gp"; then bad "shell-plots: the script holds the directory name"
else ok "shell-plots: the script names its files relative to the plot directory"; fi
if (cd "$H/plots" && gnuplot figs.gp 2>/dev/null); then ok "shell-plots: the script reruns by hand from its directory"
else bad "shell-plots: the saved script does not rerun"; fi
ls -A "$H/plots" | grep -q "\.part" && bad "shell-plots: a partial output is left" || ok "shell-plots: no partial output left"

"$B" synth --effect none --random 30 --seed 3 --out "$tmp/obs.csv" > /dev/null 2>&1
accept shell-diagnose "$B" diagnose --obs "$tmp/obs.csv" --plots "$H/diag"
n=$(count "$H/diag"/diagnosis_directions.png "$H/diag"/diagnosis_candidates.png \
  "$H/diag"/diagnosis_vs_fuel_time.png "$H/diag"/diagnosis_vs_break.png)
[ "$n" = 4 ] && ok "shell-diagnose: the four PNGs are in the hostile directory" || bad "shell-diagnose: $n of 4 PNGs"

if grep -rnE "\bsystem\(|\bpopen *\(|\bexec[lv]p?e? *\(" "$ROOT/gen" > "$tmp/sys.txt"; then
  bad "shell-source: a shell call in gen/: $(head -3 "$tmp/sys.txt" | tr '\n' '|')"
else ok "shell-source: no system(), popen() or exec in gen/ (gnuplot: posix_spawnp, gen/io/gnuplot.cpp)"; fi

# ===================================================================== names
for c in "dots|../../escaped" "slash|a/b" "hidden|.hidden" "space|a b" "quote|a'b" "dollar|\$(touch EXECUTED)" \
         "ctl|esc\\\\u001b[2J" "nul|a\\\\u0000b" "utf8|caf\\\\u00e9" "long|$(printf 'n%.0s' {1..64})" "empty|"; do
  id=${c%%|*} name=${c#*|}
  f=$(sc "name-$id" "s|\"name\": \"duo-short\"|\"name\": \"$name\"|")
  refuse "names-$id" '$.name: must be 1 to 63 characters' "$B" gen --fuel 0.3 --spacecraft "$f" --out "$tmp/names/"
done
[ -e "$tmp/names" ] && bad "names: the output directory was created before the name was checked" \
  || ok "names: refused before any work (no output directory created)"
find "$tmp" -name "*escaped*" | grep -q . && bad "names: a file escaped the output directory" || ok "names: nothing written outside --out"
long63=$(printf 'n%.0s' {1..63})
f=$(sc name-63 "s|\"name\": \"duo-short\"|\"name\": \"$long63\"|")
accept names-63 "$B" gen --fuel 0.3 --spacecraft "$f" --out "$tmp/n63/" --no-c-source
[ -f "$tmp/n63/$long63-f0.30.btab" ] && ok "names-63: a 63-byte name is a file name" || bad "names-63: no table"

# ====================================================================== json
f=$(sc dup-mass 's|"dry_mass_kg": 22.0,|"dry_mass_kg": 22.0, "dry_mass_kg": 5000.0,|')
refuse json-dup-mass "$f: \$.body.dry_mass_kg: duplicate key" "$B" solve --fuel 0.3 --spacecraft "$f"
f=$(sc dup-format 's|"format": "boomtab.spacecraft/1",|"format": "x", "format": "boomtab.spacecraft/1",|')
refuse json-dup-format '$.format: duplicate key' "$B" gen --fuel 0.3 --spacecraft "$f" --out "$tmp/j/"
f=$(sc dup-booms 's|"booms": \[|"booms": [], "booms": [|')
refuse json-dup-booms '$.booms: duplicate key' "$B" solve --fuel 0.3 --spacecraft "$f"
f=$(sc dup-deep 's|"diameter_m": 0.05, "mass_kg": 0.03}\]}$|"diameter_m": 0.05, "mass_kg": 0.03, "mass_kg": 9}]}|')
refuse json-dup-deep '$.booms[1].parts[1].mass_kg: duplicate key' "$B" solve --fuel 0.3 --spacecraft "$f"
f=$(sc big 's|"dry_mass_kg": 22.0,|"dry_mass_kg": 1e400,|')
refuse json-1e400 "$f: \$.body.dry_mass_kg: number out of range" "$B" solve --fuel 0.3 --spacecraft "$f"
f=$(sc big-array 's|"dry_cm_m": \[0.002, 0.001, 0.15\]|"dry_cm_m": [0.002, -1e999, 0.15]|')
refuse json-1e999-array '$.body.dry_cm_m[1]: number out of range' "$B" solve --fuel 0.3 --spacecraft "$f"
f=$(sc subnormal 's|"dry_cm_m": \[0.002, 0.001, 0.15\]|"dry_cm_m": [1e-310, 0.001, 0.15]|')
accept json-subnormal "$B" solve --fuel 0.3 --spacecraft "$f"
{ printf '\xef\xbb\xbf'; cat "$SC"; } > "$tmp/bom.json"
accept json-bom "$B" solve --fuel 0.3 --spacecraft "$tmp/bom.json"
f=$(sc syntax 's|"dry_mass_kg": 22.0,|"dry_mass_kg" 22.0,|')
refuse json-syntax "$f:6:22: not valid JSON: syntax error" "$B" solve --fuel 0.3 --spacecraft "$f"
f=$(sc badutf 's|"x-note": "Of|"x-note": "\xff Of|')
refuse json-utf8 "not valid JSON" "$B" solve --fuel 0.3 --spacecraft "$f"
f=$(sc deep "s|\"x-note\": \"[^\"]*\"|\"x-note\": $(printf '[%.0s' {1..200})$(printf ']%.0s' {1..200})|")
refuse json-deep 'nested deeper than 64 levels' "$B" solve --fuel 0.3 --spacecraft "$f"

# ==================================================================== writes
refuse writes-collision "0.301 and 0.304 would both be written to $tmp/w1/mms-like-f0.30.btab" \
  "$B" gen --fuel 0.301 0.304 --out "$tmp/w1/"
[ -e "$tmp/w1" ] && bad "writes-collision: work began (directory created)" || ok "writes-collision: refused before any work"
refuse writes-stem-many "is one file stem but 2 fuel states" "$B" gen --fuel 0.2 0.4 --out "$tmp/w2/s"
refuse writes-file-many "is one file but 2 fuel states" "$B" gen --fuel 0.2 0.4 --out "$tmp/w2/s.btab"
refuse writes-twice "0.3 is given twice" "$B" gen --fuel 0.3 0.30 --out "$tmp/w2/"
# One run at a time per directory: a run finds the directory locked, says
# so, waits, and writes when the lock is released.
mkdir -p "$tmp/w3"
flock "$tmp/w3" sleep 3 &
holder=$!
sleep 0.5
run writes-lock "$B" gen --fuel 0.3 --out "$tmp/w3/" --no-c-source
wait $holder
if [ "$rc" = 0 ] && grep -q "waiting for another boomtab run" "$tmp/log/writes-lock.err" \
   && awk -v s="$secs" 'BEGIN { exit !(s >= 2) }' && [ -f "$tmp/w3/mms-like-f0.30.btab" ]; then
  ok "writes-lock: waited ${secs} s for the lock, said so, then wrote"
else bad "writes-lock: rc $rc, ${secs} s: $(err writes-lock)"; fi
# Two runs into one directory, two spacecraft of one name: the directory
# ends up with one run's tables, never a mix.
other=$(sc same-name 's|"dry_mass_kg": 22.0,|"dry_mass_kg": 23.0,|')
f=$(sc same-name-a 's|"dry_mass_kg": 22.0,|"dry_mass_kg": 22.5,|')
( "$B" gen --fuel 0.1 0.2 0.3 0.4 0.5 0.6 --spacecraft "$f" --out "$tmp/w4/" --no-c-source > /dev/null 2>&1 ) &
a=$!
( "$B" gen --fuel 0.1 0.2 0.3 0.4 0.5 0.6 --spacecraft "$other" --out "$tmp/w4/" --no-c-source > /dev/null 2>&1 ) &
b=$!
wait $a $b
hashes=$(for t in "$tmp/w4"/*.btab; do hash_of "$t"; done | sort -u | wc -l)
n=$(ls "$tmp/w4"/*.btab | wc -l)
[ "$n" = 6 ] && [ "$hashes" = 1 ] && ok "writes-concurrent: two runs, one spacecraft's 6 tables" \
  || bad "writes-concurrent: $n tables of $hashes spacecraft"
# A full disk: the write fails naming the file, exit != 0, the old tables
# stay as they were, no temporary is left.  A file-size limit stands in
# everywhere; a small tmpfs too where mounting is possible (root).
mkdir -p "$tmp/w5"
"$B" gen --fuel 0.1 0.2 --out "$tmp/w5/" > /dev/null 2>&1
sum0=$(cat "$tmp/w5"/* | md5sum)
( ulimit -f 4; exec "$B" gen --fuel 0.1 0.2 --spacecraft "$SC" --out "$tmp/w5/" ) \
  > "$tmp/log/writes-fsize.out" 2> "$tmp/log/writes-fsize.err"
rc=$?
if [ "$rc" != 0 ] && [ "$rc" -lt 124 ] && grep -q "$tmp/w5/.*: cannot write: File too large" "$tmp/log/writes-fsize.err" \
   && [ "$(cat "$tmp/w5"/* | md5sum)" = "$sum0" ] && ! ls -A "$tmp/w5" | grep -q boomtab-; then
  ok "writes-fsize: $(tail -n 1 "$tmp/log/writes-fsize.err" | head -c 140)"
else bad "writes-fsize: rc $rc: $(err writes-fsize) $(ls -A "$tmp/w5" | tr '\n' ' ')"; fi
mkdir -p "$tmp/full"
if [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=48k tmpfs "$tmp/full" 2>/dev/null; then
  mounted="$tmp/full"
  "$B" gen --fuel 0.1 --out "$tmp/full/" --no-c-source > /dev/null 2>&1
  sum0=$(md5sum < "$tmp/full/mms-like-f0.10.btab")
  run writes-enospc "$B" gen --fuel 0.1 0.2 0.3 0.4 --out "$tmp/full/"
  if [ "$rc" != 0 ] && [ "$rc" -lt 124 ] && grep -q "No space left on device" "$tmp/log/writes-enospc.err" \
     && [ "$(md5sum < "$tmp/full/mms-like-f0.10.btab")" = "$sum0" ] && [ "$(ls -A "$tmp/full")" = "mms-like-f0.10.btab" ]; then
    ok "writes-enospc: $(tail -n 1 "$tmp/log/writes-enospc.err" | head -c 140)"
  else bad "writes-enospc: rc $rc: $(err writes-enospc) [$(ls -A "$tmp/full" | tr '\n' ' ')]"; fi
  umount "$tmp/full" && mounted=""
  # plots on a disk with room for the data but not the PNGs: gnuplot's
  # failed write is caught (no PNG without its end), no partial file stays.
  mount -t tmpfs -o size=160k tmpfs "$tmp/full" && mounted="$tmp/full"
  run writes-plots-full "$B" plots --dir "$tmp/full/p"
  if [ "$rc" != 0 ] && [ "$rc" -lt 124 ] && ! ls -A "$tmp/full/p" | grep -qE "\.png|\.part|boomtab-"; then
    ok "writes-plots-full: $(tail -n 1 "$tmp/log/writes-plots-full.err" | head -c 140)"
  else bad "writes-plots-full: rc $rc: $(err writes-plots-full) [$(ls -A "$tmp/full/p" | tr '\n' ' ')]"; fi
  umount "$tmp/full" && mounted=""
else
  echo "hostile: note writes-enospc not run (mounting a tmpfs needs root); writes-fsize covers the path"
fi
# Standard output that cannot be written is an error, not exit 0.
for c in "solve|solve --fuel 0.3 --json" "inspect|inspect --json $T" "sweep|sweep --boom 1 --fuel 0.3 --n 50"; do
  id=${c%%|*}
  # shellcheck disable=SC2086
  "$B" ${c#*|} > /dev/full 2> "$tmp/log/writes-stdout-$id.err"
  rc=$?
  if [ "$rc" != 0 ] && grep -q "standard output: cannot write: No space left on device" "$tmp/log/writes-stdout-$id.err"; then
    ok "writes-stdout-$id: > /dev/full is exit $rc"
  else bad "writes-stdout-$id: rc $rc: $(err "writes-stdout-$id")"; fi
done
# SIGINT or SIGTERM while tables are being built: nothing is written, no
# temporary is left, the old tables stay.
for sig in INT TERM; do
  mkdir -p "$tmp/sig$sig"
  "$B" gen --fuel 0.1 --out "$tmp/sig$sig/" --no-c-source > /dev/null 2>&1
  sum0=$(md5sum < "$tmp/sig$sig/mms-like-f0.10.btab")
  # (a background job of a script starts with SIGINT ignored: reset it)
  env --default-signal=INT "$B" gen --fuel 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1.0 --pairs \
    --out "$tmp/sig$sig/" > /dev/null 2>&1 &
  p=$!
  sleep 2
  kill -s $sig $p
  wait $p
  rc=$?
  if [ "$rc" -gt 128 ] && [ "$(ls -A "$tmp/sig$sig")" = "mms-like-f0.10.btab" ] \
     && [ "$(md5sum < "$tmp/sig$sig/mms-like-f0.10.btab")" = "$sum0" ]; then
    ok "writes-sig$sig: interrupted run (exit $rc) left the old table and nothing else"
  else bad "writes-sig$sig: rc $rc, directory: $(ls -A "$tmp/sig$sig" | tr '\n' ' ')"; fi
done
# A symbolic link where a table goes is replaced by the table; what it
# pointed to is not written through.
mkdir -p "$tmp/w7"
echo "victim" > "$tmp/victim"
ln -s "$tmp/victim" "$tmp/w7/mms-like-f0.30.btab"
accept writes-symlink "$B" gen --fuel 0.3 --out "$tmp/w7/" --no-c-source
[ "$(cat "$tmp/victim")" = victim ] && [ -f "$tmp/w7/mms-like-f0.30.btab" ] && [ ! -L "$tmp/w7/mms-like-f0.30.btab" ] \
  && ok "writes-symlink: the link was replaced, its target untouched" || bad "writes-symlink: the target was written through"
mkdir -p "$tmp/w6/z.btab"
refuse writes-into-dir "$tmp/w6/z.btab is a directory, not a file to write" "$B" gen --fuel 0.3 --out "$tmp/w6/z"
refuse opt-empty-path "--spacecraft: empty value" "$B" gen --fuel 0.3 --spacecraft '' --out "$tmp/o/"
refuse opt-empty-effects "--effects: empty value" "$B" diagnose --obs "$tmp/obs.csv" --effects ''
if [ "$(id -u)" = 0 ] && mount -t tmpfs -o size=64k,ro tmpfs "$tmp/full" 2>/dev/null; then
  mounted="$tmp/full"
  refuse writes-readonly "cannot write into the directory: Read-only file system" "$B" gen --fuel 0.3 --out "$tmp/full/"
  umount "$tmp/full" && mounted=""
fi

# ===================================================================== reads
mkfifo "$tmp/fifo"
ln -s /dev/zero "$tmp/zero-link.btab"
truncate -s 400M "$tmp/huge.btab"
head -c 1048577 /dev/zero | tr '\0' ' ' > "$tmp/huge.json"
refuse reads-zero-inspect "/dev/zero: not a regular file" "$B" inspect /dev/zero
refuse reads-urandom-eval "/dev/urandom: not a regular file" "$B" eval --table /dev/urandom
refuse reads-link-locate "zero-link.btab: not a regular file" "$B" locate --table "$tmp/zero-link.btab" --before 0,0,1 --after 0,0,1
refuse reads-dir-invert "$tmp: not a regular file (a directory)" "$B" invert --table "$tmp" --boom 1 --phi-deg 0.5
refuse reads-fifo-table "fifo: not a regular file" "$B" inspect "$tmp/fifo"
refuse reads-huge-table "larger than the limit of" "$B" inspect "$tmp/huge.btab"
refuse reads-missing "no-such.btab: cannot open the table" "$B" inspect "$tmp/no-such.btab"
refuse reads-sc-zero "/dev/zero: not a regular file" "$B" solve --fuel 0.3 --spacecraft /dev/zero
refuse reads-sc-dir "$tmp: not a regular file (a directory)" "$B" gen --fuel 0.3 --spacecraft "$tmp" --out "$tmp/r/"
refuse reads-sc-fifo "fifo: not a regular file" "$B" solve --fuel 0.3 --spacecraft "$tmp/fifo"
refuse reads-att-dir "$tmp: not a regular file (a directory), expected an attitude telemetry" "$B" attitude --att "$tmp"
refuse reads-att-zero "/dev/zero: not a regular file (a device, pipe or socket), expected an attitude telemetry" "$B" attitude --att /dev/zero
refuse reads-sc-huge "larger than the limit of 1048576 bytes" "$B" solve --fuel 0.3 --spacecraft "$tmp/huge.json"
head -c 400 "$T" > "$tmp/trunc.btab"
refuse reads-truncated "trunc.btab: " "$B" eval --table "$tmp/trunc.btab"

# =================================================================== options
refuse opt-threads-huge "--threads: \"100000\": must be an integer in 1.." "$B" diagnose --threads 100000 --obs "$tmp/obs.csv"
refuse opt-threads-zero "--threads" "$B" validate-locate --threads 0 --trials 5
refuse opt-threads-vd "--threads" "$B" validate-diagnosis --threads 100000 --quick
for v in "empty|" "nan|nan" "inf|inf" "huge|1e400" "above|1.5" "below|-0.1" "junk|0.3x" "hex|0x1p-2" "blank| 0.3"; do
  id=${v%%|*} x=${v#*|}
  refuse "opt-fuel-$id" "--fuel" "$B" solve --fuel "$x"
done
refuse opt-locate-fuel-nan "--fuel" "$B" locate --table "$T" --before 0,0,1 --after 0,0,1 --fuel nan
refuse opt-locate-sigma-nan "--sigma-deg" "$B" locate --table "$T" --before 0,0,1 --after 0,0,1 --sigma-deg nan
refuse opt-locate-model-nan "--model-sigma-deg" "$B" locate --table "$T" --before 0,0,1 --after 0,0,1 --model-sigma-deg nan
refuse opt-locate-prior "--prior-no-break" "$B" locate --table "$T" --before 0,0,1 --after 0,0,1 --prior-no-break 1
refuse opt-locate-after-comma "--after" "$B" locate --table "$T" --before 0,0,1 --after 0,0,1,
refuse opt-gen-fuel-empty "--fuel" "$B" gen --fuel '' --out "$tmp/o/"
refuse opt-gen-fuel-comma "--fuel" "$B" gen --fuel 0.1, --out "$tmp/o/"
for v in "trailing|1,1,1,1," "leading|,1,1,1,1" "double|1,,1,1" "empty|" "nan|1,nan,1,1" "count|1,1,1"; do
  id=${v%%|*} x=${v#*|}
  refuse "opt-booms-$id" "--booms" "$B" solve --fuel 0.3 --booms "$x"
done
refuse opt-eval-booms-comma "--booms" "$B" eval --table "$T" --booms 1,1,1,1,
refuse opt-eval-undeployed "--undeployed" "$B" eval --table "$T" --undeployed 1,
refuse opt-invert-sigma "--sigma-deg" "$B" invert --table "$T" --boom 1 --phi-deg 0.5 --sigma-deg -1
refuse opt-invert-phi "--phi-deg" "$B" invert --table "$T" --boom 1 --phi-deg nan
refuse opt-invert-before "--before" "$B" invert --table "$T" --boom 1 --before 0,0,1, --after 0,0.01,1
refuse opt-sweep-n "--n" "$B" sweep --boom 1 --fuel 0.3 --n 0
refuse opt-sweep-boom "--boom" "$B" sweep --boom 9 --fuel 0.3
refuse opt-knots "--knots-main-wire" "$B" gen --fuel 0.3 --knots-main-wire -1 --out "$tmp/o/"
refuse opt-bench-states "--states" "$B" bench --states ''
refuse opt-int-float "--ref-boom" "$B" solve --fuel 0.3 --ref-boom 1.5
accept opt-subnormal "$B" solve --fuel 1e-310
[ -e "$tmp/o" ] && bad "options: an output directory was created before the options were checked" \
  || ok "options: refused before any work"

# ======================================================================= cli
accept cli-fuel-commas "$B" gen --fuel 0.05,0.15 --out "$tmp/c1/" --no-c-source
accept cli-fuel-spaces "$B" gen --fuel "0.25, 0.35" 0.45 --out "$tmp/c1/" --no-c-source
n=$(ls "$tmp/c1" | wc -l)
[ "$n" = 5 ] && ok "cli-fuel: lists with commas and spaces give 5 tables" || bad "cli-fuel: $n tables: $(ls "$tmp/c1" | tr '\n' ' ')"
accept cli-out-btab "$B" gen --fuel 0.3 --out "$tmp/c2/x.btab"
[ -f "$tmp/c2/x.btab" ] && [ -f "$tmp/c2/x.c" ] && [ ! -e "$tmp/c2/x.btab.btab" ] \
  && ok "cli-out-btab: x.btab and x.c" || bad "cli-out-btab: $(ls "$tmp/c2" | tr '\n' ' ')"
accept cli-out-stem "$B" gen --fuel 0.3 --out "$tmp/c3/stem"
[ -f "$tmp/c3/stem.btab" ] && ok "cli-out-stem: stem.btab" || bad "cli-out-stem: $(ls "$tmp/c3" | tr '\n' ' ')"
accept cli-out-missing "$B" gen --fuel 0.3 --out "$tmp/c4/new/deeper/"
grep -q "created directory $tmp/c4/new/deeper" "$tmp/log/cli-out-missing.err" && [ -d "$tmp/c4/new/deeper" ] \
  && ok "cli-out-missing: created and said so" || bad "cli-out-missing: $(err cli-out-missing)"
touch "$tmp/afile"
refuse cli-out-file-in-path "$tmp/afile: exists and is not a directory" "$B" gen --fuel 0.3 --out "$tmp/afile/sub/"
"$B" gen --help > "$tmp/log/gen-help.txt"
if grep -q -- "--out TEXT=tables/" "$tmp/log/gen-help.txt" && grep -q -- "--knots-main-wire.*=6" "$tmp/log/gen-help.txt"; then
  ok "cli-help: gen's help shows its defaults"
else bad "cli-help: $(tr '\n' '|' < "$tmp/log/gen-help.txt")"; fi
# Every option of every command that takes a number shows its default (or
# is required, or says what its absence means).
missing=""
for c in solve sweep report bench sweep-robustness plots gen inspect eval invert locate validate-locate \
         locate-plots diagnose validate-diagnosis; do
  while IFS= read -r line; do
    missing="$missing [$c: $line]"
  done < <("$B" $c --help | awk '
    function flush() { if (opt != "" && opt !~ /=|REQUIRED|default/) print opt; opt = "" }
    /^ +--/ { flush(); if ($0 ~ /^ +--[a-z-]+ (INT|FLOAT|UINT)/) opt = $0; next }
    /^                    / { if (opt != "") opt = opt " " $0; next }
    { flush() }
    END { flush() }')
done
[ -z "$missing" ] && ok "cli-help: every numeric option shows its default" || bad "cli-help: no default shown:$missing"

# ==================================================================== errors
wait $lp_pid
if [ "$(cat "$tmp/lp.rc")" = 0 ] && [ "$(count "$H/lp"/locate_{likelihood,width,mode,pairs}.png)" = 4 ]; then
  ok "shell-locate-plots: the four PNGs are in the hostile directory"
else bad "shell-locate-plots: rc $(cat "$tmp/lp.rc"): $(head -c 300 "$tmp/log/shell-locate-plots.err")"; fi
if find "$tmp" "$ROOT" -maxdepth 3 -name EXECUTED | grep -q .; then bad "shell: a command in a name was executed"
else ok "shell: nothing in the hostile names was executed"; fi
# No library's bare text reaches the user, in any case above.
if grep -lE "terminate called|what\(\)|basic_filebuf|underflow error|json\.exception|^boomtab: [a-z-]+: (stol|stoi|stod|stoul)$|Could not convert" \
     "$tmp"/log/*.err > "$tmp/bare.txt"; then
  bad "errors: library text in: $(tr '\n' ' ' < "$tmp/bare.txt")"
else ok "errors: no bare library text in $(ls "$tmp"/log/*.err | wc -l) stderr logs"; fi
# Each message is one line, even for a name with a newline.
refuse errors-one-line 'z/missing.json: cannot open' "$B" solve --fuel 0.3 --spacecraft "$H/missing.json"
[ "$(wc -l < "$tmp/log/errors-one-line.err")" = 1 ] && ok "errors-one-line: the newline in the name is escaped" \
  || bad "errors-one-line: $(err errors-one-line)"

echo "hostile: $passes passed, $fails failed"
[ "$fails" = 0 ]
