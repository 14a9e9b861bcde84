// One nutation's nonlinear parameters: the decay time tau from how the
// windows' excess scatter falls off, the frequency lambda from a
// periodogram of the residuals (both senses of rotation: an elliptic
// nutation is two counter-rotating circles), then all of
// (lambda, tau, kappa) with the local linear parameters by Ceres
// (Levenberg-Marquardt, automatic derivatives) on the nutation's block,
// subsampled to a bounded number of samples.
#pragma once
#include <vector>

#include "attitude/linear_fit.hpp"
#include "attitude/windows.hpp"

namespace boomtab::att {

// tau from windows [w0, w1) (log excess chi2 falls at 2 / tau), clamped to
// [lo, hi]; `fallback` when fewer than three windows are nutating.
double tau_from_windows(const std::vector<Window>& ws, size_t w0, size_t w1, double onset,
                        double lo, double hi, double fallback);

struct NutationFit {
  double lambda = 0, tau = 0, kappa = 0;
  double sigma_lambda = NAN, sigma_tau = NAN;
  double chi2_gain = 0;  // chi2 without the nutation minus with it
  int used = 0;          // samples in the fit
  // Aliases compared (the fitted frequency and every |+-lambda + k 2 pi / dt|
  // below the search limit), the chi2 of the next best minus the chosen
  // one's (NAN with one candidate; small: the samples cannot tell them
  // apart), and whether the spacecraft model's prediction chose it.
  int aliases = 1;
  double alias_dchi2 = NAN;
  bool alias_by_model = false;
  bool ok = false;
};

// Fits the nutation term `start` (its onset, tau and lambda guesses; lambda
// <= 0: from the periodogram, searched up to lambda_max) on samples
// [i0, i1) of block `b`; `offset` (optional, per sample of the file) is
// subtracted from y first (other nutations of the current model).
NutationFit fit_nutation(const Prepared& p, const Block& b, size_t i0, size_t i1,
                         const NutationTerm& start, double lambda_max, const Eigen::Vector2d& sigma,
                         const std::vector<Eigen::Vector2d>* offset, size_t max_samples);

}  // namespace boomtab::att
