// Nonlinear least-squares fit of a model of effects to every observation
// row (Ceres): the only translation unit of the diagnosis that includes
// Ceres. The linear engine (linear.hpp) proposes the model and its starting
// point; this fit is used where its one Gauss-Newton step is not accurate.
#pragma once
#include <string>
#include <vector>

#include "diagnose/residuals.hpp"

namespace boomtab::diag {

struct FitResult {
  bool ok = false;
  std::vector<double> u;  // free parameters, in units of the effect scales
  double chi2 = 0;        // over all rows
  int iterations = 0;
};

// Levenberg-Marquardt (DENSE_QR) from `u0`, residuals in sigma units,
// central numeric derivatives with a step of 1e-3 effect scales; mass
// scales and tank fractions bounded above -0.9.
FitResult fit_model(const FitData& d, const std::vector<std::string>& effects,
                    const std::vector<double>& u0);

}  // namespace boomtab::diag
