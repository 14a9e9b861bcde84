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
# Flash goal of the whole Cortex-M4 library (.text incl. rodata, the size
# tool's figure, two-boom estimate included): over it fails.
TARGET_TEXT_MAX ?= 32768
# Functions whose stack bound target-check prints (all of the API).
TARGET_STACK_FNS := bt_eval bt_invert bt_table_load bt_curve_eval bt_eigen_sym3 \
                    bt_phi_from_mpa bt_crc32 bt_strerror bt_state_init bt_locate \
                    bt_locate_neg2ll bt_locate_options_init bt_eval_fuel bt_fuel_select \
                    bt_table_set_check bt_phi_sigma_from_mpa_sigma bt_pair_tilt bt_locate_pair \
                    bt_pair_posterior

ARM_CC    := arm-none-eabi-gcc
ARM_CPU   := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
PPC_CC    := powerpc-linux-gnu-gcc
# The test program itself: strict C99 too, but without the library's
# -Wconversion (its printf-heavy code is not flight code).
VEC_CFLAGS := -std=c99 -pedantic -Wall -Wextra -Werror -O2 -Iinclude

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
	@bash mk/deps.sh target-deps $(TARGET_DEB_PKGS)

# The fixture table as C source, in the generator's table_c_source() shape.
$(TGT_MKTABLE): target/mktable.c $(LIB_A) $(wildcard tests/lib/*.h)
	@mkdir -p $(@D)
	$(CC) $(VEC_CFLAGS) -Itests $< $(LIB_A) -lm -o $@

$(TARGET_FIXTURE): $(TGT_MKTABLE)
	$(TGT_MKTABLE) fixture_table > $@

# ---- Cortex-M4: the library with its own flags, frames and call graph.
# The flight-like target, where flash is the constraint: the nibble-wise
# CRC (BT_CRC_SMALL, lib/crc32.c) and no knot index (BT_NO_SEG_INDEX,
# lib/bt_internal.h: every look-up searches, the same results bit for bit,
# 576 B less).  Two builds: the whole library (the vectors, the stack
# figures, and the 32 KiB flash goal, which target-check fails above), and
# the flight build without the two-boom estimate (BT_NO_PAIR_LOCATE,
# lib/locate_pair.c: about 7.7 KiB of soft-double code), whose size is
# printed.
# Built for size (ARM_OPT, after the user's CFLAGS so it wins): on a
# flash-bound target -Os is 10 % smaller than -O2 (40 601 -> 36 651 B on
# the same sources); the host library stays -O2, where the speed goals are
# measured.  The stack figures and vectors below are of this build.
ARM_LIB_DEFS := -DBT_CRC_SMALL -DBT_NO_SEG_INDEX
ARM_OPT      ?= -Os
$(eval $(call lib_variant,ARM_LIB,$(TGT)/arm,$$(ARM_CC),$$(LIB_CFLAGS) $$(ARM_OPT) $$(ARM_CPU) $$(ARM_LIB_DEFS) -fstack-usage -fcallgraph-info=su,arm-none-eabi-ar))
$(eval $(call lib_variant,ARM_FLIGHT_LIB,$(TGT)/arm-flight,$$(ARM_CC),$$(LIB_CFLAGS) $$(ARM_OPT) $$(ARM_CPU) $$(ARM_LIB_DEFS) -DBT_NO_PAIR_LOCATE,arm-none-eabi-ar))

$(ARM_ELF): target/vectors.c target/table_set.h $(TGT)/table.stamp target/startup.c target/mps2-an386.ld $(TARGET_TABLE_C) $(ARM_LIB_A)
	@mkdir -p $(@D)
	$(ARM_CC) $(VEC_CFLAGS) $(ARM_CPU) -DBT_TABLE_SYM=$(TGT_SYM) -c target/vectors.c -o $(TGT)/arm/vectors.o
	$(ARM_CC) $(VEC_CFLAGS) $(ARM_CPU) -c $(TARGET_TABLE_C) -o $(TGT)/arm/table.o
	$(ARM_CC) $(VEC_CFLAGS) $(ARM_CPU) -c target/startup.c -o $(TGT)/arm/startup.o
	$(ARM_CC) $(ARM_CPU) --specs=rdimon.specs -T target/mps2-an386.ld -nostartfiles \
	  $(TGT)/arm/startup.o $(TGT)/arm/vectors.o $(TGT)/arm/table.o $(ARM_LIB_A) -lm -o $@

# Measured high-water marks (painted stack), libm and libgcc included.
$(TGT)/arm/stackprobe.elf: target/stackprobe.c target/table_set.h $(ARM_ELF)
	$(ARM_CC) $(VEC_CFLAGS) $(ARM_CPU) -DBT_TABLE_SYM=$(TGT_SYM) -c $< -o $(TGT)/arm/stackprobe.o
	$(ARM_CC) $(ARM_CPU) --specs=rdimon.specs -T target/mps2-an386.ld -nostartfiles \
	  $(TGT)/arm/startup.o $(TGT)/arm/stackprobe.o $(TGT)/arm/table.o $(ARM_LIB_A) -lm -o $@

# ---- PowerPC (big-endian, static Linux binary for qemu-ppc).
$(eval $(call lib_variant,PPC_LIB,$(TGT)/ppc,$$(PPC_CC),$$(LIB_CFLAGS),powerpc-linux-gnu-ar))

# target/ppc_mffs.c works around QEMU 7.2 faulting on glibc's libm (see there).
$(TGT)/ppc/ppc_mffs.o: target/ppc_mffs.c
	@mkdir -p $(@D)
	$(PPC_CC) -std=gnu99 -Wall -Wextra -Werror -O2 -c $< -o $@

$(PPC_BIN): target/vectors.c target/table_set.h $(TGT)/table.stamp $(TARGET_TABLE_C) $(PPC_LIB_OBJ) $(TGT)/ppc/ppc_mffs.o
	@mkdir -p $(@D)
	$(PPC_CC) $(VEC_CFLAGS) -static -DBT_TABLE_SYM=$(TGT_SYM) target/vectors.c $(TARGET_TABLE_C) \
	  $(PPC_LIB_OBJ) $(TGT)/ppc/ppc_mffs.o -lm -o $@

# ---- Host: the same program on the production archive.
$(HOST_VEC): target/vectors.c target/table_set.h $(TGT)/table.stamp $(TARGET_TABLE_C) $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(VEC_CFLAGS) -DBT_TABLE_SYM=$(TGT_SYM) target/vectors.c $(TARGET_TABLE_C) $(LIB_A) -lm -o $@

$(TGT_COMPARE): target/compare.c
	@mkdir -p $(@D)
	$(CC) $(VEC_CFLAGS) $< -lm -o $@

target-build: $(ARM_ELF) $(TGT)/arm/stackprobe.elf $(ARM_FLIGHT_LIB_A) $(PPC_BIN) $(HOST_VEC) $(TGT_COMPARE)

# Steps run in order (tools first, then builds, then runs); each prints its
# time (mk/target-check.sh).  QEMU is wrapped in `timeout`: a fault on the
# target hangs.
target-check: target-deps
	@$(MAKE) --no-print-directory -s target-build >$(BUILD)/target-build.log 2>&1 || { cat $(BUILD)/target-build.log; exit 1; }
	@ARM_CC=$(ARM_CC) ARM_CPU="$(ARM_CPU)" OPT="$(lastword $(filter -O%,$(LIB_CFLAGS) $(ARM_OPT)))" ROOTS="$(TARGET_STACK_FNS)" \
	  TIMEOUT=$(TARGET_TIMEOUT) REL=$(TARGET_REL) TABLE_C=$(TARGET_TABLE_C) TEXT_MAX=$(TARGET_TEXT_MAX) \
	  bash mk/target-check.sh $(TGT) $(ARM_LIB_A) $(TGT)/arm/stackprobe.elf $(ARM_ELF) $(PPC_BIN) $(HOST_VEC) $(TGT_COMPARE) $(ARM_FLIGHT_LIB_A)
