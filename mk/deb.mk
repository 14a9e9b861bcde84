# The Debian package: `make deb` builds build/deb/boomtab_VERSION-1_ARCH.deb
# (dpkg-deb) with the library (shared, static, header, .pc), the tool, its
# data, man page and bash completion, and the Python package: `make install`
# into a staging root with PREFIX=/usr, the library in the multiarch
# directory and no rpath (the loader finds /usr/lib/<triplet> itself), then
# mk/deb.sh adds the control files (Depends from dpkg-shlibdeps).
#   make deb-check        tests/install/deb.sh: contents, lintian, and an
#                         install / run / purge cycle (dpkg --root); in make test
#   make deb-fresh-check  tests/install/deb-fresh.sh: apt-get install, run and
#                         purge on a fresh minimal Debian (debootstrap; slow, root)

DEB_ARCH    := $(shell dpkg --print-architecture 2>/dev/null)
DEB_DIR     := $(BUILD)/deb
DEB_ROOT    := $(DEB_DIR)/root
# boomtab.deb: a link to the package, boomtab_VERSION-1_ARCH.deb (the
# version is read later, in install.mk)
DEB_FILE    := $(DEB_DIR)/boomtab.deb

.PHONY: deb deb-check deb-fresh-check

deb: $(DEB_FILE)

# (the sub-make links the package's tool, without an rpath, in a build
# directory of its own, so it and the one of `make install` do not relink
# each other)
$(DEB_FILE): $(LIB_A) $(INST_SO) $(MAN_PAGE) $(COMPLETION) python $(GEN_ARCHIVES) mk/deb.sh FORCE
	rm -rf $(DEB_ROOT)
	@$(MAKE) --no-print-directory -s install DESTDIR=$(CURDIR)/$(DEB_ROOT) PREFIX=/usr \
	  LIBDIR=/usr/lib/$(MULTIARCH) PYDIR=/usr/lib/python3/dist-packages \
	  INST_DIR=$(DEB_DIR)/install PC_FILE=$(DEB_DIR)/boomtab.pc TOOL_RPATH=
	bash mk/deb.sh $(DEB_ROOT) $(BT_VERSION)-1 $(DEB_ARCH) $(MULTIARCH) $@

deb-check: $(DEB_FILE)
	@bash tests/install/deb.sh $(DEB_FILE) $(MULTIARCH)

deb-fresh-check: $(DEB_FILE)
	@bash tests/install/deb-fresh.sh $(DEB_FILE)
