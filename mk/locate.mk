# Monte-Carlo validation of `boomtab locate` (bt_locate) with the full model
# as truth: boom identification, 99.73 % set coverage per region, widths vs
# the Cramer-Rao bound, mode identification, false break calls.
#   make validate-locate [LOCATE_TRIALS=15000 LOCATE_NOISE_TRIALS=2000]
LOCATE_TRIALS       ?= 15000
LOCATE_NOISE_TRIALS ?= 2000
.PHONY: validate-locate
validate-locate: gen
	$(BOOMTAB) validate-locate --trials $(LOCATE_TRIALS) --noise-trials $(LOCATE_NOISE_TRIALS)
