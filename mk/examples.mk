# Examples that use the library as a customer would (build/libboomtab.a, -lm):
#   make examples         builds build/examples/uplink
#   make examples-check   runs tests/examples/run.sh: the uplink product on
#                         the shipped tables against `boomtab solve`, and its
#                         refusals of stale or mismatched tables
#   make bench-compare    (mk/bench.mk) library vs GSL steffen interpolation

EX_CFLAGS := -std=c99 -pedantic -Wall -Wextra -Werror -Wconversion -Wno-sign-conversion -O2 -Iinclude
UPLINK    := $(BUILD)/examples/uplink

.PHONY: examples examples-check

examples: $(UPLINK)

$(UPLINK): examples/uplink/uplink.c include/boomtab.h $(LIB_A)
	@mkdir -p $(@D)
	$(CC) $(EX_CFLAGS) $< $(LIB_A) -lm -o $@

examples-check: $(UPLINK) $(BOOMTAB)
	@bash tests/examples/run.sh $(UPLINK) $(BOOMTAB)
