# The sim-to-real diagnosis (docs/diagnosis.md).
#   make validate-diagnosis   blind validation on the default spacecraft (goals,
#                             plots in docs/plots), under nice: a few minutes
#   make validate-diagnosis-others  the same on the test spacecraft of our own making
#   make bench-diagnose       cost against rows (100, 1000, 10000), ratios
#   make diagnose-cli-check   end to end on the command line (part of make test)
DIAG_SPACECRAFT ?= tests/data/spacecraft/themis-like.json tests/data/spacecraft/cluster-like.json
.PHONY: validate-diagnosis validate-diagnosis-others bench-diagnose diagnose-cli-check
validate-diagnosis: gen
	@mkdir -p docs/plots
	nice $(BOOMTAB) validate-diagnosis --plots docs/plots

validate-diagnosis-others: gen
	@for s in $(DIAG_SPACECRAFT); do echo "== $$s"; nice $(BOOMTAB) validate-diagnosis --spacecraft $$s || exit 1; done

bench-diagnose: gen
	$(BOOMTAB) bench-diagnose --rows 100,1000,10000

diagnose-cli-check: $(BOOMTAB)
	@bash tests/cli/diagnose.sh $(BOOMTAB)
