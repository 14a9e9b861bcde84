// Is an observed MPA shift consistent with a break of a given boom?  A
// break of boom k moves the MPA along the direction its tables predict
// (d(X), almost radial from the attachment's azimuth); the component of the
// observed shift s across that direction is noise only if boom k broke.
// The check: chi2_across = (s . n)^2 / var_n (1 dof, n the unit normal of
// d, var_n the noise of the shift across: two MPA observations, the table
// fit, the fuel uncertainty), and the shift must not point against d.
// Used by `invert` (given --before/--after) and `locate` (every candidate).
#pragma once
#include <string>

#include <nlohmann/json.hpp>

namespace boomtab {

// chi2 of 1 dof at 99.73 % (3 sigma): above it the shift is not the boom's.
constexpr double kAcrossChi2Limit = 9.0;

struct ShiftCheck {
  double along_rad = 0, across_rad = 0;  // s on d's direction and across it
  double sigma_along_rad = 0, sigma_across_rad = 0;
  double predicted_rad = 0;  // |d|
  double chi2_across = 0;    // (across / sigma_across)^2
  bool points_away = false;  // along < -3 sigma_along: s points against d
  bool consistent = true;
  // "the observed shift lies 5.2e-03 deg across boom 2's predicted direction
  // (chi2 2.4e+04 > 9)" or "... points against ..."; empty if consistent.
  std::string why(int boom_1based) const;
};

// s, d, g: observed shift, predicted shift, its fuel slope (OCS tilt, rad);
// s2: noise variance per axis of the shift (2 sigma^2 + model sigma^2);
// vf: fuel variance.
ShiftCheck check_shift(const double s[2], const double d[2], const double g[2], double s2,
                       double vf);

nlohmann::json shift_check_json(const ShiftCheck& c);

}  // namespace boomtab
