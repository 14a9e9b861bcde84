// validate-diagnosis: synthetic data sets with withheld effects (inside and
// outside the vocabulary), diagnosed blind through the same path as
// `boomtab diagnose` (obs text -> reader -> diagnose), scored against the
// goals of the diagnosis issues. The run returns a typed result; the text
// and JSON writers sit beside it (validate_report.cpp).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "diagnose/validate_sets.hpp"

namespace boomtab::diag {

struct ValidateOptions {
  // The validation stream: never used while developing (development runs
  // pass other seeds explicitly).
  uint64_t seed = 0x76a11da7e5eedULL;
  bool quick = false;
  int threads = 1;
  std::string spacecraft_path;  // empty: the default spacecraft
  std::string plots_dir, json_out;
  std::string dump_dir;  // write every generated set (obs CSV + truth JSON) here
  std::string sets_dir;  // instead of generating: score every NAME.csv with a NAME.truth.json here
  int only = -1;         // run just this set (index in the job list), for debugging
  bool check_next = true;  // add the recommended rows to confused sets and diagnose again
  std::string tool_version;
};

struct SetResult {
  int index = 0;
  std::string kind;  // single, none, two, oov
  std::string file;  // a set made elsewhere (--sets)
  SetSpec spec;      // a generated set: what make_set made it from
  Truth truth;
  int n = 0;
  bool narrow = false, broken_heavy = false;
  double gap = 0;
  std::vector<double> gap_each;
  bool ok = false;  // made and diagnosed
  std::string error;
  Diagnosis d;
  double remaining_gap = 0;  // noise-free chi2 of the final model against the truth
  // out of vocabulary: noise-free chi2 of the truth against the closest
  // model of the vocabulary (the diagnosis run on noise-free rows), the part
  // of the gap no vocabulary effect can take
  double beyond_vocab = -1;
  // the recommended rows added to a confused set
  bool next_tried = false, next_ok = false, next_separated = false, next_exact = false;
  int next_rows = 0;
  std::string next_verdict, next_error;
};

struct GoalScore {
  std::string what;
  int a = 0, b = 0;
  double need = 0;
  bool at_most = false;  // the goal is an upper bound
  bool met() const;
};

struct ValidationResult {
  std::string spacecraft;
  uint64_t spacecraft_hash = 0;
  uint64_t seed = 0;
  bool quick = false;
  std::string sets_dir;
  int threads = 1;
  std::vector<SetResult> sets;
  std::vector<GoalScore> goals;
  double wall_s = 0;
  double diag60_s[2] = {0, 0};  // 60 rows, whole vocabulary, 1 and 2 threads
  double solve_us = 0;
  std::vector<std::string> plots;
  bool all_met() const;
};

ValidationResult run_validation(const ValidateOptions& opt);

// The goals, computed from the per-set results (every failed set counts as
// a failure in every goal whose population it belongs to).
std::vector<GoalScore> score_goals(const ValidationResult& r);

std::string validation_report(const Spacecraft& sc, const ValidationResult& r);
nlohmann::json validation_json(const Spacecraft& sc, const ValidationResult& r);

// Found: the truth is the verdict or among what it is confused with.
bool found_effect(const SetResult& r, const std::string& effect);
bool found_single(const SetResult& r);
bool exact_single(const SetResult& r);
bool flagged(const SetResult& r);       // not explained
int params_within(const SetResult& r);  // 1 yes, 0 no, -1 nothing to check
// The held-out test recomputed from the per-row output: inconsistent with noise.
bool heldout_inconsistent(const SetResult& r);
bool time_dependent_truth(const SetResult& r);

// Seconds per full model solve (Solver::Fast) over the states of `obs`.
double time_one_solve(const Spacecraft& sc, const ObsSet& obs);

}  // namespace boomtab::diag
