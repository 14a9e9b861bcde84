# boomtab — top-level build.  On a fresh Debian machine:
#   make demo   # installs what is missing, builds, generates tables, prints a report
#   make test   # runs every test
# Everything is built into build/; nothing outside the tree is touched except
# by `make deps` (Debian packages) and `make install`.

SHELL    := /bin/bash
BUILD    := build
CC       ?= cc
CXX      ?= g++
# The C library: strict C99, no extensions, warnings are errors.
LIB_CFLAGS := -std=c99 -pedantic -Wall -Wextra -Werror -Wshadow -Wconversion \
              -Wno-sign-conversion -O2 -Iinclude
SAN_FLAGS  := -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1
CXXFLAGS   ?= -O2 -g
GEN_CXXFLAGS := -std=c++17 -Wall -Wextra -Igen -Iinclude -I$(BUILD)/gen \
                $(shell pkg-config --cflags eigen3 2>/dev/null)
# Eigen with LAPACKE only where larger dense problems are solved (fit
# Jacobians, covariance); fixed 3x3 work stays on Eigen's own kernels.
LAPACKE_DIRS := gen/fit gen/diagnose
GEN_LIBS   := -lceres -lglog -lgflags -llapacke -llapack -lblas -lpthread -lm
CMOCKA     := $(shell pkg-config --cflags --libs cmocka 2>/dev/null || echo -lcmocka)

# Debian packages the project needs (build, tests, plots, checks).
DEB_PKGS := g++ gcc clang make pkg-config libeigen3-dev liblapacke-dev libopenblas-dev \
            libceres-dev libcmocka-dev nlohmann-json3-dev libcli11-dev gnuplot-nox \
            libgsl-dev cppcheck valgrind libclang-rt-14-dev jq

LIB_SRC  := $(wildcard lib/*.c)
LIB_OBJ  := $(LIB_SRC:%.c=$(BUILD)/%.o)
SAN_OBJ  := $(LIB_SRC:%.c=$(BUILD)/san/%.o)
LIB_A    := $(BUILD)/libboomtab.a
SAN_A    := $(BUILD)/san/libboomtab.a

GEN_SRC  := $(wildcard gen/*/*.cpp)
GEN_OBJ  := $(GEN_SRC:%.cpp=$(BUILD)/%.o)
GEN_MAIN := $(BUILD)/gen/cli/main.o
GEN_CORE := $(filter-out $(GEN_MAIN),$(GEN_OBJ))
BOOMTAB  := $(BUILD)/boomtab

TEST_LIB_SRC := $(wildcard tests/lib/test_*.c)
TEST_LIB_BIN := $(TEST_LIB_SRC:tests/lib/%.c=$(BUILD)/tests/lib/%)
TEST_GEN_SRC := $(wildcard tests/gen/test_*.cpp)
TEST_GEN_BIN := $(TEST_GEN_SRC:tests/gen/%.cpp=$(BUILD)/tests/gen/%)

DEFAULT_SC := tables/mms-like.json
FUELS    := 0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1.0

.PHONY: all deps lib gen tests test demo bench plots tables clean calibrate \
        check-lib-heap
.DELETE_ON_ERROR:

all: lib gen tests

# ---------------------------------------------------------------- packages
# Installs exactly the missing packages: one `apt-get update`, then one
# `apt-get install -y`. Uses sudo when not root.
deps:
	@missing=""; for p in $(DEB_PKGS); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  SUDO=""; [ "$$(id -u)" = 0 ] || SUDO=sudo; \
	  echo "deps: installing$$missing"; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing >/dev/null || exit 1; \
	else echo "deps: all $(words $(DEB_PKGS)) packages present"; fi

# ---------------------------------------------------------------- C library
lib: $(LIB_A)

$(BUILD)/lib/%.o: lib/%.c $(wildcard include/*.h lib/*.h)
	@mkdir -p $(@D)
	$(CC) $(LIB_CFLAGS) -fstack-usage -c $< -o $@

$(BUILD)/san/lib/%.o: lib/%.c $(wildcard include/*.h lib/*.h)
	@mkdir -p $(@D)
	$(CC) $(LIB_CFLAGS) $(SAN_FLAGS) -c $< -o $@

$(LIB_A): $(LIB_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

$(SAN_A): $(SAN_OBJ)
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $^

# The archive must not reference the heap allocator.
check-lib-heap: $(LIB_A)
	@if nm $(LIB_A) | grep -Eq ' U (malloc|calloc|realloc|free|aligned_alloc)$$'; then \
	  echo "FAIL: $(LIB_A) references the heap allocator"; nm $(LIB_A) | grep -E ' U (malloc|calloc|realloc|free)'; exit 1; \
	else echo "check-lib-heap: no heap allocator in $(LIB_A)"; fi

# ---------------------------------------------------------------- generator
gen: $(BOOMTAB)

# The shipped default spacecraft is compiled into the tool.
$(BUILD)/gen/default_spacecraft.inc: $(DEFAULT_SC)
	@mkdir -p $(@D)
	{ printf 'R"json('; cat $<; printf ')json"\n'; } > $@

$(BUILD)/gen/model/spacecraft.o: $(BUILD)/gen/default_spacecraft.inc

# Header dependencies come from the compiler (-MMD): Eigen and Ceres make
# every translation unit slow, so a header edit rebuilds only its users.
$(BUILD)/gen/%.o: gen/%.cpp
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(GEN_CXXFLAGS) -MMD -MP $(if $(filter $(LAPACKE_DIRS),$(patsubst %/,%,$(dir $<))),-DEIGEN_USE_LAPACKE) -c $< -o $@

-include $(GEN_OBJ:.o=.d)

$(BOOMTAB): $(GEN_OBJ) $(LIB_A)
	$(CXX) $(CXXFLAGS) -o $@ $(GEN_OBJ) $(LIB_A) $(GEN_LIBS)

# ---------------------------------------------------------------- tests
tests: $(TEST_LIB_BIN) $(TEST_GEN_BIN)

$(BUILD)/tests/lib/%: tests/lib/%.c $(SAN_A) $(wildcard tests/*.h tests/lib/*.h)
	@mkdir -p $(@D)
	$(CC) -std=c99 -Wall -Wextra -Werror -Iinclude -Itests $(SAN_FLAGS) $< $(SAN_A) $(CMOCKA) -lm -o $@

$(BUILD)/tests/gen/%: tests/gen/%.cpp $(GEN_CORE) $(LIB_A) $(wildcard tests/*.h)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(GEN_CXXFLAGS) -Itests $< $(GEN_CORE) $(LIB_A) $(GEN_LIBS) $(CMOCKA) -o $@

# Runs every test binary; the last line is the overall count.
# Test suites: every cmocka binary, then the quality checks (cppcheck,
# valgrind, a bounded fuzz run, API documentation) and the install check.
CHECKS := check-lib-heap quality install-check examples-check locate-cli-check
test: deps
	@$(MAKE) --no-print-directory -j$(shell nproc 2>/dev/null || echo 2) all
	@pass=0; fail=0; failed=""; \
	for t in $(TEST_LIB_BIN) $(TEST_GEN_BIN); do \
	  echo "== $$t"; \
	  if (cd $(CURDIR) && BOOMTAB=$(CURDIR)/$(BOOMTAB) $$t); then pass=$$((pass+1)); else fail=$$((fail+1)); failed="$$failed $$t"; fi; \
	done; \
	for c in $(CHECKS); do \
	  echo "== make $$c"; \
	  if $(MAKE) --no-print-directory $$c; then pass=$$((pass+1)); else fail=$$((fail+1)); failed="$$failed $$c"; fi; \
	done; \
	[ -z "$$failed" ] || echo "failed:$$failed"; \
	echo "suites: $$pass passed, $$fail failed"; \
	[ $$fail = 0 ]

# ---------------------------------------------------------------- main job
demo: deps
	@$(MAKE) --no-print-directory gen
	@$(MAKE) --no-print-directory tables
	@$(BOOMTAB) report

calibrate: gen
	$(BOOMTAB) calibrate --out $(DEFAULT_SC)

tables: gen
	@mkdir -p tables
	$(BOOMTAB) gen --fuel $(FUELS) --out tables/

bench: deps
	@$(MAKE) --no-print-directory gen
	$(BOOMTAB) bench

plots: deps
	@$(MAKE) --no-print-directory gen
	@mkdir -p docs/plots
	$(BOOMTAB) plots --dir docs/plots

clean:
	rm -rf $(BUILD)

# Further targets live in mk/*.mk, one file a concern (fuzz, target-check,
# install, validation runs ...).
-include $(sort $(wildcard mk/*.mk))
