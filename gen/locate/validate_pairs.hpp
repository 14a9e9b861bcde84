// Monte-Carlo check of the two-boom estimate (two_boom.hpp) with the full
// model as truth, for any spacecraft: for adjacent and for opposite boom
// pairs, from one observation and from a sequence of two, how often
// (X_i, X_j) is identifiable, how often the 99.73 % likelihood-ratio set
// holds the truth, how far the ML point and the sampled consistent curve
// are from it.  A trial that throws is a failure (counted, reported); a
// class the spacecraft does not have (no opposite boom, say) is "n/a".
// On tables with pair sections the estimate is the library's: one
// observation through bt_locate_pair (and bt_pair_posterior for the search),
// a sequence through the generator's search on the library's tilts; the
// full model stays the truth, and on the first `reference_trials` draws it
// also estimates, as the reference the library is compared with (the same
// identifiability call, the same ML point within the full model's sigma,
// the pair probabilities).
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/progress.hpp"
#include "locate/two_boom.hpp"

namespace boomtab {

struct PairValidationOptions {
  int trials = 400;        // spread evenly over the four classes
  int search_trials = 80;  // the same draws, every pair and mode searched (slow)
  int threads = 2;
  double fuel = 0.3, fuel_sigma = 0.01;
  double sigma_rad = 1.7453292519943295e-5;  // MPA 1-sigma per transverse axis
  double model_sigma_rad = 0;
  unsigned seed = 20240612;
  int reference_trials = 40;        // library path: these draws on the full model too
  int reference_search_trials = 8;  // the same for the search over every pair
};

struct PairClassStats {
  std::string name;
  bool possible = true;  // the spacecraft has such pairs
  int n = 0, failed = 0, identifiable = 0, covered = 0, covered_identifiable = 0;
  int flat_unidentified = 0;           // not identifiable with a break where one boom alone is not
                                       // located within the identifiability reach (flat dPHI/dX)
  double median_error_m = 0;           // identifiable: max |X_ml - X_true| over the two booms
  double median_sigma_m = 0;           // identifiable: max Fisher 1-sigma
  double median_curve_distance_m = 0;  // not identifiable: truth to the nearest curve sample
  double median_seconds = 0;
  std::string source;  // "library", "library tilts" or "full model"
  // Against the full model (library path, the first reference_trials draws):
  int ref_n = 0, ref_failed = 0, ref_same_call = 0;
  int ref_both_identifiable = 0, ref_same_point = 0;  // |dX| <= the full model's sigma, each boom
  double ref_max_dx_sigma = 0;                        // max |dX| / sigma over those
};

// Classes: adjacent/opposite x one observation/sequence.  The pair and
// modes are given to the estimator (the search over pairs is scored below).
// `tables` (may be null): estimate on them when they carry pair sections.
std::vector<PairClassStats> validate_pairs(const Spacecraft& sc, const PairValidationOptions& opt,
                                           const Loaded* tables = nullptr,
                                           io::Progress* progress = nullptr);

std::string pair_validation_text(const std::vector<PairClassStats>& s,
                                 const PairValidationOptions& opt);
nlohmann::json pair_validation_json(const std::vector<PairClassStats>& s);

// Which pair: the most probable pair (modes summed) against the truth.
struct PairSearchStats {
  std::string name;
  bool possible = true;
  int n = 0, failed = 0, right = 0;
  double median_p_true = 0;  // probability of the true pair
  std::string source;
  // Against the full model (library path, the first reference_search_trials):
  int ref_n = 0, ref_failed = 0, ref_same_best = 0;
  double ref_max_dp = 0;  // max |P_library - P_full| over every hypothesis
};
std::vector<PairSearchStats> validate_pair_search(const Spacecraft& sc,
                                                  const PairValidationOptions& opt,
                                                  const Loaded* tables = nullptr,
                                                  io::Progress* progress = nullptr);
std::string pair_search_text(const std::vector<PairSearchStats>& s,
                             const PairValidationOptions& opt, int n_booms);
nlohmann::json pair_search_json(const std::vector<PairSearchStats>& s);

}  // namespace boomtab
