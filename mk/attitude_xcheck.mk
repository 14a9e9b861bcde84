# The attitude estimator on telemetry from an independent simulator
# (tests/gen/xsim.hpp: a spherical viscous damper integrated with GSL rkck,
# its own boomtab.att/1 writer; issue 13's "files made elsewhere, with a
# different integrator").  Breaks over every boom and part of the boom,
# fuel 0.1-0.9, noise 5-30", 0.1-5 Hz, with and without gyro, gaps, ISO
# times, sign flips; quiet and pulse files.  Prints the goal lines of
# validate-attitude that apply, then every file with a miss (its
# parameters).  Separate from `make test` (minutes; its short version is
# the cmocka suite test_attitude_xsim).
#   make attitude-xcheck [XCHECK_SEED=20261225 XCHECK_BREAKS=40 XCHECK_QUIET=20 XCHECK_KICKS=20]
XCHECK_SEED   ?= 20261225
XCHECK_BREAKS ?= 40
XCHECK_QUIET  ?= 20
XCHECK_KICKS  ?= 20
.PHONY: attitude-xcheck
attitude-xcheck: $(BUILD)/tests/gen/test_attitude_xsim
	nice $< --xcheck --seed $(XCHECK_SEED) --breaks $(XCHECK_BREAKS) --quiet $(XCHECK_QUIET) \
	  --kicks $(XCHECK_KICKS)
