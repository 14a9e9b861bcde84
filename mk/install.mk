# Installing the library, header, pkg-config file, the tool, its data, man
# page and bash completion, and the Python package.
#   make install   [PREFIX=/usr/local] [DESTDIR=] [LIBDIR=PREFIX/lib]
#                  [PYDIR=PREFIX/lib/python3/dist-packages] (no root needed
#                  for a PREFIX the user owns, e.g. PREFIX=$HOME/.local)
#   make uninstall [same variables]   removes exactly what install wrote
#   make install-check   tests/install/run.sh: install into a temporary
#                  prefix and check all of it, then uninstall
# The installed tool is linked against the shared library with the rpath
# $ORIGIN/../lib (relative to itself: any PREFIX, moved or not, runs without
# LD_LIBRARY_PATH), stripped, its debug information left in
# build/install/boomtab.debug (gnu-debuglink).  The version comes from
# include/boomtab.h (BT_VERSION_MAJOR/MINOR/PATCH), its single source.

comma      := ,
PREFIX     ?= /usr/local
DESTDIR    ?=
INSTALL    ?= install
LIBDIR     ?= $(PREFIX)/lib
PYDIR      ?= $(PREFIX)/lib/python3/dist-packages
DATADIR    := $(PREFIX)/share/boomtab
MANDIR     := $(PREFIX)/share/man/man1
COMPDIR    := $(PREFIX)/share/bash-completion/completions
# The tool's run path to LIBDIR, relative to bin/ when LIBDIR is under PREFIX
# (empty: none, as for a system directory in the .deb).
TOOL_RPATH ?= $(if $(filter $(PREFIX)/%,$(LIBDIR)),$$ORIGIN/..$(patsubst $(PREFIX)%,%,$(LIBDIR)))
BT_VERSION := $(shell awk '/^\#define BT_VERSION_(MAJOR|MINOR|PATCH) / { v[$$2] = $$3 } \
                END { print v["BT_VERSION_MAJOR"] "." v["BT_VERSION_MINOR"] "." v["BT_VERSION_PATCH"] }' include/boomtab.h)
BT_SOMAJOR := $(firstword $(subst ., ,$(BT_VERSION)))
MULTIARCH  := $(shell $(CC) -print-multiarch 2>/dev/null)
# Programs built with `pkg-config --libs boomtab` get an rpath to LIBDIR
# unless it is a directory the dynamic loader searches anyway.
SYSTEM_LIBDIRS := /lib /usr/lib $(if $(MULTIARCH),/lib/$(MULTIARCH) /usr/lib/$(MULTIARCH))
PC_RPATH   := $(if $(filter $(SYSTEM_LIBDIRS),$(LIBDIR)),,-Wl$(comma)-rpath$(comma)$${libdir} )

PIC_DIR    := $(BUILD)/pic
LIB_SO     := $(BUILD)/libboomtab.so
SO_MAP     := $(PIC_DIR)/boomtab.map
PC_FILE    ?= $(BUILD)/boomtab.pc
INST_DIR   ?= $(BUILD)/install
INST_TOOL  := $(INST_DIR)/boomtab.stripped
INST_SO    := $(INST_DIR)/libboomtab.so
MAN_PAGE   := $(BUILD)/man/boomtab.1.gz
COMPLETION := $(BUILD)/boomtab.bash
DATA_FILES := $(sort $(wildcard tables/*.btab) $(wildcard tables/*.json))
# help2man dates the page; the last commit's time keeps the build reproducible
SOURCE_DATE_EPOCH ?= $(shell git log -1 --format=%ct 2>/dev/null || stat -c %Y include/boomtab.h)
export SOURCE_DATE_EPOCH

# What install writes, relative to $(DESTDIR); uninstall removes exactly
# these files, then the two directories that are boomtab's own.
PY_FILES   = $(notdir $(PY_SRC)) _header.py _loop.so
INSTALLED  = $(PREFIX)/include/boomtab.h $(LIBDIR)/libboomtab.a \
             $(LIBDIR)/libboomtab.so.$(BT_VERSION) $(LIBDIR)/libboomtab.so.$(BT_SOMAJOR) \
             $(LIBDIR)/libboomtab.so $(LIBDIR)/pkgconfig/boomtab.pc $(PREFIX)/bin/boomtab \
             $(DATA_FILES:tables/%=$(DATADIR)/%) $(MANDIR)/boomtab.1.gz $(COMPDIR)/boomtab \
             $(PY_FILES:%=$(PYDIR)/boomtab/%)

.PHONY: install uninstall install-check lib-shared FORCE_PC FORCE_RPATH

lib-shared: $(LIB_SO)

$(eval $(call lib_variant,PIC,$(PIC_DIR),$$(CC),$$(LIB_CFLAGS) -fPIC))

# Only the header's functions are exported; the internal bti_ helpers
# (lib/bt_internal.h) stay local, so they can change without an ABI break
# (make api-check checks the exports).
$(SO_MAP): include/boomtab.h
	@mkdir -p $(@D)
	{ echo "BOOMTAB_$(BT_SOMAJOR) {"; echo "  global:"; \
	  printf '#include "boomtab.h"\n' | $(CC) -E -P -Iinclude -x c - | \
	    grep -oE '\bbt_[A-Za-z0-9_]+[[:space:]]*\(' | tr -d ' \t(' | sort -u | sed 's/.*/    &;/'; \
	  echo "  local: *;"; echo "};"; } > $@

$(LIB_SO): $(PIC_OBJ) $(SO_MAP)
	$(CC) -shared -Wl,-soname,libboomtab.so.$(BT_SOMAJOR) -Wl,--version-script,$(SO_MAP) \
	  -Wl,-z,defs -Wl,-z,relro -Wl,-z,now -o $@ $(PIC_OBJ) -Wl,--no-as-needed -lm -lc

# pkg-config file for the install prefix (rewritten when PREFIX changes).
$(PC_FILE): include/boomtab.h FORCE_PC
	@mkdir -p $(@D)
	@printf '%s\n' \
	  'prefix=$(PREFIX)' \
	  'exec_prefix=$${prefix}' \
	  'libdir=$(patsubst $(PREFIX)%,$${exec_prefix}%,$(LIBDIR))' \
	  'includedir=$${prefix}/include' \
	  '' \
	  'Name: boomtab' \
	  'Description: Mass properties of a spinning spacecraft with wire booms from validated tables (C99, no heap)' \
	  'Version: $(BT_VERSION)' \
	  'Cflags: -I$${includedir}' \
	  'Libs: -L$${libdir} $(PC_RPATH)-lboomtab' \
	  'Libs.private: -lm' > $@.tmp
	@cmp -s $@.tmp $@ && rm -f $@.tmp || mv $@.tmp $@

# The installed tool: the build tree's objects linked against the shared
# library with TOOL_RPATH (relinked when it changes), then split into a
# stripped program and its debug information.
$(INST_DIR)/rpath: FORCE_RPATH
	@mkdir -p $(@D)
	@echo '$(TOOL_RPATH)' > $@.tmp; cmp -s $@.tmp $@ && rm -f $@.tmp || mv $@.tmp $@
$(INST_DIR)/boomtab: $(GEN_ARCHIVES) $(LIB_SO) $(INST_DIR)/rpath
	$(CXX) $(CXXFLAGS) -o $@ $(GEN_LINK) $(LIB_SO) $(if $(TOOL_RPATH),-Wl$(comma)-rpath$(comma)'$(TOOL_RPATH)') \
	  -Wl,-z,relro -Wl,-z,now $(GEN_LIBS)
$(INST_TOOL): $(INST_DIR)/boomtab
	objcopy --only-keep-debug $< $(INST_DIR)/boomtab.debug
	objcopy --strip-debug --strip-unneeded --add-gnu-debuglink=$(INST_DIR)/boomtab.debug $< $@
$(INST_SO): $(LIB_SO)
	@mkdir -p $(@D)
	strip --strip-unneeded -o $@ $<

$(MAN_PAGE): $(BOOMTAB) mk/man.sh
	@mkdir -p $(@D)
	bash mk/man.sh $(BOOMTAB) $(@:.gz=)
	gzip -9nf $(@:.gz=)
$(COMPLETION): $(BOOMTAB) mk/completion.sh
	bash mk/completion.sh $(BOOMTAB) $@

INSTALL_DEPS := $(LIB_A) $(INST_SO) $(PC_FILE) $(INST_TOOL) $(MAN_PAGE) $(COMPLETION) python
install: $(INSTALL_DEPS)
	@INSTALL="$(INSTALL)" D="$(DESTDIR)" PREFIX="$(PREFIX)" LIBDIR="$(LIBDIR)" PYDIR="$(PYDIR)" \
	  DATADIR="$(DATADIR)" MANDIR="$(MANDIR)" COMPDIR="$(COMPDIR)" VERSION=$(BT_VERSION) \
	  SOMAJOR=$(BT_SOMAJOR) bash mk/install.sh $(LIB_A) $(INST_SO) $(PC_FILE) $(INST_TOOL) \
	  $(MAN_PAGE) $(COMPLETION) $(PY_PKG) $(DATA_FILES)

uninstall:
	@d="$(DESTDIR)"; n=0; \
	for f in $(INSTALLED); do [ -e "$$d$$f" ] || [ -L "$$d$$f" ] && n=$$((n + 1)); rm -f "$$d$$f"; done; \
	rm -rf "$$d$(PYDIR)/boomtab/__pycache__"; \
	rmdir "$$d$(PYDIR)/boomtab" "$$d$(DATADIR)" 2>/dev/null || true; \
	echo "uninstall: removed $$n files of boomtab $(BT_VERSION) from $$d$(PREFIX)"

install-check: $(INSTALL_DEPS) $(BOOMTAB)
	@bash tests/install/run.sh
