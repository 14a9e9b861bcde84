# Quality checks (part of the test run):
#   make quality          everything below, each step timed (~1 min)
#   make quality-cppcheck cppcheck over lib/ and include/, no findings allowed
#   make quality-valgrind the C library tests, built again without
#                         sanitizers into build/vg/, under valgrind memcheck
#   make fuzz-short       (mk/fuzz.mk) a 20 s libFuzzer run of the loader
#   make api-check        every exported symbol and API function is in docs/api.md
# cppcheck, valgrind and clang come with `make deps`.

VG_DIR      := $(BUILD)/vg
VG_LIB_OBJ  := $(LIB_SRC:%.c=$(VG_DIR)/%.o)
VG_LIB_A    := $(VG_DIR)/libboomtab.a
VG_TEST_BIN := $(TEST_LIB_SRC:tests/lib/%.c=$(VG_DIR)/tests/lib/%)
# ASan/UBSan and valgrind do not mix: the library and tests are built a
# second time with -g only, so memcheck sees the real allocator and stack.
VG_CFLAGS   := -g -O1
VALGRIND    := valgrind --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect,possible -q

CPPCHECK := cppcheck --enable=warning,style,performance,portability --error-exitcode=1 \
            --inline-suppr -Iinclude

.PHONY: quality quality-cppcheck quality-valgrind api-check

$(VG_DIR)/lib/%.o: lib/%.c $(wildcard include/*.h lib/*.h)
	@mkdir -p $(@D)
	$(CC) $(LIB_CFLAGS) $(VG_CFLAGS) -c $< -o $@

$(VG_LIB_A): $(VG_LIB_OBJ)
	rm -f $@ && ar rcs $@ $^

$(VG_DIR)/tests/lib/%: tests/lib/%.c $(VG_LIB_A) $(wildcard tests/*.h tests/lib/*.h)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -Iinclude -Itests $(VG_CFLAGS) $< $(VG_LIB_A) $(CMOCKA) -lm -o $@

quality-cppcheck:
	@$(CPPCHECK) -q lib include && echo "cppcheck: no findings in lib/ include/"

quality-valgrind: $(VG_TEST_BIN)
	@fail=0; for t in $(VG_TEST_BIN); do \
	  if $(VALGRIND) --log-file=$$t.valgrind $$t > $$t.out 2>&1; then \
	    echo "valgrind: $$(basename $$t): 0 errors"; \
	  else echo "valgrind: $$(basename $$t): FAILED"; cat $$t.valgrind; tail -20 $$t.out; fail=1; fi; \
	done; [ $$fail = 0 ]

api-check: $(LIB_A)
	@bash tests/api/check_documented.sh $(LIB_A) include/boomtab.h docs/api.md

# Steps one after another (so the timings mean something), all of them
# even after a failure; the last line says which failed.
quality:
	@failed=""; for step in quality-cppcheck quality-valgrind fuzz-short api-check; do \
	  t0=$$(date +%s.%N); \
	  if $(MAKE) --no-print-directory -s $$step > $(BUILD)/$$step.log 2>&1; then r=ok; else r=FAILED; failed="$$failed $$step"; fi; \
	  t1=$$(date +%s.%N); \
	  if [ $$r = ok ]; then grep -E '^(cppcheck|valgrind|api-check):|^Done [0-9]+ runs' $(BUILD)/$$step.log | sed 's/^/   /'; \
	  else tail -40 $(BUILD)/$$step.log; fi; \
	  printf 'quality: %-18s %-6s %5.1f s\n' $$step $$r $$(awk -v a=$$t0 -v b=$$t1 'BEGIN { print b - a }'); \
	done; \
	if [ -z "$$failed" ]; then echo "quality: all checks passed"; else echo "quality: failed:$$failed"; exit 1; fi
