// Where a disturbance began: a change-point fit on a short stretch of
// samples around it.  Before the split the body spins steadily (an MPA mu1,
// a correction of H1); after it, a new MPA mu2, a new H2 and, when the
// nutation is visible, a nutation at its frequency and decay (free
// amplitude and phase).  All three models are linear, so the residual sum
// for every split comes from prefix and suffix sums of the normal
// equations, and the best split is exact over the samples of the stretch.
#pragma once
#include "attitude/linear_fit.hpp"

namespace boomtab::att {

struct ChangePoint {
  size_t k = 0;           // first sample after the onset
  double t = 0;           // onset estimate: midway between samples k - 1 and k
  double sigma_t = 0;     // half-width of the Delta chi2 <= 1 set (at least spacing / sqrt 12)
  double lo = 0, hi = 0;  // that set, s
  double gain = 0;        // chi2 of one model over the stretch minus chi2 at the best split
  bool ok = false;
};

// Splits k in [k_lo, k_hi] of stretch [i_a, i_b); `nut` (lambda, tau) or
// nullptr for a step without a visible nutation.
// H1, m1 / H2, m2: steady-rotation fits before and after (the inertial axis
// and the body axis, which centres each side's tangent frame).
ChangePoint locate_onset(const Prepared& p, size_t i_a, size_t i_b, size_t k_lo, size_t k_hi,
                         const Eigen::Vector3d& H1, const Eigen::Vector3d& m1,
                         const Eigen::Vector3d& H2, const Eigen::Vector3d& m2,
                         const NutationTerm* nut, const Eigen::Vector2d& sigma);

}  // namespace boomtab::att
