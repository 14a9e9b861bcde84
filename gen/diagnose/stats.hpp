// Tail probabilities for the detection tests (regularised incomplete gamma).
// Written here because GSL is not on the tool's link line and Eigen/Ceres
// have no distribution functions.
#pragma once

namespace boomtab::diag {
double chi2_sf(double x, double dof);  // P(X > x), X ~ chi2(dof)
double normal_sf(double z);            // P(Z > z), Z ~ N(0, 1)
}  // namespace boomtab::diag
