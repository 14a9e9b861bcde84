# boomtab — top-level build.  On a fresh Debian machine:
#   make demo   # installs what is missing, builds, generates tables, prints a report
#   make test   # runs every test
# Everything is built into build/; nothing outside the tree is touched except
# by `make deps` (Debian packages) and `make install`.
#
# Layers (docs/architecture.md): the C library (lib/, include/) stands on its
# own; the generator (gen/) is one static library per layer, built so that a
# layer sees only the headers of the layers below it (a backwards #include
# does not compile: `make check-layers`) and linked in one direction only.

SHELL    := /bin/bash
BUILD    := build
CC       ?= cc
CXX      ?= g++
CFLAGS   ?= -O2
CXXFLAGS ?= -O2 -g
# The C library: strict C99, no extensions, warnings are errors.  User
# CFLAGS come first, so they can add (optimisation, debug information) but
# not take away: the rules below come after them and win.
LIB_STRICT := -std=c99 -pedantic -Wall -Wextra -Werror -Wshadow -Wconversion -Wno-sign-conversion
LIB_CFLAGS := $(CFLAGS) $(LIB_STRICT) -Iinclude
SAN_FLAGS  := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1
GEN_CXXFLAGS := -std=c++17 -Wall -Wextra $(shell pkg-config --cflags eigen3 2>/dev/null)
GEN_LIBS   := -lceres -lglog -lgflags -llapacke -llapack -lblas -lpthread -lm -lgsl -lgslcblas
CMOCKA     := $(shell pkg-config --cflags --libs cmocka 2>/dev/null || echo -lcmocka)
# Test programs (not flight code): strict C99 too, without -Wconversion.
TEST_CFLAGS := -std=c99 -Wall -Wextra -Werror -Iinclude -Itests

# Debian packages the project needs (build, tests, plots, checks).
DEB_PKGS := g++ gcc clang make pkg-config libeigen3-dev liblapacke-dev libopenblas-dev \
            libceres-dev libcmocka-dev nlohmann-json3-dev libcli11-dev gnuplot-nox \
            libgsl-dev cppcheck valgrind libclang-rt-14-dev jq clang-format gcovr \
            python3-cffi python3-numpy python3-pytest python3-pip python3-setuptools help2man \
            dpkg-dev lintian

.PHONY: all deps lib gen tests test demo bench plots tables clean calibrate \
        check-lib-heap check-layers FORCE
.DELETE_ON_ERROR:

all: lib gen tests

# ---------------------------------------------------------------- packages
# Installs exactly the missing packages: one `apt-get update`, then one
# `apt-get install -y` (mk/deps.sh; sudo when not root).
deps:
	@bash mk/deps.sh deps $(DEB_PKGS)

# ---------------------------------------------------------------- C library
# One pattern rule per build variant of the library: $(call lib_variant,
# NAME, DIR, COMPILER, FLAGS) defines NAME_OBJ and NAME_A (DIR/libboomtab.a)
# and the rule DIR/lib/%.o: lib/%.c.  Variants: production (here), ASan/UBSan
# (here), PIC (mk/install.mk), valgrind (mk/quality.mk), Cortex-M4 and
# PowerPC (mk/target.mk), coverage (mk/quality.mk).  Header dependencies
# come from the compiler (-MMD).
LIB_SRC := $(wildcard lib/*.c)
define lib_variant
$(1)_OBJ := $$(LIB_SRC:lib/%.c=$(2)/lib/%.o)
$(1)_A   := $(2)/libboomtab.a
$(2)/lib/%.o: lib/%.c
	@mkdir -p $$(@D)
	$(3) $(4) -MMD -MP -c $$< -o $$@
$$($(1)_A): $$($(1)_OBJ)
	rm -f $$@ && $(or $(5),ar) rcs $$@ $$^
-include $$($(1)_OBJ:.o=.d)
endef

$(eval $(call lib_variant,LIB,$(BUILD),$$(CC),$$(LIB_CFLAGS) -fstack-usage))
$(eval $(call lib_variant,SAN,$(BUILD)/san,$$(CC),$$(LIB_CFLAGS) $$(SAN_FLAGS)))

lib: $(LIB_A)

# The archive must not reference the heap allocator.
check-lib-heap: $(LIB_A)
	@if nm $(LIB_A) | grep -Eq ' U (malloc|calloc|realloc|free|aligned_alloc)$$'; then \
	  echo "FAIL: $(LIB_A) references the heap allocator"; nm $(LIB_A) | grep -E ' U (malloc|calloc|realloc|free)'; exit 1; \
	else echo "check-lib-heap: no heap allocator in $(LIB_A)"; fi

# ---------------------------------------------------------------- generator
# Each layer, bottom first, with the layers it may use.  The data flow is
# spacecraft.json -> model -> tables (fits, table bytes) -> C library; the
# studies that read tables (locate) sit above the tables, and cli above all.
GEN_LAYERS := io model calibrate tables locate diagnose attitude cli
USES_io        :=
USES_model     := io
USES_calibrate := model io
USES_tables    := model io
USES_locate    := tables model io
USES_diagnose  := model io
USES_attitude  := locate diagnose tables model io
USES_cli       := attitude locate diagnose calibrate tables model io
# Layers that may include the C library's header (they read or write table bytes),
# and those that may include its table layout, lib/bt_format.h (they write the bytes).
USES_LIBRARY   := tables locate attitude cli
USES_FORMAT    := tables
# Eigen with LAPACKE only where larger dense problems are solved (fit
# Jacobians, covariance); fixed 3x3 work stays on Eigen's own kernels.
FLAGS_calibrate := -DEIGEN_USE_LAPACKE
FLAGS_tables    := -DEIGEN_USE_LAPACKE
FLAGS_diagnose  := -DEIGEN_USE_LAPACKE
# The shipped default spacecraft is compiled into the tool (model/spacecraft.cpp).
FLAGS_model     := -I$(BUILD)/gen

# $(call gen_layer,L): L's include view $(BUILD)/inc/L (a link to each layer
# it may see, to boomtab.h if it may use the library and to bt_format.h if it
# may write table bytes), its objects and
# its archive $(BUILD)/gen/libbt_L.a.  The view is rewritten only when the
# layer's uses change, and objects wait for it without depending on it.
define gen_layer
$(1)_SRC  := $$(wildcard gen/$(1)/*.cpp)
$(1)_OBJ  := $$($(1)_SRC:%.cpp=$(BUILD)/%.o)
$(1)_A    := $(BUILD)/gen/libbt_$(1).a
$(1)_VIEW := $(1) $$(USES_$(1)) $$(if $$(filter $(1),$$(USES_LIBRARY)),boomtab.h) \
             $$(if $$(filter $(1),$$(USES_FORMAT)),bt_format.h)
$(BUILD)/inc/$(1)/.view: FORCE
	@bash mk/layer-view.sh $$(@D) $(CURDIR) $$($(1)_VIEW)
$(BUILD)/gen/$(1)/%.o: gen/$(1)/%.cpp | $(BUILD)/inc/$(1)/.view
	@mkdir -p $$(@D)
	$$(CXX) $$(CXXFLAGS) $$(GEN_CXXFLAGS) -I$(BUILD)/inc/$(1) $$(FLAGS_$(1)) -MMD -MP -c $$< -o $$@
$$($(1)_A): $$($(1)_OBJ)
	rm -f $$@ && ar rcs $$@ $$^
-include $$($(1)_OBJ:.o=.d)
endef
$(foreach L,$(GEN_LAYERS),$(eval $(call gen_layer,$(L))))

$(BUILD)/gen/default_spacecraft.inc: tables/mms-like.json
	@mkdir -p $(@D)
	{ printf 'R"json('; cat $<; printf ')json"\n'; } > $@
$(BUILD)/gen/model/spacecraft.o: $(BUILD)/gen/default_spacecraft.inc

# Archives top layer first: a reference from a lower layer to a higher one
# cannot be resolved, so it fails to link as well as to compile.
GEN_ARCHIVES := $(foreach L,$(GEN_LAYERS),$($(L)_A))
GEN_LINK     := $(foreach L,cli attitude diagnose locate tables calibrate model io,$($(L)_A))
BOOMTAB      := $(BUILD)/boomtab

gen: $(BOOMTAB)

$(BOOMTAB): $(GEN_ARCHIVES) $(LIB_A)
	$(CXX) $(CXXFLAGS) -o $@ $(GEN_LINK) $(LIB_A) $(GEN_LIBS)

# Every layer against every layer it may not use: including one of its
# headers must fail to compile (mk/check-layers.sh).
check-layers: $(foreach L,$(GEN_LAYERS),$(BUILD)/inc/$(L)/.view)
	@bash mk/check-layers.sh "$(CXX) $(GEN_CXXFLAGS)" $(BUILD)/inc "$(GEN_LAYERS)"

# ---------------------------------------------------------------- tests
# Generator tests see and link every layer but cli; library tests link the
# sanitized archive.
TEST_LIB_SRC := $(wildcard tests/lib/test_*.c)
TEST_LIB_BIN := $(TEST_LIB_SRC:tests/lib/%.c=$(BUILD)/tests/lib/%)
# test_crc once more on the nibble-wise CRC (lib/crc32.c built with
# -DBT_CRC_SMALL, as on the Cortex-M4): both code paths against the bit-wise
# definition.  nm checks the object holds the one 64 B table, so the define
# cannot silently miss.
CRC_SMALL_O  := $(BUILD)/tests/lib/crc32_small.o
TEST_LIB_BIN += $(BUILD)/tests/lib/test_crc_small
$(CRC_SMALL_O): lib/crc32.c include/boomtab.h
	@mkdir -p $(@D)
	$(CC) $(LIB_CFLAGS) $(SAN_FLAGS) -DBT_CRC_SMALL -c $< -o $@
	@nm -S $@ | grep -Eq '^[0-9a-f]+ 0+40 r crc_nibble$$' || { echo "$@: not the 64 B nibble table"; rm -f $@; exit 1; }
$(BUILD)/tests/lib/test_crc_small: tests/lib/test_crc.c $(CRC_SMALL_O)
	$(CC) $(TEST_CFLAGS) $(SAN_FLAGS) $^ $(CMOCKA) -lm -o $@
TEST_GEN_SRC := $(wildcard tests/gen/test_*.cpp)
TEST_GEN_BIN := $(TEST_GEN_SRC:tests/gen/%.cpp=$(BUILD)/tests/gen/%)
USES_tests   := attitude diagnose locate calibrate tables model io
TEST_GEN_LINK := $(foreach L,$(USES_tests),$($(L)_A))

tests: $(TEST_LIB_BIN) $(TEST_GEN_BIN)

# $(call test_c_variant,DIR,ARCHIVE,FLAGS): C test programs DIR/tests/lib/%.
define test_c_variant
$(1)/tests/lib/%: tests/lib/%.c $(2)
	@mkdir -p $$(@D)
	$$(CC) $$(TEST_CFLAGS) $(3) -MMD -MP $$< $(2) $$(CMOCKA) -lm -o $$@
-include $$(TEST_LIB_SRC:tests/lib/%.c=$(1)/tests/lib/%.d)
endef
$(eval $(call test_c_variant,$(BUILD),$(SAN_A),$$(SAN_FLAGS)))

$(BUILD)/inc/tests/.view: FORCE
	@bash mk/layer-view.sh $(@D) $(CURDIR) $(USES_tests) boomtab.h
# Compiled and linked apart, so the compile step is cached by tools like ccache.
$(BUILD)/tests/gen/%.o: tests/gen/%.cpp | $(BUILD)/inc/tests/.view
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(GEN_CXXFLAGS) -I$(BUILD)/inc/tests -Itests -MMD -MP -c $< -o $@
$(BUILD)/tests/gen/%: $(BUILD)/tests/gen/%.o $(TEST_GEN_LINK) $(LIB_A)
	$(CXX) $(CXXFLAGS) $< $(TEST_GEN_LINK) $(LIB_A) $(GEN_LIBS) $(CMOCKA) -o $@
-include $(TEST_GEN_BIN:=.d)
.SECONDARY: $(TEST_GEN_BIN:=.o)

# Every cmocka binary, then the checks below, all of them even after a
# failure; the last line is the overall count (mk/run-suites.sh).
CHECKS := check-lib-heap check-layers format-check quality install-check examples-check locate-cli-check \
          attitude-cli-check \
          python-check deb-check hostile-check diagnose-cli-check
test: deps
	@$(MAKE) --no-print-directory -j$(shell nproc 2>/dev/null || echo 2) all
	@BOOMTAB=$(CURDIR)/$(BOOMTAB) bash mk/run-suites.sh "$(MAKE) --no-print-directory" \
	  "$(TEST_LIB_BIN) $(TEST_GEN_BIN)" "$(CHECKS)"

# ---------------------------------------------------------------- main job
demo: deps
	@$(MAKE) --no-print-directory gen
	@$(MAKE) --no-print-directory tables
	@$(BOOMTAB) report

calibrate: gen
	$(BOOMTAB) calibrate --out tables/mms-like.json

FUELS := 0.0 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1.0
tables: gen
	@mkdir -p tables
	$(BOOMTAB) gen --fuel $(FUELS) --compact-pairs --out tables/

bench: deps
	@$(MAKE) --no-print-directory gen
	$(BOOMTAB) bench
	@$(MAKE) --no-print-directory bench-compare
	@$(MAKE) --no-print-directory bench-python

plots: deps
	@$(MAKE) --no-print-directory gen
	@mkdir -p docs/plots
	$(BOOMTAB) plots --dir docs/plots

# Source formatting (.clang-format); the generated tables/*.c are left as written.
FORMAT_SRC = $(wildcard gen/*/*.cpp gen/*/*.hpp lib/*.c lib/*.h include/*.h tests/*.h tests/*/*.c \
               tests/*/*.h tests/*/*.hpp tests/*/*.cpp bench/*.c target/*.c examples/*/*.c python/boomtab/*.[ch])
.PHONY: format format-check
format:
	clang-format -i $(FORMAT_SRC)
format-check:
	@clang-format --dry-run -Werror $(FORMAT_SRC) && echo "format-check: $(words $(FORMAT_SRC)) files formatted"

clean:
	rm -rf $(BUILD)

FORCE:

# Further targets live in mk/*.mk, one file a concern (fuzz, target-check,
# install, validation runs ...).
-include $(sort $(wildcard mk/*.mk))
