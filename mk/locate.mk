# Monte-Carlo validation of `boomtab locate` (bt_locate) with the full model
# as truth: boom identification, 99.73 % set coverage per region, widths vs
# the Cramer-Rao bound, mode identification, false break calls, and the
# two-boom estimate (identifiability, 2-dof set coverage, curve distance).
#   make validate-locate [LOCATE_TRIALS=15000 LOCATE_NOISE_TRIALS=2000 LOCATE_PAIR_TRIALS=2000
#                        LOCATE_SEARCH_TRIALS=80]
# Figures (docs/plots/locate_*.png; the width plot adds the Monte-Carlo
# medians when validate-locate has written them):
#   make locate-plots
LOCATE_TRIALS       ?= 15000
LOCATE_NOISE_TRIALS ?= 2000
LOCATE_PAIR_TRIALS  ?= 2000
LOCATE_SEARCH_TRIALS ?= 80
.PHONY: validate-locate locate-plots
validate-locate: gen
	@mkdir -p docs/plots
	$(BOOMTAB) validate-locate --trials $(LOCATE_TRIALS) --noise-trials $(LOCATE_NOISE_TRIALS) \
	  --pair-trials $(LOCATE_PAIR_TRIALS) --pair-search-trials $(LOCATE_SEARCH_TRIALS) --width-csv docs/plots/locate_width_mc.csv

locate-plots: deps
	@$(MAKE) --no-print-directory gen
	@mkdir -p docs/plots
	$(BOOMTAB) locate-plots --dir docs/plots

# `boomtab locate` end to end (part of `make test`): keys, a sequence, an
# opposite pair, refusals naming the option.
.PHONY: locate-cli-check
locate-cli-check: $(BOOMTAB)
	@bash tests/cli/locate.sh $(BOOMTAB)
