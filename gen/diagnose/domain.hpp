// Domain of validity: a fitted effect is known only where it was observed.
// The corrected model's 1-sigma uncertainty at every probe state (from the
// covariance of the final fit), and a warning for the worst probe outside
// the observed fuel range and outside the observed boom states when it
// exceeds the noise floor or is not constrained at all.
#pragma once
#include "diagnose/probes.hpp"
#include "diagnose/select.hpp"

namespace boomtab::diag {

void extrapolate(const Selection& S, const ProbeSet& P, double floor_deg, Domain& dom);

}  // namespace boomtab::diag
