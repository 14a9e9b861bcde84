# make bench-compare: the library's table evaluation vs GSL's monotone
# Steffen interpolation (bench/compare.c) on tables/mms-like-f0.30.btab,
# accuracy against a dense reference table generated once into
# build/bench/ref/ (boomtab gen --knots-main-wire 40 --fuel 0.3).
BENCH_CMP     := $(BUILD)/bench/compare
BENCH_REF_DIR := $(BUILD)/bench/ref
BENCH_TABLE   := tables/mms-like-f0.30.btab

.PHONY: bench-compare bench-compare-lengths bench-crc-small

$(BENCH_CMP): bench/compare.c include/boomtab.h $(LIB_A)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -O2 -Iinclude $< $(LIB_A) \
	  $$(pkg-config --cflags --libs gsl 2>/dev/null || echo -lgsl -lgslcblas) -lm -o $@

$(BENCH_REF_DIR)/mms-like-f0.30.btab: $(BOOMTAB)
	@mkdir -p $(@D)
	$(BOOMTAB) gen --knots-main-wire 40 --fuel 0.3 --no-c-source --out $(BENCH_REF_DIR)/

bench-compare: $(BENCH_CMP) $(BENCH_REF_DIR)/mms-like-f0.30.btab
	@$(BENCH_CMP) $(BENCH_TABLE) $(BENCH_REF_DIR)/mms-like-f0.30.btab

# make bench-compare-lengths: one curve against one steffen on random X
# sequences of 1024 .. 2^20 distinct points, each replayed to the same
# count of calls (why bench-compare times fresh X: docs/api.md, *Speed*).
bench-compare-lengths: $(BENCH_CMP) $(BENCH_REF_DIR)/mms-like-f0.30.btab
	@$(BENCH_CMP) $(BENCH_TABLE) $(BENCH_REF_DIR)/mms-like-f0.30.btab --lengths

# make bench-crc-small: bt_table_load with the byte-wise CRC (BT_CRC_SMALL,
# the Cortex-M4 build's) against the production loader (bench/crc_small.c).
# The small loader: lib/table.c and lib/crc32.c once more, with the define
# and both entry points renamed, linked beside the production archive.
BENCH_SMALL     := $(BUILD)/bench/crc_small
BENCH_SMALL_DEF := -DBT_CRC_SMALL -Dbt_crc32=bt_crc32_small -Dbt_table_load=bt_table_load_small
$(BUILD)/bench/small/%.o: lib/%.c include/boomtab.h
	@mkdir -p $(@D)
	$(CC) $(LIB_CFLAGS) $(BENCH_SMALL_DEF) -c $< -o $@
$(BENCH_SMALL): bench/crc_small.c $(BUILD)/bench/small/table.o $(BUILD)/bench/small/crc32.o $(LIB_A)
	$(CC) -std=c99 -Wall -Wextra -Werror -O2 -Iinclude $^ -lm -o $@
bench-crc-small: $(BENCH_SMALL)
	@$(BENCH_SMALL) $(BENCH_TABLE)
