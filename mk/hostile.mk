# The hostile-input suite (part of `make test`): the tool driven as an
# adversarial user would (hostile names and paths, strict JSON, full disks,
# signals, concurrent runs, devices and oversized files, bad option values),
# one case per finding; tests/cli/hostile/run.sh, documented in the README.
.PHONY: hostile-check
hostile-check: $(BOOMTAB)
	@bash tests/cli/hostile/run.sh $(BOOMTAB)
