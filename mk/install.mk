# Installing the library, its header, a pkg-config file and the tool.
#   make install   [PREFIX=/usr/local] [DESTDIR=]   (no root needed for a
#                  PREFIX the user owns, e.g. PREFIX=$HOME/.local)
#   make uninstall [PREFIX=...]   removes exactly the files install wrote
#   make install-check            install into a temporary prefix, build and
#                                 run tests/install/hello.c with pkg-config
#                                 only, uninstall, check nothing is left
# The version comes from include/boomtab.h (BT_VERSION_MAJOR/MINOR/PATCH),
# its single source.

PREFIX     ?= /usr/local
DESTDIR    ?=
INSTALL    ?= install
BT_VERSION := $(shell awk '/^\#define BT_VERSION_(MAJOR|MINOR|PATCH) / { v[$$2] = $$3 } \
                END { print v["BT_VERSION_MAJOR"] "." v["BT_VERSION_MINOR"] "." v["BT_VERSION_PATCH"] }' include/boomtab.h)
BT_SOMAJOR := $(firstword $(subst ., ,$(BT_VERSION)))

PIC_DIR    := $(BUILD)/pic
LIB_SO     := $(BUILD)/libboomtab.so
SO_MAP     := $(PIC_DIR)/boomtab.map
PC_FILE    := $(BUILD)/boomtab.pc

# What install writes, relative to $(DESTDIR)$(PREFIX); uninstall removes
# exactly these files (directories stay: they may have been there before).
INSTALLED  := include/boomtab.h lib/libboomtab.a lib/libboomtab.so.$(BT_VERSION) \
              lib/libboomtab.so.$(BT_SOMAJOR) lib/libboomtab.so lib/pkgconfig/boomtab.pc bin/boomtab

.PHONY: install uninstall install-check lib-shared

lib-shared: $(LIB_SO)

$(eval $(call lib_variant,PIC,$(PIC_DIR),$$(CC),$$(LIB_CFLAGS) -fPIC))

# Only the header's functions are exported; the lib/bt_internal.h helpers
# stay local, so they can change without an ABI break.
$(SO_MAP): include/boomtab.h
	@mkdir -p $(@D)
	{ echo "BOOMTAB_$(BT_SOMAJOR) {"; echo "  global:"; \
	  printf '#include "boomtab.h"\n' | $(CC) -E -P -Iinclude -x c - | \
	    grep -oE '\bbt_[A-Za-z0-9_]+[[:space:]]*\(' | tr -d ' \t(' | sort -u | sed 's/.*/    &;/'; \
	  echo "  local: *;"; echo "};"; } > $@

$(LIB_SO): $(PIC_OBJ) $(SO_MAP)
	$(CC) -shared -Wl,-soname,libboomtab.so.$(BT_SOMAJOR) -Wl,--version-script,$(SO_MAP) \
	  -Wl,-z,defs -o $@ $(PIC_OBJ) -lm

# pkg-config file for the install prefix (rewritten when PREFIX changes).
$(PC_FILE): include/boomtab.h FORCE_PC
	@mkdir -p $(@D)
	@printf '%s\n' \
	  'prefix=$(PREFIX)' \
	  'exec_prefix=$${prefix}' \
	  'libdir=$${exec_prefix}/lib' \
	  'includedir=$${prefix}/include' \
	  '' \
	  'Name: boomtab' \
	  'Description: Mass properties of a spinning spacecraft with wire booms from validated tables (C99, no heap)' \
	  'Version: $(BT_VERSION)' \
	  'Cflags: -I$${includedir}' \
	  'Libs: -L$${libdir} -lboomtab' \
	  'Libs.private: -lm' > $@.tmp
	@cmp -s $@.tmp $@ && rm -f $@.tmp || mv $@.tmp $@

.PHONY: FORCE_PC
FORCE_PC:

install: $(LIB_A) $(LIB_SO) $(PC_FILE) $(BOOMTAB)
	@INSTALL="$(INSTALL)" bash mk/install.sh "$(DESTDIR)$(PREFIX)" $(BT_VERSION) $(BT_SOMAJOR) \
	  $(LIB_A) $(LIB_SO) $(PC_FILE) $(BOOMTAB)

uninstall:
	@d="$(DESTDIR)$(PREFIX)"; \
	for f in $(INSTALLED); do rm -f "$$d/$$f"; done; \
	echo "uninstall: removed boomtab $(BT_VERSION) from $$d"

install-check: $(LIB_A) $(LIB_SO) $(BOOMTAB)
	@bash tests/install/run.sh
