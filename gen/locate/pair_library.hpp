// The library's two-boom estimate for one observation (bt_locate_pair for
// every hypothesis, bt_pair_posterior), as the generator's PairResult, for
// `locate`, `validate-locate` and `locate-plots`; and whether a table set
// can run it (every table holds a pair section for every pair and modes).
#pragma once
#include <vector>

#include "boomtab.h"
#include "locate/table_set.hpp"
#include "locate/two_boom.hpp"

namespace boomtab {

// Every table holds a pair section (compact or full) for every pair of
// booms in both modes each.
bool tables_carry_pairs(const Loaded& L);

// The library's candidate as the generator's result (the writers are shared).
PairResult from_library(const bt_pair_candidate& c);

// The library's locate options from the two-boom options (noise, model
// sigma, fuel) and the prior of no break.
bt_locate_options pair_locate_options(const TwoBoomOptions& o, double prior_no_break = 0.5);

struct LibraryPairs {
  std::vector<PairResult> pairs;      // by probability, descending
  double two_boom_probability = NAN;  // against `single` (when given)
};

// bt_locate_pair for each hypothesis of one observation, then
// bt_pair_posterior (against `single`, if not null, with the priors).
// Throws InputError naming the library status.
LibraryPairs library_pairs(const Loaded& L, const Vector3d& before, const Vector3d& after,
                           const bt_locate_options& o, const std::vector<PairHypothesis>& hyps,
                           const bt_locate_result* single = nullptr, double prior_two_boom = 0.05);

}  // namespace boomtab
