#include "diagnose/validate.hpp"

#include <chrono>
#include <cstdio>

namespace boomtab::diag {

double time_one_solve(const Spacecraft& sc, const ObsSet& obs) {
  const Applied a = apply_effects(sc, {});
  const auto t0 = std::chrono::steady_clock::now();
  int n = 0;
  double sink = 0;
  while (n < 2000 || std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 0.2) {
    sink += predict_mpa(a, obs.rows[n % obs.rows.size()].state).z();
    ++n;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sink > 0 ? s / n : s / n;
}

int run_validation(const ValidateOptions&) { return 1; }

}  // namespace boomtab::diag
