# Monte-Carlo validation of `boomtab locate` (bt_locate) with the full model
# as truth: boom identification, 99.73 % set coverage per region, widths vs
# the Cramer-Rao bound, mode identification, false break calls, and the
# two-boom estimate (identifiability, 2-dof set coverage, curve distance).
# On tables with pair sections the two-boom estimate is the library's
# (bt_locate_pair; a sequence: the search on the library's tilts), and the
# first LOCATE_REF_TRIALS / LOCATE_REF_SEARCH_TRIALS draws are estimated on
# the full model too, as the reference it is compared with.
#   make validate-locate [LOCATE_TRIALS=15000 LOCATE_NOISE_TRIALS=2000 LOCATE_PAIR_TRIALS=2000
#                        LOCATE_SEARCH_TRIALS=80 LOCATE_REF_TRIALS=40 LOCATE_REF_SEARCH_TRIALS=8]
# The same on a test spacecraft (tests/data/spacecraft/<SC>.json), its
# tables generated into build/validate/<SC>/ (never into tables/):
#   make validate-locate-sc SC=themis-like [LOCATE_TRIALS=... LOCATE_SC_FUELS="0.20 0.30 0.40"]
# Figures (docs/plots/locate_*.png; the width plot adds the Monte-Carlo
# medians when validate-locate has written them):
#   make locate-plots
LOCATE_TRIALS       ?= 15000
LOCATE_NOISE_TRIALS ?= 2000
LOCATE_PAIR_TRIALS  ?= 2000
LOCATE_SEARCH_TRIALS ?= 80
LOCATE_REF_TRIALS   ?= 40
LOCATE_REF_SEARCH_TRIALS ?= 8
LOCATE_SC_FUELS     ?= 0.20 0.30 0.40
LOCATE_RUN = --trials $(LOCATE_TRIALS) --noise-trials $(LOCATE_NOISE_TRIALS) \
  --pair-trials $(LOCATE_PAIR_TRIALS) --pair-search-trials $(LOCATE_SEARCH_TRIALS) \
  --reference-trials $(LOCATE_REF_TRIALS) --reference-search-trials $(LOCATE_REF_SEARCH_TRIALS)
.PHONY: validate-locate validate-locate-sc locate-plots
validate-locate: gen
	@mkdir -p docs/plots
	$(BOOMTAB) validate-locate $(LOCATE_RUN) --width-csv docs/plots/locate_width_mc.csv

validate-locate-sc: gen
	@test -n "$(SC)" || { echo "validate-locate-sc: give SC=<name of tests/data/spacecraft/*.json>"; exit 1; }
	@mkdir -p $(BUILD)/validate/$(SC)
	$(BOOMTAB) gen --spacecraft tests/data/spacecraft/$(SC).json --fuel $(LOCATE_SC_FUELS) \
	  --out $(BUILD)/validate/$(SC)/ --no-c-source
	$(BOOMTAB) validate-locate --spacecraft tests/data/spacecraft/$(SC).json $(LOCATE_RUN) \
	  $(foreach f,$(LOCATE_SC_FUELS),--table $(BUILD)/validate/$(SC)/$(SC)-f$(f).btab)

locate-plots: deps
	@$(MAKE) --no-print-directory gen
	@mkdir -p docs/plots
	$(BOOMTAB) locate-plots --dir docs/plots

# `boomtab locate` end to end (part of `make test`): keys, fuel and
# provenance, consistency, a sequence, an opposite pair, refusals naming the
# option, invert's sigma and consistency, inspect; then every table-reading
# command on three test spacecraft (tables in a temporary directory).
.PHONY: locate-cli-check
locate-cli-check: $(BOOMTAB)
	@bash tests/cli/locate.sh $(BOOMTAB) && bash tests/cli/spacecraft.sh $(BOOMTAB)
