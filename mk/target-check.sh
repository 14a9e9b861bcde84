#!/usr/bin/env bash
# make target-check, after target-build: library sizes and stack on the
# Cortex-M4, the measured stack (painted, under QEMU), then the test vectors
# on the host, the Cortex-M4 (qemu-system-arm) and big-endian PowerPC
# (qemu-ppc), each compared with the host to REL relative.
# Usage: mk/target-check.sh TGT_DIR ARM_LIB_A STACKPROBE_ELF VECTORS_ELF PPC_BIN HOST_BIN COMPARE
#        ARM_FLIGHT_LIB_A
# Environment: ARM_CC ARM_CPU OPT ROOTS TIMEOUT REL TABLE_C TEXT_MAX
set -u
tgt=$1 arm_a=$2 probe=$3 elf=$4 ppc=$5 host=$6 compare=$7 flight_a=$8
now() { date +%s.%N; }
dt() { awk -v a="$1" -v b="$2" 'BEGIN { print b - a }'; }
echo "== Cortex-M4 library ($($ARM_CC -dumpversion), $OPT $ARM_CPU), bytes:"
arm-none-eabi-size -t "$arm_a" | awk 'NR == 1 || /TOTALS/ { printf "   %s  (whole library)\n", $0 }'
arm-none-eabi-size -t "$flight_a" | awk '/TOTALS/ { printf "   %s  (flight build: BT_NO_PAIR_LOCATE)\n", $0 }'
# The flash goal (issue 15): the whole library, the two-boom estimate
# included; the flight build without it (BT_NO_PAIR_LOCATE) is printed for
# the flight computers that leave it out.
text=$(arm-none-eabi-size -t "$arm_a" | awk '/TOTALS/ { print $1 }')
flight=$(arm-none-eabi-size -t "$flight_a" | awk '/TOTALS/ { print $1 }')
if [ "$text" -gt "$TEXT_MAX" ]; then
  echo "target-check: Cortex-M4 .text $text B (whole library) is over the goal of $TEXT_MAX B: FAIL"; exit 1
fi
echo "   .text $text B of the $TEXT_MAX B goal, the two-boom estimate included; $flight B without it"
echo "== stack on the Cortex-M4 (-fstack-usage frames; path = deepest call chain inside the library):"
awk -f target/stack.awk -v roots="$ROOTS" "$tgt"/arm/lib/*.ci || exit 1
echo "   (paths leave out libm and the soft-double helpers; measured on QEMU, painted stack:)"
timeout "$TIMEOUT" qemu-system-arm -M mps2-an386 -nographic -monitor none -semihosting \
  -kernel "$probe" < /dev/null || { echo "stackprobe failed"; exit 1; }
echo "== test vectors on $TABLE_C"
h0=$(now)
"$host" > "$tgt/host.txt" || { echo "host run failed"; tail -3 "$tgt/host.txt"; exit 1; }
a0=$(now)
timeout "$TIMEOUT" qemu-system-arm -M mps2-an386 -nographic -monitor none -semihosting \
  -kernel "$elf" < /dev/null > "$tgt/arm.txt"; arc=$?
p0=$(now)
timeout "$TIMEOUT" qemu-ppc "$ppc" > "$tgt/ppc.txt" 2> "$tgt/ppc.err"; prc=$?
p1=$(now)
fail=0
[ $arc = 0 ] || { echo "cortex-m4: qemu-system-arm exit status $arc (124 = timed out)"; fail=1; }
[ $prc = 0 ] || { echo "ppc: qemu-ppc exit status $prc"; fail=1; }
"$compare" "$tgt/host.txt" "$tgt/arm.txt" "$REL" cortex-m4 || fail=1
"$compare" "$tgt/host.txt" "$tgt/ppc.txt" "$REL" ppc-be || fail=1
sed 's/^/   /' "$tgt/ppc.err"
printf 'target-check: host run %.2f s, cortex-m4 run %.2f s, ppc run %.2f s\n' \
  "$(dt "$h0" "$a0")" "$(dt "$a0" "$p0")" "$(dt "$p0" "$p1")"
if [ $fail = 0 ]; then
  echo "target-check: $(grep '^end cases' "$tgt/host.txt" | awk '{print $3}') cases agree on cortex-m4 and ppc-be: PASS"
else
  echo "target-check: FAIL (outputs in $tgt/)"; exit 1
fi
