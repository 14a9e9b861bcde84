// Calibration of the MMS-like central body against the paper's Table 1.
//
// The paper publishes the booms and their attachments but not the central
// body. We fit the body's free parameters (dry CM and dry inertia tensor)
// with Ceres so that the model reproduces Table 1 (boom 1 severed, fill
// fraction 0.3), with priors that keep the body physically plausible.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "calibrate/paper.hpp"
#include "model/spacecraft.hpp"

namespace boomtab {

// Priors (documented in the README): centre and 1-sigma width of each
// calibrated quantity. Residuals are (value - centre) / width.
struct BodyPrior {
  const char* name;
  double centre, width;
};
const std::vector<BodyPrior>& calibration_priors();

struct CalibrationResult {
  Spacecraft sc;
  std::vector<std::array<double, 2>> model_phi_deg;  // per Table-1 row
  double max_abs_residual_deg = 0;
  double rms_residual_deg = 0;
  int ceres_iterations = 0;
  std::string ceres_summary;
};

CalibrationResult calibrate_default_body();

// Model phi1/phi2 for the Table-1 rows of a spacecraft.
std::vector<std::array<double, 2>> table1_model(const Spacecraft& sc);

}  // namespace boomtab
