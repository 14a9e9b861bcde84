# make bench-compare: the library's table evaluation vs GSL's monotone
# Steffen interpolation (bench/compare.c) on tables/mms-like-f0.30.btab,
# accuracy against a dense reference table generated once into
# build/bench/ref/ (boomtab gen --knots-main-wire 40 --fuel 0.3).
BENCH_CMP     := $(BUILD)/bench/compare
BENCH_REF_DIR := $(BUILD)/bench/ref
BENCH_TABLE   := tables/mms-like-f0.30.btab

.PHONY: bench-compare

$(BENCH_CMP): bench/compare.c include/boomtab.h $(LIB_A)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -O2 -Iinclude $< $(LIB_A) \
	  $$(pkg-config --cflags --libs gsl 2>/dev/null || echo -lgsl -lgslcblas) -lm -o $@

$(BENCH_REF_DIR)/mms-like-f0.30.btab: $(BOOMTAB)
	@mkdir -p $(@D)
	$(BOOMTAB) gen --knots-main-wire 40 --fuel 0.3 --no-c-source --out $(BENCH_REF_DIR)/

bench-compare: $(BENCH_CMP) $(BENCH_REF_DIR)/mms-like-f0.30.btab
	@$(BENCH_CMP) $(BENCH_TABLE) $(BENCH_REF_DIR)/mms-like-f0.30.btab
