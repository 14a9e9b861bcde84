// Explained or not: are the final model's held-out residuals consistent with
// noise? Five families of tests at a family-wise level alpha together
// (Bonferroni over the families: alpha / 3 for all held-out rows together,
// alpha / 6 for each regime (Bonferroni over the regimes), alpha / 8 for
// time (trend, step, change in size, the parameters before and after an
// epoch), alpha / 8 for the stability of the fitted parameters along fuel
// and along the break location (Chow tests on the linear model) and
// alpha / 4 for the residuals' structure along the regime axes
// (structure.hpp, corrected for its many tests by simulation). Each held-out
// residual is weighted by its predictive covariance, noise plus the fold
// fit's parameter uncertainty (exact for a linear Gaussian model: pure noise
// gives chi2 with the rows' dof), and a direction a fold leaves
// unconstrained is not tested on its held-out rows.
#pragma once
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "diagnose/linear.hpp"

namespace boomtab::diag {

struct AdequacyInput {
  const FitData* d = nullptr;
  const Linearization* L = nullptr;  // at the final model
  const LinFit* fit = nullptr;       // the final model on L
  std::vector<Vector2d> heldout;     // exact held-out residuals (rad)
  std::vector<std::string> ids;
  std::vector<double> t;
  std::vector<bool> has_time;
  std::vector<double> spin;  // rpm, where has_spin
  std::vector<bool> has_spin;
  bool iso = false;
  double nominal_chi2 = 0;
  double alpha = 0.05;  // DiagnoseOptions::adequacy_alpha
};

// Fills the test statistics and per-row terms (row_chi2, row_dof).
Adequacy assess(const AdequacyInput& in, std::vector<double>& row_chi2, std::vector<int>& row_dof);

// Upper 95 % limit on the non-centrality of a chi2 statistic `x` with `dof`:
// how large a gap could hide in rows that gave x (normal approximation).
double hidden_gap_95(double x, double dof);

}  // namespace boomtab::diag
