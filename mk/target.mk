# Cross-target check of the C library (not part of `make test`: it installs
# cross toolchains and QEMU).
#   make target-check   sizes and stack on a Cortex-M4, then the test vectors
#                       (target/vectors.c) on the host, on the Cortex-M4 under
#                       qemu-system-arm (mps2-an386, semihosting) and on
#                       big-endian PowerPC under qemu-ppc; each target's output
#                       must equal the host's to TARGET_REL relative.
#   make target-deps    only installs the missing packages.
# Vectors run on the fixture table (tests/lib/fixture.h) by default; for a
# generated table:  make target-check TARGET_TABLE_C=tables/<name>.c
# (the symbol is read from the file's `const unsigned char <sym>[]` line;
# TARGET_TABLE_SYM=<sym> overrides).

TARGET_DEB_PKGS := gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm \
                   gcc-powerpc-linux-gnu libc6-dev-powerpc-cross qemu-user
TGT            := $(BUILD)/target
TARGET_FIXTURE := $(TGT)/fixture_table.c
TARGET_TABLE_C ?= $(TARGET_FIXTURE)
TARGET_TABLE_SYM ?=
TARGET_REL     ?= 1e-12
TARGET_TIMEOUT ?= 120
# Functions whose stack bound target-check prints (all of the API).
TARGET_STACK_FNS := bt_eval bt_invert bt_table_load bt_curve_eval bt_eigen_sym3 \
                    bt_phi_from_mpa bt_crc32 bt_strerror bt_state_init bt_locate \
                    bt_locate_neg2ll bt_eval_fuel bt_fuel_select

ARM_CC    := arm-none-eabi-gcc
ARM_CPU   := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
PPC_CC    := powerpc-linux-gnu-gcc
# The test program itself: strict C99 too, but without the library's
# -Wconversion (its printf-heavy code is not flight code).
VEC_CFLAGS := -std=c99 -pedantic -Wall -Wextra -Werror -O2 -Iinclude

ARM_LIB_OBJ := $(LIB_SRC:lib/%.c=$(TGT)/arm/lib/%.o)
PPC_LIB_OBJ := $(LIB_SRC:lib/%.c=$(TGT)/ppc/lib/%.o)
ARM_LIB_A   := $(TGT)/arm/libboomtab.a
ARM_ELF     := $(TGT)/arm/vectors.elf
PPC_BIN     := $(TGT)/ppc/vectors
HOST_VEC    := $(TGT)/host/vectors
TGT_COMPARE := $(TGT)/compare
TGT_MKTABLE := $(TGT)/mktable

# Symbol of the table array: given, or read from the C file when it runs.
TGT_SYM = $$(if [ -n "$(TARGET_TABLE_SYM)" ]; then echo "$(TARGET_TABLE_SYM)"; \
  else sed -n 's/^const unsigned char \([A-Za-z_][A-Za-z0-9_]*\) *\[.*/\1/p' $(TARGET_TABLE_C) | head -n 1; fi)

.PHONY: target-check target-deps target-build target-force

# Names the table the vector programs were built with; rewritten only when
# TARGET_TABLE_C/SYM change, so switching tables relinks every program.
$(TGT)/table.stamp: target-force
	@mkdir -p $(@D)
	@echo "$(TARGET_TABLE_C) $(TARGET_TABLE_SYM)" | cmp -s - $@ || echo "$(TARGET_TABLE_C) $(TARGET_TABLE_SYM)" > $@

target-deps:
	@missing=""; for p in $(TARGET_DEB_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  echo "target-deps: installing$$missing"; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing >/dev/null || exit 1; \
	else echo "target-deps: all $(words $(TARGET_DEB_PKGS)) packages present"; fi

# The fixture table as C source, in the generator's table_c_source() shape.
$(TGT_MKTABLE): target/mktable.c $(LIB_A) $(wildcard tests/lib/*.h)
	@mkdir -p $(@D)
	$(CC) $(VEC_CFLAGS) -Itests $< $(LIB_A) -lm -o $@

$(TARGET_FIXTURE): $(TGT_MKTABLE)
	$(TGT_MKTABLE) fixture_table > $@

# ---- Cortex-M4: the library with its own flags, frames and call graph.
$(TGT)/arm/lib/%.o: lib/%.c $(wildcard include/*.h lib/*.h)
	@mkdir -p $(@D)
	$(ARM_CC) $(LIB_CFLAGS) $(ARM_CPU) -fstack-usage -fcallgraph-info=su -c $< -o $@

$(ARM_LIB_A): $(ARM_LIB_OBJ)
	rm -f $@ && arm-none-eabi-ar rcs $@ $^

$(ARM_ELF): target/vectors.c $(TGT)/table.stamp target/startup.c target/mps2-an386.ld $(TARGET_TABLE_C) $(ARM_LIB_A)
	@mkdir -p $(@D)
	$(ARM_CC) $(VEC_CFLAGS) $(ARM_CPU) -DBT_TABLE_SYM=$(TGT_SYM) -c target/vectors.c -o $(TGT)/arm/vectors.o
	$(ARM_CC) $(VEC_CFLAGS) $(ARM_CPU) -c $(TARGET_TABLE_C) -o $(TGT)/arm/table.o
	$(ARM_CC) $(VEC_CFLAGS) $(ARM_CPU) -c target/startup.c -o $(TGT)/arm/startup.o
	$(ARM_CC) $(ARM_CPU) --specs=rdimon.specs -T target/mps2-an386.ld -nostartfiles \
	  $(TGT)/arm/startup.o $(TGT)/arm/vectors.o $(TGT)/arm/table.o $(ARM_LIB_A) -lm -o $@

# Measured high-water marks (painted stack), libm and libgcc included.
$(TGT)/arm/stackprobe.elf: target/stackprobe.c $(ARM_ELF)
	$(ARM_CC) $(VEC_CFLAGS) $(ARM_CPU) -DBT_TABLE_SYM=$(TGT_SYM) -c $< -o $(TGT)/arm/stackprobe.o
	$(ARM_CC) $(ARM_CPU) --specs=rdimon.specs -T target/mps2-an386.ld -nostartfiles \
	  $(TGT)/arm/startup.o $(TGT)/arm/stackprobe.o $(TGT)/arm/table.o $(ARM_LIB_A) -lm -o $@

# ---- PowerPC (big-endian, static Linux binary for qemu-ppc).
$(TGT)/ppc/lib/%.o: lib/%.c $(wildcard include/*.h lib/*.h)
	@mkdir -p $(@D)
	$(PPC_CC) $(LIB_CFLAGS) -c $< -o $@

# target/ppc_mffs.c works around QEMU 7.2 faulting on glibc's libm (see there).
$(TGT)/ppc/ppc_mffs.o: target/ppc_mffs.c
	@mkdir -p $(@D)
	$(PPC_CC) -std=gnu99 -Wall -Wextra -Werror -O2 -c $< -o $@

$(PPC_BIN): target/vectors.c $(TGT)/table.stamp $(TARGET_TABLE_C) $(PPC_LIB_OBJ) $(TGT)/ppc/ppc_mffs.o
	@mkdir -p $(@D)
	$(PPC_CC) $(VEC_CFLAGS) -static -DBT_TABLE_SYM=$(TGT_SYM) target/vectors.c $(TARGET_TABLE_C) \
	  $(PPC_LIB_OBJ) $(TGT)/ppc/ppc_mffs.o -lm -o $@

# ---- Host: the same program on the production archive.
$(HOST_VEC): target/vectors.c $(TGT)/table.stamp $(TARGET_TABLE_C) $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(VEC_CFLAGS) -DBT_TABLE_SYM=$(TGT_SYM) target/vectors.c $(TARGET_TABLE_C) $(LIB_A) -lm -o $@

$(TGT_COMPARE): target/compare.c
	@mkdir -p $(@D)
	$(CC) $(VEC_CFLAGS) $< -lm -o $@

target-build: $(ARM_ELF) $(TGT)/arm/stackprobe.elf $(PPC_BIN) $(HOST_VEC) $(TGT_COMPARE)

# Steps run in order (tools first, then builds, then runs); each prints its
# time.  QEMU is wrapped in `timeout`: a fault on the target hangs.
target-check: target-deps
	@t0=$$(date +%s.%N); \
	$(MAKE) --no-print-directory -s target-build >$(BUILD)/target-build.log 2>&1 || { cat $(BUILD)/target-build.log; exit 1; }; \
	t1=$$(date +%s.%N); \
	echo "== Cortex-M4 library ($$($(ARM_CC) -dumpversion), $(filter -O%,$(LIB_CFLAGS)) $(ARM_CPU)), bytes:"; \
	arm-none-eabi-size -t $(ARM_LIB_A) | awk 'NR == 1 || /TOTALS/ { printf "   %s\n", $$0 }'; \
	echo "== stack on the Cortex-M4 (-fstack-usage frames; path = deepest call chain inside the library):"; \
	awk -f target/stack.awk -v roots="$(TARGET_STACK_FNS)" $(TGT)/arm/lib/*.ci || exit 1; \
	echo "   (paths leave out libm and the soft-double helpers; measured on QEMU, painted stack:)"; \
	timeout $(TARGET_TIMEOUT) qemu-system-arm -M mps2-an386 -nographic -monitor none -semihosting \
	  -kernel $(TGT)/arm/stackprobe.elf < /dev/null || { echo "stackprobe failed"; exit 1; }; \
	echo "== test vectors on $(TARGET_TABLE_C)"; \
	h0=$$(date +%s.%N); $(HOST_VEC) > $(TGT)/host.txt || { echo "host run failed"; tail -3 $(TGT)/host.txt; exit 1; }; \
	a0=$$(date +%s.%N); \
	timeout $(TARGET_TIMEOUT) qemu-system-arm -M mps2-an386 -nographic -monitor none -semihosting \
	  -kernel $(ARM_ELF) < /dev/null > $(TGT)/arm.txt; arc=$$?; \
	p0=$$(date +%s.%N); \
	timeout $(TARGET_TIMEOUT) qemu-ppc $(PPC_BIN) > $(TGT)/ppc.txt 2> $(TGT)/ppc.err; prc=$$?; \
	p1=$$(date +%s.%N); \
	fail=0; \
	[ $$arc = 0 ] || { echo "cortex-m4: qemu-system-arm exit status $$arc (124 = timed out)"; fail=1; }; \
	[ $$prc = 0 ] || { echo "ppc: qemu-ppc exit status $$prc"; fail=1; }; \
	$(TGT_COMPARE) $(TGT)/host.txt $(TGT)/arm.txt $(TARGET_REL) cortex-m4 || fail=1; \
	$(TGT_COMPARE) $(TGT)/host.txt $(TGT)/ppc.txt $(TARGET_REL) ppc-be || fail=1; \
	sed 's/^/   /' $(TGT)/ppc.err; \
	printf 'target-check: build %.1f s, host run %.2f s, cortex-m4 run %.2f s, ppc run %.2f s\n' \
	  $$(awk -v a=$$t0 -v b=$$t1 'BEGIN { print b - a }') $$(awk -v a=$$h0 -v b=$$a0 'BEGIN { print b - a }') \
	  $$(awk -v a=$$a0 -v b=$$p0 'BEGIN { print b - a }') $$(awk -v a=$$p0 -v b=$$p1 'BEGIN { print b - a }'); \
	if [ $$fail = 0 ]; then echo "target-check: $$(grep '^end cases' $(TGT)/host.txt | awk '{print $$3}') cases agree on cortex-m4 and ppc-be: PASS"; \
	else echo "target-check: FAIL (outputs in $(TGT)/)"; exit 1; fi
