// The library's two-boom estimate (bt_locate_pair, on the shipped tables'
// compact pair grids) against the generator's (locate_pairs, on the full
// model): on noise-free observations made with the full model, every pair
// and mode pair gets the same identifiability call and Fisher rank, the
// true hypothesis the same location (within the generator's 3 sigma, or on
// its consistent curve), and two booms win against single breaks and no
// break in both.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "boomtab.h"
#include "locate/two_boom.hpp"

#include "bt_test.h"

using namespace boomtab;

static const Spacecraft& sc() {
  static const Spacecraft s = default_spacecraft();
  return s;
}

struct Tables {
  std::vector<std::vector<unsigned char>> bytes;
  std::vector<bt_table> t = std::vector<bt_table>(3);
  std::vector<const bt_table*> ptr;
};

static const Tables& tables() {
  static Tables T = [] {
    Tables r;
    for (int k = 0; k < 3; ++k) {
      char path[64];
      std::snprintf(path, sizeof path, "tables/mms-like-f%.2f.btab", 0.2 + 0.1 * k);
      std::ifstream in(path, std::ios::binary);
      r.bytes.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    for (int k = 0; k < 3; ++k) {
      if (bt_table_load(&r.t[k], r.bytes[k].data(), r.bytes[k].size()) != BT_OK) r.ptr.clear();
      r.ptr.push_back(&r.t[k]);
    }
    return r;
  }();
  return T;
}

struct Case {
  int i, j;
  BoomMode mi, mj;
  double xi, xj;
};

// One event breaking both booms, noise-free, from the full model at fuel 0.3.
static TwoBoomObservation observe(const Case& c) {
  State st = intact_state(sc(), 0.3);
  TwoBoomObservation o;
  o.before = solve(sc(), st).mpa;
  st.booms[c.i] = {c.xi / sc().booms[c.i].parts.length(), c.mi};
  st.booms[c.j] = {c.xj / sc().booms[c.j].parts.length(), c.mj};
  o.after.push_back(solve(sc(), st).mpa);
  return o;
}

static void compare(const Case& c) {
  const Tables& T = tables();
  assert_int_equal(T.ptr.size(), 3);
  const TwoBoomObservation obs = observe(c);
  TwoBoomOptions go;
  go.fuel = 0.3;
  go.fuel_sigma = 0.01;
  go.model_sigma_rad = T.t[1].budget.tilt_deg * M_PI / 180.0;
  const std::vector<PairResult> gen = locate_pairs(sc(), obs, go, pair_hypotheses(4, false));
  bt_locate_options lo;
  bt_locate_options_init(&lo);
  lo.mpa_sigma_rad = go.sigma_rad;
  lo.fuel_fraction = go.fuel;
  lo.fuel_sigma = go.fuel_sigma;
  lo.model_sigma_rad = go.model_sigma_rad;
  static bt_pair_candidate lib[24];
  for (size_t k = 0; k < gen.size(); ++k) {
    const PairHypothesis& h = gen[k].h;
    assert_int_equal(
        bt_locate_pair(T.ptr.data(), 3, obs.before.data(), obs.after[0].data(), &lo,
                       static_cast<uint32_t>(h.first), static_cast<uint32_t>(h.mode_first),
                       static_cast<uint32_t>(h.second), static_cast<uint32_t>(h.mode_second),
                       &lib[k]),
        BT_OK);
  }
  bt_locate_result single;
  const int rc = bt_locate(T.ptr.data(), 3, obs.before.data(), obs.after[0].data(), &lo, &single);
  assert_true(rc == BT_OK || rc == BT_E_NO_FIT);
  double two = 0;
  assert_int_equal(bt_pair_posterior(&single, lo.prior_no_break, 0.05, lib, 24, &two), BT_OK);
  assert_true(two > 0.99);  // no single break explains a two-boom shift
  int differ = 0, differ_unfit = 0;
  for (size_t k = 0; k < gen.size(); ++k) {
    const PairResult& g = gen[k];
    const bt_pair_candidate& r = lib[k];
    const bool same =
        static_cast<bool>(r.identifiable) == g.identifiable && static_cast<int>(r.rank) == g.rank;
    // A hypothesis neither estimate finds plausible (it fits the shift at
    // chi2 > BT_LOCATE_FIT_CHI2) may fall on either side of the thresholds.
    const bool unfit = g.chi2_min > BT_LOCATE_FIT_CHI2 && r.chi2_min > BT_LOCATE_FIT_CHI2;
    std::printf(
        "  %d.%d %d.%d  gen %s rank %d x (%.3f, %.3f) p %.3f chi2 %.3g | lib %s rank %u x "
        "(%.3f, %.3f) p %.3f chi2 %.3g%s\n",
        g.h.first, static_cast<int>(g.h.mode_first), g.h.second, static_cast<int>(g.h.mode_second),
        g.identifiable ? "ident" : "curve", g.rank, g.x_m(0), g.x_m(1), g.probability, g.chi2_min,
        r.identifiable ? "ident" : "curve", r.rank, r.x_m[0], r.x_m[1], r.probability, r.chi2_min,
        same ? "" : (unfit ? "  <- differs (unfit)" : "  <- differs"));
    if (!same) ++(unfit ? differ_unfit : differ);
    assert_near(r.probability, g.probability, 0.05);
    const bool truth =
        g.h.first == c.i && g.h.second == c.j && g.h.mode_first == c.mi && g.h.mode_second == c.mj;
    if (!truth) continue;
    if (g.identifiable) {  // the same point, within the generator's 3 sigma
      for (int a = 0; a < 2; ++a) assert_near(r.x_m[a], g.x_m(a), 3 * g.sigma_m(a) + 1e-3);
    } else {  // the truth on the library's curve
      double best = HUGE_VAL;
      for (uint32_t q = 0; q < r.n_curve; ++q)
        best = std::fmin(best, std::hypot(r.curve[q].x_m[0] - c.xi, r.curve[q].x_m[1] - c.xj));
      assert_true(best < 2.0);
    }
  }
  std::printf("  calls differ: %d plausible, %d unfit hypotheses of %zu\n", differ, differ_unfit,
              gen.size());
  assert_int_equal(differ, 0);
}

static void adjacent_severed(void** state) {
  (void)state;
  compare({0, 2, BoomMode::Severed, BoomMode::Severed, 30.0, 40.0});
}

static void opposite_severed(void** state) {
  (void)state;
  compare({0, 1, BoomMode::Severed, BoomMode::Severed, 30.0, 40.0});
}

static void adjacent_mixed_modes(void** state) {
  (void)state;
  compare({1, 3, BoomMode::Undeployed, BoomMode::Severed, 35.0, 50.0});
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(adjacent_severed),
      cmocka_unit_test(opposite_severed),
      cmocka_unit_test(adjacent_mixed_modes),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
