#include "diagnose/stats.hpp"

#include <unsupported/Eigen/SpecialFunctions>

#include <cmath>

namespace boomtab::diag {

// Q(a, x) = Gamma(a, x) / Gamma(a), Eigen's regularised upper incomplete
// gamma (series / continued fraction, double precision).
double chi2_sf(double x, double dof) {
  if (!(x > 0)) return 1.0;
  return Eigen::numext::igammac(0.5 * dof, 0.5 * x);
}
double normal_sf(double z) {
  return 0.5 * std::erfc(z / std::sqrt(2.0));
}

}  // namespace boomtab::diag
