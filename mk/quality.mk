# Quality checks (part of the test run):
#   make quality          everything below, each step timed (~1 min)
#   make quality-cppcheck cppcheck over lib/ and include/, no findings allowed
#   make quality-valgrind the C library tests, built again without
#                         sanitizers into build/vg/, under valgrind memcheck
#   make fuzz-short       (mk/fuzz.mk) a 20 s libFuzzer run of the loader
#   make fuzz-replay      (mk/fuzz.mk) the corpus once, under ASan/UBSan
#   make api-check        every API function is defined and in docs/api.md, every
#                         other global symbol is an internal bti_ one, and the
#                         shared library exports the API functions only
# cppcheck, valgrind and clang come with `make deps`.

VG_DIR      := $(BUILD)/vg
VG_TEST_BIN := $(TEST_LIB_SRC:tests/lib/%.c=$(VG_DIR)/tests/lib/%)
# ASan/UBSan and valgrind do not mix: the library and tests are built a
# second time with -g only, so memcheck sees the real allocator and stack.
VG_CFLAGS   := -g -O1
VALGRIND    := valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible -q

CPPCHECK := cppcheck --enable=warning,style,performance,portability --error-exitcode=1 \
            --inline-suppr -Iinclude

.PHONY: quality quality-cppcheck quality-valgrind api-check

$(eval $(call lib_variant,VG_LIB,$(VG_DIR),$$(CC),$$(LIB_CFLAGS) $$(VG_CFLAGS)))
$(eval $(call test_c_variant,$(VG_DIR),$(VG_LIB_A),$$(VG_CFLAGS)))

quality-cppcheck:
	@$(CPPCHECK) -q lib include && echo "cppcheck: no findings in lib/ include/"

quality-valgrind: $(VG_TEST_BIN)
	@bash mk/valgrind-suites.sh "$(VALGRIND)" $(VG_TEST_BIN)

api-check: $(LIB_A) $(LIB_SO)
	@bash tests/api/check_documented.sh $(LIB_A) include/boomtab.h docs/api.md $(LIB_SO)

# Steps one after another (so the timings mean something), all of them
# even after a failure; the last line says which failed (mk/quality.sh).
quality:
	@bash mk/quality.sh "$(MAKE) --no-print-directory -s" $(BUILD) quality-cppcheck quality-valgrind fuzz-short fuzz-replay api-check

# ---------------------------------------------------------------- coverage
#   make coverage   lib/ line and branch coverage (gcov, summarised by gcovr)
#                   from every C library test plus a replay of the fuzz corpus
#                   (tests/fuzz/corpus, and $(BUILD)/fuzz/corpus when fuzz runs
#                   left one) through the fuzz harness, built with gcc
#                   --coverage at -O0; the report is $(COV_DIR)/coverage.txt.
# Not part of `make test` (it builds the library a fourth time).
COV_DIR      := $(BUILD)/cov
COV_FLAGS    := -O0 -g --coverage
COV_TEST_BIN := $(TEST_LIB_SRC:tests/lib/%.c=$(COV_DIR)/tests/lib/%)
COV_REPLAY   := $(COV_DIR)/fuzz/replay

$(eval $(call lib_variant,COV_LIB,$(COV_DIR),$$(CC),$$(LIB_CFLAGS) $$(COV_FLAGS)))
$(eval $(call test_c_variant,$(COV_DIR),$(COV_LIB_A),$$(COV_FLAGS)))

$(COV_REPLAY): tests/fuzz/fuzz_table.c tests/fuzz/replay.c $(COV_LIB_A)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -Iinclude $(COV_FLAGS) tests/fuzz/fuzz_table.c \
	  tests/fuzz/replay.c $(COV_LIB_A) -lm -o $@

.PHONY: coverage
coverage: $(COV_TEST_BIN) $(COV_REPLAY)
	@find $(COV_DIR) -name '*.gcda' -delete
	@for t in $(COV_TEST_BIN); do $$t > $(COV_DIR)/$$(basename $$t).log 2>&1 || \
	  { echo "coverage: $$t failed"; tail -5 $(COV_DIR)/$$(basename $$t).log; exit 1; }; done
	@$(COV_REPLAY) $(FUZZ_CORPUS) $(BUILD)/fuzz/corpus
	@gcovr --root . --filter 'lib/' $(COV_DIR)/lib $(COV_DIR)/tests/lib > $(COV_DIR)/coverage.txt
	@gcovr --root . --filter 'lib/' --branches $(COV_DIR)/lib $(COV_DIR)/tests/lib >> $(COV_DIR)/coverage.txt
	@gcovr --root . --filter 'lib/' --print-summary $(COV_DIR)/lib $(COV_DIR)/tests/lib -o /dev/null | tee -a $(COV_DIR)/coverage.txt
