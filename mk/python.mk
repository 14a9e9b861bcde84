# The Python package boomtab (python/): the C library through cffi, ABI mode.
#   make python        stage it in build/python/boomtab: the sources, the
#                      declarations derived from include/boomtab.h
#                      (_header.py) and the compiled C loops (_loop.so)
#   make python-check  its pytest suite against the `boomtab` tool's JSON
#                      (part of make test), with an offline `pip install`
#   make bench-python  vectorised eval against a Python loop (ratio)
# Debian's interpreter and packages only (python3-cffi, -numpy, -pytest).

PYTHON    := /usr/bin/python3
PY_DIR    := $(BUILD)/python
PY_PKG    := $(PY_DIR)/boomtab
PY_SRC    := $(wildcard python/boomtab/*.py)
PY_STAGED := $(PY_SRC:python/boomtab/%=$(PY_PKG)/%) $(PY_PKG)/_header.py $(PY_PKG)/_loop.so
PY_ENV    := PYTHONPATH=$(CURDIR)/$(PY_DIR) PYTHONDONTWRITEBYTECODE=1

.PHONY: python python-check bench-python

python: $(PY_STAGED) $(LIB_SO)

$(PY_PKG)/%.py: python/boomtab/%.py
	@mkdir -p $(@D)
	cp $< $@

$(PY_PKG)/_header.py: include/boomtab.h python/build_header.py python/boomtab/_loop.h
	@mkdir -p $(@D)
	CC="$(CC)" $(PYTHON) python/build_header.py include/boomtab.h $@

# Not flight code, but kept to the library's warnings.  Its bt_* symbols stay
# undefined: they bind to the library the binding opened first (RTLD_GLOBAL).
$(PY_PKG)/_loop.so: python/boomtab/_loop.c python/boomtab/_loop.h include/boomtab.h
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -std=c99 -pedantic -Wall -Wextra -Werror -fPIC -shared -Iinclude $< -o $@ \
	  -Wl,-z,relro -Wl,-z,now -Wl,--no-as-needed -lc

python-check: python $(BOOMTAB)
	@$(PY_ENV) BOOMTAB=$(CURDIR)/$(BOOMTAB) $(PYTHON) -m pytest -q -p no:cacheprovider python/tests

bench-python: python
	@$(PY_ENV) $(PYTHON) python/bench/bench_eval.py
