// Monte-Carlo check of the two-boom estimate (two_boom.hpp) with the full
// model as truth: for adjacent and for opposite boom pairs, from one
// observation and from a sequence of two, how often (X_i, X_j) is
// identifiable, how often the 99.73 % likelihood-ratio set holds the truth,
// how far the ML point and the sampled consistent curve are from it.
#pragma once
#include <string>
#include <vector>

#include "locate/two_boom.hpp"

namespace boomtab {

struct PairValidationOptions {
  int trials = 400;  // spread evenly over the four classes
  int search_trials =
      80;  // the same draws, every pair and mode searched (slow: 24 or 48 hypotheses)
  int threads = 2;
  double fuel = 0.3, fuel_sigma = 0.01, sigma_rad = 1.7453292519943295e-5, model_sigma_rad = 0;
  unsigned seed = 20240612;
};

struct PairClassStats {
  std::string name;
  int n = 0, identifiable = 0, covered = 0, covered_identifiable = 0, failed = 0;
  int flat_unidentified = 0;           // not identifiable with a break where dPhi/dX is flat
                                       // (X < 12 m or on the thin wire)
  double median_error_m = 0;           // identifiable: max |X_ml - X_true| over the two booms
  double median_sigma_m = 0;           // identifiable: max Fisher 1-sigma
  double median_curve_distance_m = 0;  // not identifiable: truth to the nearest curve sample
  double median_seconds = 0;
};

// Classes: adjacent/opposite x one observation/sequence.  The pair and
// modes are given to the estimator (the search over pairs is not scored).
std::vector<PairClassStats> validate_pairs(const Spacecraft& sc, const PairValidationOptions& opt);

void print_pair_validation(const std::vector<PairClassStats>& s, const PairValidationOptions& opt);

// Which pair: the most probable pair (modes summed) against the truth.
struct PairSearchStats {
  std::string name;
  int n = 0, right = 0;
  double median_p_true = 0;  // probability of the true pair
};
std::vector<PairSearchStats> validate_pair_search(const Spacecraft& sc,
                                                  const PairValidationOptions& opt);
void print_pair_search(const std::vector<PairSearchStats>& s, const PairValidationOptions& opt);

}  // namespace boomtab
