// validate-diagnosis: synthetic data sets with withheld effects, diagnosed
// blind through the same path as `boomtab diagnose` (obs text -> reader ->
// diagnose), scored against the goals of the diagnosis issue.
#pragma once
#include <cstdint>
#include <string>

#include "diagnose/obs.hpp"

namespace boomtab::diag {

struct ValidateOptions {
  // The validation stream: never used while developing (development runs
  // pass other seeds explicitly).
  uint64_t seed = 0x76a11da7e5eedULL;
  bool quick = false;
  int threads = 0;
  std::string plots_dir, json_out;
  std::string dump_dir;
  std::string sets_dir;  // instead of generating: score every NAME.csv with a NAME.truth.json here
  int only = -1;         // run just this set (index in the job list), for debugging  // write every
                         // generated set (obs CSV + truth JSON) here
};

// Prints the report; returns 0 when every goal is met, 1 otherwise.
int run_validation(const ValidateOptions& opt);

// Seconds per full model solve (Solver::Fast) over the states of `obs`.
double time_one_solve(const Spacecraft& sc, const ObsSet& obs);

}  // namespace boomtab::diag
