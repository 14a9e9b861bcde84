# Blind validation of `boomtab diagnose` on synthetic data sets (seed stream
# kept apart from development); prints the confusion matrix, detection vs
# gap chi2, the goal scores and the diagnose/solve timing ratio.
.PHONY: validate-diagnosis
validate-diagnosis: gen
	@mkdir -p docs/plots
	$(BOOMTAB) validate-diagnosis --plots docs/plots
