# Fuzzing the table loader and evaluators (libFuzzer, clang).
#   make fuzz            FUZZ_SECONDS (default 60) over tests/fuzz/corpus
#   make fuzz-short      20 s, for CI
#   make fuzz-replay     every input of tests/fuzz/corpus once through the
#                        harness built with gcc and ASan/UBSan, bt_locate on
#                        each (the regression inputs), for CI
#   make fuzz-long       FUZZ_RUNS (default 1e7) executions, for a release
#                        (the result is in docs/api.md, "Coverage and fuzzing")
#   make fuzz-corpus     rewrite the seed tables from tests/lib/fixture.h
# The corpus in the repository is only read; new inputs the fuzzer finds go
# to $(BUILD)/fuzz/corpus, so runs never dirty the tree.

FUZZ_CC      ?= clang
FUZZ_SECONDS ?= 60
FUZZ_FLAGS   := -std=c99 -g -O1 -Iinclude -Itests -fsanitize=fuzzer,address,undefined \
                -fno-sanitize-recover=all
FUZZ_BIN     := $(BUILD)/fuzz/fuzz_table
FUZZ_CORPUS  := tests/fuzz/corpus

FUZZ_RUNS    ?= 10000000

.PHONY: fuzz fuzz-short fuzz-long fuzz-corpus fuzz-replay

# One clang command over the harness and every library source (-MMD would
# write one dependency file per input, so the headers are listed instead).
$(FUZZ_BIN): tests/fuzz/fuzz_table.c $(LIB_SRC) $(wildcard include/*.h lib/*.h tests/*.h tests/lib/*.h)
	@mkdir -p $(@D)
	$(FUZZ_CC) $(FUZZ_FLAGS) tests/fuzz/fuzz_table.c $(LIB_SRC) -lm -o $@

fuzz: $(FUZZ_BIN)
	@mkdir -p $(BUILD)/fuzz/corpus
	$(FUZZ_BIN) -max_total_time=$(FUZZ_SECONDS) -max_len=65536 -timeout=10 \
	  -artifact_prefix=$(BUILD)/fuzz/ $(BUILD)/fuzz/corpus $(FUZZ_CORPUS)

fuzz-short:
	@$(MAKE) --no-print-directory fuzz FUZZ_SECONDS=20

# The harness without libFuzzer (tests/fuzz/replay.c), under the sanitizers
# of the test build: the regression inputs run deterministically, each with
# its locate, whatever libFuzzer's sampling would have done.
FUZZ_REPLAY := $(BUILD)/san/fuzz/replay
$(FUZZ_REPLAY): tests/fuzz/fuzz_table.c tests/fuzz/replay.c $(SAN_A)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -Iinclude $(SAN_FLAGS) tests/fuzz/fuzz_table.c \
	  tests/fuzz/replay.c $(SAN_A) -lm -o $@

fuzz-replay: $(FUZZ_REPLAY)
	@$(FUZZ_REPLAY) $(FUZZ_CORPUS)

# One process per core (-fork), until FUZZ_RUNS inputs in all; the log keeps
# libFuzzer's final statistics.
fuzz-long: $(FUZZ_BIN)
	@mkdir -p $(BUILD)/fuzz/corpus
	$(FUZZ_BIN) -runs=$(FUZZ_RUNS) -max_len=65536 -timeout=10 -print_final_stats=1 \
	  -artifact_prefix=$(BUILD)/fuzz/ $(BUILD)/fuzz/corpus $(FUZZ_CORPUS) 2>&1 | tee $(BUILD)/fuzz/long.log

$(BUILD)/fuzz/mkcorpus: tests/fuzz/mkcorpus.c $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(TEST_CFLAGS) -MMD -MP $< $(LIB_A) -lm -o $@
-include $(BUILD)/fuzz/mkcorpus.d

fuzz-corpus: $(BUILD)/fuzz/mkcorpus
	@mkdir -p $(FUZZ_CORPUS)
	$(BUILD)/fuzz/mkcorpus $(FUZZ_CORPUS)
