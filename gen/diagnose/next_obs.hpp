// What to observe next: for a verdict confused with other effects, a plan
// of probe states (fuel band, boom state) and further rows at each that
// separates the final model from every alternative with an expected |dBIC|
// of kPlanBic, on the linear model at the final fit. Greedy: the
// alternative least separated so far gets the state needing the fewest
// rows, until all are separated or 500 rows are planned.
//
// With m_j further rows at states s_j, where the two models' predictions
// differ by d (sigma units, stacked) and the other model may refit its
// parameters (information H from the rows so far, Jacobian J at the
// states), the expected chi2 it loses is d^T (diag(I/m_j) + J H^-1 J^T)^-1 d
// (Woodbury); a direction H leaves free absorbs its part of d. The smaller
// of the two directions (either model being the truth) is the expected
// separation. The rows of a step are spread over its fuel band's Gauss nodes
// (probes.hpp), as the rows observed in that band will be.
#pragma once
#include "diagnose/probes.hpp"
#include "diagnose/select.hpp"

namespace boomtab::diag {

// The plan aims at an expected |dBIC| of 20: then the realised difference
// exceeds 6 (the confusion threshold) in about 90 % of repeats
// (lambda - 1.28 x 2 sqrt(lambda) >= 6 needs lambda >= 16.4).
constexpr double kPlanBic = 20.0;
constexpr int kMaxFurtherRows = 500;

NextObservation next_observation(const Selection& S, const ProbeSet& P);

}  // namespace boomtab::diag
