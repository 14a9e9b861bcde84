#include "locate/consistency.hpp"

#include <cmath>
#include <cstdio>

namespace boomtab {

ShiftCheck check_shift(const double s[2], const double d[2], const double g[2], double s2,
                       double vf) {
  ShiftCheck c;
  c.predicted_rad = std::hypot(d[0], d[1]);
  // Direction of the prediction; with no predicted shift (a break at the
  // very tip) there is no direction to test against.
  if (!(c.predicted_rad > 0)) {
    c.along_rad = std::hypot(s[0], s[1]);
    c.sigma_along_rad = c.sigma_across_rad = std::sqrt(s2);
    return c;
  }
  const double u[2] = {d[0] / c.predicted_rad, d[1] / c.predicted_rad};
  const double n[2] = {-u[1], u[0]};
  c.along_rad = s[0] * u[0] + s[1] * u[1];
  c.across_rad = s[0] * n[0] + s[1] * n[1];
  const double gu = g[0] * u[0] + g[1] * u[1], gn = g[0] * n[0] + g[1] * n[1];
  c.sigma_along_rad = std::sqrt(s2 + vf * gu * gu);
  c.sigma_across_rad = std::sqrt(s2 + vf * gn * gn);
  c.chi2_across = std::pow(c.across_rad / c.sigma_across_rad, 2);
  c.points_away = c.along_rad < -3 * c.sigma_along_rad;
  c.consistent = c.chi2_across <= kAcrossChi2Limit && !c.points_away;
  return c;
}

std::string ShiftCheck::why(int boom) const {
  if (consistent) return "";
  char b[256];
  constexpr double kDeg = 57.29577951308232;
  if (points_away)
    std::snprintf(b, sizeof b,
                  "the observed shift points against boom %d's predicted direction (%.6f deg "
                  "along it, noise %.6f deg)",
                  boom, along_rad * kDeg, sigma_along_rad * kDeg);
  else
    std::snprintf(b, sizeof b,
                  "the observed shift lies %.6f deg across boom %d's predicted direction (noise "
                  "%.6f deg: chi2 %.3g > %g)",
                  across_rad * kDeg, boom, sigma_across_rad * kDeg, chi2_across, kAcrossChi2Limit);
  return b;
}

nlohmann::json shift_check_json(const ShiftCheck& c) {
  constexpr double kDeg = 57.29577951308232;
  return {{"consistent", c.consistent},
          {"chi2_across", c.chi2_across},
          {"chi2_limit", kAcrossChi2Limit},
          {"across_deg", c.across_rad * kDeg},
          {"along_deg", c.along_rad * kDeg},
          {"sigma_across_deg", c.sigma_across_rad * kDeg},
          {"predicted_deg", c.predicted_rad * kDeg},
          {"points_away", c.points_away}};
}

}  // namespace boomtab
