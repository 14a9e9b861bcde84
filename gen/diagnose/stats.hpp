// Tail probabilities for the detection tests: chi-square from Eigen's
// regularised incomplete gamma (unsupported/SpecialFunctions), normal from
// erfc.
#pragma once

namespace boomtab::diag {
double chi2_sf(double x, double dof);  // P(X > x), X ~ chi2(dof)
double normal_sf(double z);            // P(Z > z), Z ~ N(0, 1)
}  // namespace boomtab::diag
