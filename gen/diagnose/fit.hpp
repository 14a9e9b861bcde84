// Least-squares fits of effects on top of the nominal model (Ceres): the only
// translation unit of the diagnosis that includes Ceres.
#pragma once
#include <string>
#include <vector>

#include "diagnose/effects.hpp"

namespace boomtab::diag {

struct FitData {
  const Spacecraft* sc = nullptr;
  std::vector<ObsState> states;
  std::vector<Vector3d> obs;
  std::vector<double> sigma_rad;
};

struct FitResult {
  bool ok = false;
  std::vector<double> u;                   // free parameters, in units of the effect scales
  std::vector<Effect> effects;             // physical, full parameter lists
  std::vector<std::vector<double>> sigma;  // 1 sigma of each full parameter (covariance)
  Eigen::MatrixXd corr;                    // correlation of the free parameters
  double chi2 = 0;                         // over the training rows
  int iterations = 0;
};

// Number of free parameters of a model made of `effects`.
int model_dim(const Spacecraft& sc, const std::vector<std::string>& effects);

// Effects with physical parameters from free ones.
std::vector<Effect> model_effects(const Spacecraft& sc, const std::vector<std::string>& effects,
                                  const std::vector<double>& u);

// Residuals (rad, 2 per row) of every row of `d` for the model at `u`;
// false if the model cannot be solved there.
bool model_residuals(const FitData& d, const std::vector<std::string>& effects,
                     const std::vector<double>& u, std::vector<Vector2d>& out);

// Fit on `rows` (indices into d), starting from `u0` (empty: zero). With
// `covariance`, fills sigma and corr from ceres::Covariance.
// `loose`: cross-validation refits stop at 1e-9 relative cost change
// instead of 1e-12 (the held-out score does not need more).
FitResult fit_model(const FitData& d, const std::vector<std::string>& effects,
                    const std::vector<int>& rows, const std::vector<double>& u0, bool covariance,
                    bool loose = false);

}  // namespace boomtab::diag
