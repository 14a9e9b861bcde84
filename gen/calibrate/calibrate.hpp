// Calibration of the MMS-like central body against everything the paper
// publishes (constraints.hpp): Table 1 as least-squares residuals, every
// inequality (severed-boom tilt and CM at any fuel, intact coning, body CM
// offset, Eq. 16 factor, plain iteration count) as a one-sided penalty
// residual that is about zero inside its target and grows linearly outside,
// and priors that keep the body physical where the paper says nothing.
// One Ceres problem, solved single-threaded: the same result every run.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "calibrate/constraints.hpp"

namespace boomtab {

// The free parameters and their priors.  Ceres works on the normalised
// parameters u, one per prior: value = centre + width * u, and the prior's
// residual is u itself.  The transverse inertia is parametrised by its mean
// (Jxx + Jyy) / 2 and its deviator ((Jxx - Jyy) / 2, Jxy) with equal widths,
// so the prior prefers no transverse direction of the body: the fit cannot
// lean on the -30 deg placement of the attachments in the OCS frame.
struct BodyPrior {
  const char* name;
  double centre, width;
  double lo = -HUGE_VAL, hi = HUGE_VAL;  // physical bounds, if any
};
const std::vector<BodyPrior>& calibration_priors();
constexpr int kBodyParamCount = 12;

// Normalised parameters of a spacecraft's body, and back.
std::vector<double> body_params(const Spacecraft& sc);
void apply_body_params(const double* u, Spacecraft& sc);

// Which published inequalities the fit holds (all by default; leaving some
// out shows what each costs Table 1), their penalty scales (one unit of
// residual) and the margins kept inside the published limits.
struct CalibrationSettings {
  bool hold_severed = true;  // tilt < 2 deg and CM within a few cm, every boom, every fuel
  bool hold_body = true;     // body CM 4-8 mm, intact coning, Eq. 16
  bool hold_plain = true;    // plain iteration > 100 steps
  std::vector<double> fuels = fuel_grid(10);  // "any fuel" in the fit
  double tilt_margin_deg = 0.005, tilt_scale_deg = kTable1ResolutionDeg;
  double cm_scale_m = 0.0005;
  double body_cm_margin_m = 0.0001, body_cm_scale_m = 0.0001;
  double eq16_scale = 0.0005;
  double plain_margin = 0.5, plain_scale = 0.1;  // predicted iterations
  bool progress = false;                         // Ceres' per-iteration lines on stdout
};

struct CalibrationResult {
  Spacecraft sc;
  ConstraintReport constraints;         // of the fitted body, on the fine fuel grid
  std::vector<double> prior_residuals;  // per calibration_priors() entry, in sigmas
  CalibrationSettings settings;
  int ceres_iterations = 0;
  bool ceres_converged = false;
  std::string ceres_summary;
  double seconds = 0;
};

// Fits from a fixed start (mms_like_skeleton()), so the result does not
// depend on the shipped file.
CalibrationResult calibrate_default_body(const CalibrationSettings& cs = {});
// The same fit started from the body of `start` (its booms are kept).
CalibrationResult calibrate_body(const Spacecraft& start, const CalibrationSettings& cs = {});

// Predicted plain outer iterations for a state, smooth in the body (the
// count itself is an integer a fit cannot use): the paper's plain
// iteration on the outer map linearised at the solution, from the spin axis
// Z to a 1-mas step; the solver's count is the next integer above it.
double predicted_plain_iterations(const Spacecraft& sc, const State& st);

std::string calibration_report_text(const CalibrationResult& r);

}  // namespace boomtab
