// Speed of the diagnosis: a synthetic set of N rows (random states on a
// mission timeline, a body CM offset with a gap chi2 of about 3 per row)
// diagnosed against the whole vocabulary, timed against one full model
// solve in the same process, at several N to show the cost is linear in rows.
#pragma once
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"

namespace boomtab::diag {

// The timing set: `n` rows drawn from `seed`.
ObsSet timing_set(const Spacecraft& sc, int n, uint64_t seed);

struct BenchRow {
  int rows = 0;
  int threads = 1;
  double seconds = 0;
  long solves = 0;
  std::string verdict;
};

struct BenchResult {
  double solve_us = 0;  // one full model solve (Solver::Fast), same process
  std::vector<BenchRow> runs;
};

BenchResult bench_diagnose(const Spacecraft& sc, const std::vector<int>& sizes, int threads,
                           uint64_t seed);
// Per size: seconds, seconds per row, the ratio of the per-row cost to the
// smallest size's, and diagnose / solve.
std::string bench_report(const BenchResult& b);

}  // namespace boomtab::diag
