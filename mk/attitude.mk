# Attitude telemetry (boomtab.att/1): the Monte-Carlo validation of
# simulate-attitude, attitude and break location together (>= 200 breaks,
# quiet and pulse files; prints the goals; minutes), and the end-to-end CLI
# check that `make test` runs (seconds): simulate, estimate, --obs-out into
# diagnose, locate --att, bad rows, validate-attitude --short.
#   make validate-attitude [ATT_BREAKS=240 ATT_QUIET=60 ATT_KICKS=60]
#   make attitude-plots    (docs/plots/attitude_*.png from a simulated break)
#   make bench-attitude    (10^6 rows through read, parse and estimate, as ratios
#                           against reading the file's bytes; the file is made once)
ATT_BREAKS ?= 240
ATT_QUIET  ?= 60
ATT_KICKS  ?= 60
.PHONY: validate-attitude attitude-plots attitude-cli-check bench-attitude
validate-attitude: gen
	@mkdir -p docs/plots
	nice $(BOOMTAB) validate-attitude --breaks $(ATT_BREAKS) --quiet $(ATT_QUIET) --kicks $(ATT_KICKS) \
	  --trials-csv docs/plots/attitude_trials.csv

attitude-plots: gen
	@mkdir -p docs/plots build/attitude
	$(BOOMTAB) simulate-attitude --fuel 0.4 --event 3000 --booms 1,0.6,1,1 --duration 14000 \
	  --tau-s 900 --sigma-arcsec 10 --kick-time 9000 --kick-deg 0.3 --gap 3600,300 \
	  --fuel-column --out build/attitude/plots.csv --truth build/attitude/plots.json
	$(BOOMTAB) attitude --att build/attitude/plots.csv --plots docs/plots

attitude-cli-check: $(BOOMTAB)
	@bash tests/cli/attitude.sh $(BOOMTAB)

# 10 Hz for 100 000 s with gyro and ISO 8601 times, one event: 10^6 rows, ~143 MB.
ATT_BENCH_FILE := $(BUILD)/attitude/bench-1e6.csv
$(ATT_BENCH_FILE): $(BOOMTAB)
	@mkdir -p $(@D)
	$(BOOMTAB) simulate-attitude --fuel 0.4 --event 30000 --booms 1,0.6,1,1 --duration 99999.95 \
	  --rate-hz 10 --gyro --iso-time --sigma-arcsec 10 --out $@
bench-attitude: $(ATT_BENCH_FILE)
	$(BOOMTAB) bench-attitude --att $(ATT_BENCH_FILE)
