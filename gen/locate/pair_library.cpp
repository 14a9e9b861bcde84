// The library's two-boom estimate (pair_library.hpp).
#include "locate/pair_library.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace boomtab {

bool tables_carry_pairs(const Loaded& L) {
  for (const bt_table* t : L.ptr)
    for (uint32_t i = 0; i < t->boom_count; i++)
      for (uint32_t j = i + 1; j < t->boom_count; j++)
        for (uint32_t m = 0; m < 4; m++) {
          double tl[2];
          if (bt_pair_tilt(t, i, m / 2, 0.0, j, m % 2, 0.0, tl) != BT_OK) return false;
        }
  return !L.ptr.empty();
}

PairResult from_library(const bt_pair_candidate& c) {
  PairResult p;
  p.h = {static_cast<int>(c.boom_i), static_cast<int>(c.boom_j), static_cast<BoomMode>(c.mode_i),
         static_cast<BoomMode>(c.mode_j)};
  p.x_m = Vector2d(c.x_m[0], c.x_m[1]);
  p.f_b = Vector2d(c.f_b[0], c.f_b[1]);
  p.chi2_min = c.chi2_min;
  p.neg2ll_min = c.neg2ll_min;
  p.fisher << c.fisher[0][0], c.fisher[0][1], c.fisher[1][0], c.fisher[1][1];
  p.eigenvalues = Vector2d(c.eigenvalues[0], c.eigenvalues[1]);
  p.eigenvectors << c.weak_axis[0], -c.weak_axis[1], c.weak_axis[1], c.weak_axis[0];
  p.rank = static_cast<int>(c.rank);
  p.condition = c.condition;
  p.sigma_m = Vector2d(c.sigma_m[0], c.sigma_m[1]);
  p.correlation = c.correlation;
  p.weak_extent_m = c.weak_extent_m;
  p.interval_m << c.interval_m[0][0], c.interval_m[0][1], c.interval_m[1][0], c.interval_m[1][1];
  p.identifiable = c.identifiable != 0;
  for (uint32_t k = 0; k < c.n_solutions; k++)
    p.solutions.push_back(
        {Vector2d(c.solution[k].x_m[0], c.solution[k].x_m[1]), c.solution[k].neg2ll, NAN});
  for (uint32_t k = 0; k < c.n_curve; k++)
    p.curve.push_back({c.curve[k].x_m[0], c.curve[k].x_m[1], c.curve[k].neg2ll});
  p.curve_along_first = c.curve_along_first != 0;
  p.log_evidence = c.log_evidence;
  p.probability = c.probability;
  p.evaluations = static_cast<int>(c.evaluations);
  return p;
}

bt_locate_options pair_locate_options(const TwoBoomOptions& o, double prior_no_break) {
  bt_locate_options lo;
  bt_locate_options_init(&lo);
  lo.mpa_sigma_rad = o.sigma_rad;
  lo.model_sigma_rad = o.model_sigma_rad;
  lo.fuel_fraction = o.fuel;
  lo.fuel_sigma = o.fuel_sigma;
  lo.prior_no_break = prior_no_break;
  return lo;
}

LibraryPairs library_pairs(const Loaded& L, const Vector3d& before, const Vector3d& after,
                           const bt_locate_options& o, const std::vector<PairHypothesis>& hyps,
                           const bt_locate_result* single, double prior_two_boom) {
  auto status = [](const char* fn, int rc) {
    return InputError(std::string(bt_strerror(rc)) + " (" + fn + " status " + std::to_string(rc) +
                      ")");
  };
  std::vector<bt_pair_candidate> c(hyps.size());  // 10 KB each: on the heap, not the stack
  for (size_t k = 0; k < hyps.size(); ++k) {
    const int rc = bt_locate_pair(
        L.ptr.data(), static_cast<uint32_t>(L.ptr.size()), before.data(), after.data(), &o,
        static_cast<uint32_t>(hyps[k].first), static_cast<uint32_t>(hyps[k].mode_first),
        static_cast<uint32_t>(hyps[k].second), static_cast<uint32_t>(hyps[k].mode_second), &c[k]);
    if (rc != BT_OK) throw status("bt_locate_pair", rc);
  }
  LibraryPairs out;
  bt_locate_result none{};  // no single-boom answer asked for: the pairs among themselves
  const int rc = bt_pair_posterior(single ? single : &none, o.prior_no_break, prior_two_boom,
                                   c.data(), static_cast<uint32_t>(c.size()),
                                   single ? &out.two_boom_probability : nullptr);
  if (rc != BT_OK) throw status("bt_pair_posterior", rc);
  for (const auto& k : c) out.pairs.push_back(from_library(k));
  std::stable_sort(out.pairs.begin(), out.pairs.end(),
                   [](const auto& a, const auto& b) { return a.probability > b.probability; });
  return out;
}

}  // namespace boomtab
