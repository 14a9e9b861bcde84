#include "diagnose/bench.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "diagnose/diagnose.hpp"
#include "diagnose/synth.hpp"
#include "diagnose/validate.hpp"
#include "diagnose/validate_sets.hpp"
#include "io/progress.hpp"

namespace boomtab::diag {

ObsSet timing_set(const Spacecraft& sc, int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<ObsRow> rows = random_rows(sc, n, StateDraw{}, rng);
  for (int i = 0; i < n; ++i) {
    rows[i].t = 1000.0 * i / std::max(1, n - 1);
    char b[32];
    std::snprintf(b, sizeof b, "%.3f", rows[i].t);
    rows[i].time = b;
    rows[i].has_spin = true;
    rows[i].spin_rate_rpm = 2.5 + U(rng);
  }
  // A body CM offset of about 3 chi2 per row (200 on 60 rows).
  const std::vector<double> s = effect_param_scales("body_cm_offset", sc);
  Truth t;
  t.vocab = {{"body_cm_offset", {s[0], -0.6 * s[1]}}};
  const double g = gap_chi2(sc, t, rows);
  if (g > 0)
    for (double& p : t.vocab[0].params) p *= std::sqrt(3.3 * n / g);
  synth_truth(sc, t, rows, kSigmaDeg, rng);
  return read_obs_text(write_obs_text(rows, sc.booms.size()), "bench.csv", sc.booms.size());
}

BenchResult bench_diagnose(const Spacecraft& sc, const std::vector<int>& sizes, int threads,
                           uint64_t seed) {
  BenchResult b;
  for (int n : sizes) {
    const ObsSet obs = timing_set(sc, n, seed + uint64_t(n));
    if (b.solve_us == 0) b.solve_us = time_one_solve(sc, obs) * 1e6;
    DiagnoseOptions o;
    o.threads = threads;
    io::Progress progress("bench-diagnose " + std::to_string(n) + " rows",
                          expected_solves(sc, obs.rows.size(), o));
    o.progress = &progress;
    const auto t0 = std::chrono::steady_clock::now();
    const Diagnosis d = diagnose(sc, obs, o);
    BenchRow r;
    r.rows = n;
    r.threads = threads;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    r.solves = d.solves;
    r.verdict = d.verdict.effect;
    b.runs.push_back(r);
  }
  return b;
}

std::string bench_report(const BenchResult& b) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "one full model solve: %.2f us (same process)\n", b.solve_us);
  out += line;
  out +=
      "  rows  threads   seconds   ms/row  per-row cost / first  solves/row  diagnose/solve  "
      "verdict\n";
  const double first = b.runs.empty() ? 1 : b.runs[0].seconds / b.runs[0].rows;
  for (const auto& r : b.runs) {
    std::snprintf(line, sizeof line, "%6d  %7d  %8.3f  %7.3f  %20.2f  %10.1f  %14.3g  %s\n", r.rows,
                  r.threads, r.seconds, 1e3 * r.seconds / r.rows, (r.seconds / r.rows) / first,
                  double(r.solves) / r.rows, r.seconds / (b.solve_us * 1e-6), r.verdict.c_str());
    out += line;
  }
  return out;
}

}  // namespace boomtab::diag
