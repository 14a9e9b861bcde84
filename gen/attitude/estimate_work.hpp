// The estimator's working state, shared by its two halves: estimate.cpp
// (segmentation and fits) and estimate_summary.cpp (what is reported).
#pragma once
#include <utility>
#include <vector>

#include "attitude/estimate.hpp"
#include "attitude/linear_fit.hpp"
#include "attitude/nutation.hpp"
#include "attitude/segmentation.hpp"

namespace boomtab::att {

struct Work {
  Work(const AttData& data, const EstimateOptions& o, Prepared prep)
      : d(data), opt(o), p(std::move(prep)) {}
  const AttData& d;
  const EstimateOptions& opt;
  Prepared p;
  std::vector<Window> ws;
  Eigen::Vector2d sigma = Eigen::Vector2d::Constant(NAN);  // per axis, rad
  bool initial_nut = false;
  double initial_tau = 0, initial_lambda = 0, initial_kappa = 0;
  std::vector<Onset> onsets;       // every disturbance, in time order
  std::vector<double> merge_chi2;  // per onset: MPA-shift chi2 when it was merged (NaN: an event)
  ModelSpec spec;                  // terms: [initial nutation,] one per onset
  std::vector<NutationFit> nfit;
  LinearFit fit;
  NoiseModel nm;
  Estimate out;

  int term_of_onset(size_t k) const { return static_cast<int>(k) + (initial_nut ? 1 : 0); }
};

// Fills w.out from the final fit.
void summarize(Work& w);

}  // namespace boomtab::att
