// What to observe next: for a verdict confused with other effects, a plan
// of probe states (fuel band, boom state) and further rows at each that
// separates the final model from every alternative with an expected |dBIC|
// of kPlanBic, on the linear model at the final fit, between every two
// models of the group (either one the truth).
//
// With m_j further rows at states s_j, where the two models' predictions
// differ by d (sigma units, stacked) and the other model may refit its
// parameters (information H from the rows so far, Jacobian J at the
// states), the expected chi2 it loses is d^T (diag(I/m_j) + J H^-1 J^T)^-1 d
// (Woodbury); a direction H leaves free absorbs its part of d. The smaller
// of the two directions (either model being the truth) is the expected
// separation. The rows of a step are spread over its fuel band's Gauss nodes
// (probes.hpp), as the rows observed in that band will be.
//
// The design: each such expected loss is concave in the rows per probe (a
// minimum over the refitting parameters of functions linear in the rows),
// so the smallest over every pair and direction is too. The rows are
// allocated across the probes to maximise that smallest separation
// (Frank-Wolfe on its soft-min), at most kMaxPlanSteps states; a plan may
// mix states where one shows the difference and another pins the
// parameters that would absorb it, which no single state does. The total is
// then the fewest rows that reach kPlanBic, or the whole budget when none
// does (the plan then says what it achieves).
#pragma once
#include "diagnose/probes.hpp"
#include "diagnose/select.hpp"

namespace boomtab::diag {

// The plan aims at an expected |dBIC| of 30 between every two models. The
// design brings every pair of the group near the target at once (up to six
// pairs of a group of four), so each must clear the confusion threshold 6
// with more to spare than one pair alone would need (20 gives about 90 %
// for one pair, lambda - 1.28 x 2 sqrt(lambda) >= 6; 30 gives about 98.6 %,
// (30 - 6) / (2 sqrt(30)) = 2.2 sigma, so about 92 % for six together).
// Development seeds 101 and 202: 20 -> 30 separated 1-2 more sets of each
// 52-61 at about 45 more rows on average.
constexpr double kPlanBic = 30.0;
constexpr int kMaxFurtherRows = 500;
constexpr int kMaxPlanSteps = 6;

// One direction of a pair for the design: the refitting model's prior
// precision (the rows so far) and, per candidate probe, the two models'
// difference D and the refitting model's Jacobian J there (sigma units;
// the probe's band nodes stacked, each scaled by the square root of its weight).
struct DesignDir {
  Eigen::MatrixXd prior;
  std::vector<Eigen::VectorXd> D;
  std::vector<Eigen::MatrixXd> J;
};

// Expected chi2 the refitting model loses with m[i] further rows at probe i:
// min over theta of sum_i m_i |D_i - J_i theta|^2 + theta^T prior theta.
double design_loss(const DesignDir& q, const std::vector<double>& m);

// Rows per probe (at most max_steps probes non-zero) maximising the smallest
// design_loss over `dirs`: the fewest in total that bring every direction to
// `target`, else `budget` rows that do the most for the least separated.
std::vector<int> design_rows(const std::vector<DesignDir>& dirs, double target, int budget,
                             int max_steps);

NextObservation next_observation(const Selection& S, const ProbeSet& P);

}  // namespace boomtab::diag
