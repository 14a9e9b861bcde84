// Which effects explain the gap: every effect alone on the nominal model,
// then the best subset of the vocabulary (up to `max_members` effects) by
// BIC among the subsets whose every member beats noise and does not make
// held-out rows worse, searched on the linear engine and relinearised at the
// chosen model until the choice is stable.
#pragma once
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "diagnose/linear.hpp"

namespace boomtab::diag {

// Two effects are told apart only with at least "strong" BIC evidence
// (Kass & Raftery: a BIC difference of 6), and a held-out chi2 difference
// of the same size.
constexpr double kConfuseBic = 6.0;
constexpr double kConfuseHeldout = 6.0;
// Parameters this correlated with another member's are not separable.
constexpr double kConfuseCorr = 0.95;
// "Makes held-out rows worse": held-out chi2 up by more than this (a
// likelihood ratio of e, below anything a real effect would show).
constexpr double kHeldoutWorse = 2.0;

struct SelectOptions {
  int max_members = 3;  // the verdict and at most max_members - 1 added effects
  double alpha = 0.01;  // family-wise false-detection rate over the vocabulary
};

// A model whose linear solution was checked by one exact evaluation, and
// refitted with Ceres where it was off.
struct Refined {
  Point point;
  double chi2 = 0;
  bool ok = false, refit = false;
};
Refined refine(const FitData& d, const LinFit& f);

// Held-out residuals (rad) of the fold fits of `f`, linear prediction.
std::vector<Vector2d> heldout_residuals(const Linearization& L, const LinFit& f);

struct Selection {
  Linearization nominal;             // at the nominal model
  std::vector<EffectScore> effects;  // each alone, best BIC first ("none" included)
  Linearization at;                  // at the final model
  LinFit fit;                        // the final model on `at`
  Point point;                       // its parameters
  std::vector<Member> members;       // most important first
  std::vector<std::vector<std::string>> confused_models;  // swaps of member 1 that fit as well
  std::vector<unsigned> confused_masks;                   // the same, as masks on `at`
};

Selection select_model(const FitData& d, const std::vector<std::vector<int>>& folds,
                       const std::vector<std::string>& vocab, const SelectOptions& opt);

// 1 sigma of each physical parameter of `effects` from a covariance of the
// free parameters (model order); infinite along directions the rows leave free.
std::vector<std::vector<double>> physical_sigma(const Spacecraft& sc,
                                                const std::vector<std::string>& effects,
                                                const Eigen::MatrixXd& cov,
                                                const Eigen::MatrixXd& null);

}  // namespace boomtab::diag
