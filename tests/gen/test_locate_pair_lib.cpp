// The library's two-boom estimate (bt_locate_pair, on the shipped tables'
// compact pair grids) against the generator's (locate_pairs, on the full
// model): on noise-free observations made with the full model, every pair
// and mode pair gets the same identifiability call and Fisher rank, the
// true hypothesis the same location (within the generator's 3 sigma, or on
// its consistent curve), and two booms win against single breaks and no
// break in both.  Then the generator's search on the library's tilts
// (PairLikelihood on tables): its likelihood is bt_locate_pair's at the
// library's own points, and on a sequence of two observations it makes the
// full model's calls; and validate-locate's two-boom trials run through
// the library with the full model as their reference.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <vector>

#include "boomtab.h"
#include "locate/pair_library.hpp"
#include "locate/two_boom.hpp"
#include "locate/validate_pairs.hpp"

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

static const Loaded& loaded() {
  static const Loaded L = [] {
    Loaded r;
    load(r, {"tables/mms-like-f0.20.btab", "tables/mms-like-f0.30.btab",
             "tables/mms-like-f0.40.btab"});
    return r;
  }();
  return L;
}

static TwoBoomOptions table_options() {
  TwoBoomOptions o;
  o.fuel = 0.3;
  o.fuel_sigma = 0.01;
  o.model_sigma_rad = loaded().t[1].budget.tilt_deg * M_PI / 180.0;
  return o;
}

// The generator's likelihood on the tables (bt_pair_tilt, fuel_blend, its
// own covariance algebra) against bt_locate_pair's at the library's ML
// point and curve samples, boom order both ways, one and two fuel brackets.
static void table_likelihood_is_the_library_s(void** state) {
  (void)state;
  const Loaded& L = loaded();
  assert_true(tables_carry_pairs(L));
  const Case cs[2] = {{0, 2, BoomMode::Severed, BoomMode::Severed, 30.0, 40.0},
                      {1, 0, BoomMode::Undeployed, BoomMode::Severed, 12.0, 57.03}};
  int curve_points = 0;
  for (const double fuel : {0.3, 0.27}) {
    for (const Case& c : cs) {
      TwoBoomObservation obs = observe(c);
      TwoBoomOptions o = table_options();
      o.fuel = fuel;
      const PairHypothesis h{c.i, c.j, c.mi, c.mj};
      const LibraryPairs lp =
          library_pairs(L, obs.before, obs.after[0], pair_locate_options(o), {h});
      const PairResult& r = lp.pairs.front();
      assert_int_equal(r.h.first, std::min(c.i, c.j));  // the library's order
      const PairHypothesis asc = r.h;
      const PairLikelihood like(L, obs, o, asc);
      double chi2 = 0;
      assert_rel_near(like.neg2ll(r.x_m(0), r.x_m(1), &chi2), r.neg2ll_min, 1e-9, 1.0);
      assert_rel_near(chi2, r.chi2_min, 1e-9, 1.0);
      for (const auto& q : r.solutions)
        assert_rel_near(like.neg2ll(q.x_m(0), q.x_m(1)), q.neg2ll, 1e-9, 1.0);
      for (size_t k = 0; k < r.curve.size(); k += 1 + r.curve.size() / 5, ++curve_points)
        assert_rel_near(like.neg2ll(r.curve[k].xi, r.curve[k].xj), r.curve[k].neg2ll, 1e-9, 1.0);
      // the draw's own order: the same likelihood with the axes swapped
      const PairLikelihood swapped(L, obs, o, h);
      const double xs[2] = {h.first == asc.first ? r.x_m(0) : r.x_m(1),
                            h.first == asc.first ? r.x_m(1) : r.x_m(0)};
      assert_rel_near(swapped.neg2ll(xs[0], xs[1]), r.neg2ll_min, 1e-12, 1.0);
    }
  }
  assert_true(curve_points >= 4);  // the opposite pair's curve, at both fuels
}

// A sequence of two observations (boom i, then boom j; full model,
// noise-free) searched on the library's tilts against the full model: the
// same call and rank, the same point within the full model's sigma, and the
// truth inside the set.
static void sequence_on_tables_is_the_model_s(void** state) {
  (void)state;
  const Case cs[2] = {{0, 1, BoomMode::Severed, BoomMode::Severed, 30.0, 40.0},
                      {2, 0, BoomMode::Severed, BoomMode::Undeployed, 45.0, 20.0}};
  for (const Case& c : cs) {
    State st = intact_state(sc(), 0.3);
    TwoBoomObservation obs;
    obs.before = solve(sc(), st).mpa;
    st.booms[c.i] = {c.xi / sc().booms[c.i].parts.length(), c.mi};
    obs.after.push_back(solve(sc(), st).mpa);
    st.booms[c.j] = {c.xj / sc().booms[c.j].parts.length(), c.mj};
    obs.after.push_back(solve(sc(), st).mpa);
    const TwoBoomOptions o = table_options();
    const PairHypothesis h{c.i, c.j, c.mi, c.mj};
    const PairResult t = locate_pair(loaded(), obs, o, h), g = locate_pair(sc(), obs, o, h);
    std::printf(
        "  sequence %d then %d: tables (%.4f, %.4f) +- (%.4f, %.4f) %s, model (%.4f, %.4f) "
        "+- (%.4f, %.4f) %s\n",
        c.i + 1, c.j + 1, t.x_m(0), t.x_m(1), t.sigma_m(0), t.sigma_m(1),
        t.identifiable ? "ident" : "curve", g.x_m(0), g.x_m(1), g.sigma_m(0), g.sigma_m(1),
        g.identifiable ? "ident" : "curve");
    assert_true(t.identifiable && g.identifiable);
    assert_int_equal(t.rank, g.rank);
    assert_near(t.x_m(0), g.x_m(0), g.sigma_m(0));
    assert_near(t.x_m(1), g.x_m(1), g.sigma_m(1));
    assert_near(t.x_m(0), c.xi, 3 * t.sigma_m(0));
    assert_near(t.x_m(1), c.xj, 3 * t.sigma_m(1));
    assert_rel_near(t.sigma_m(0), g.sigma_m(0), 0.2, 0.0);
    assert_rel_near(t.sigma_m(1), g.sigma_m(1), 0.2, 0.0);
    const PairLikelihood like(loaded(), obs, o, h);
    assert_true(like.neg2ll(c.xi, c.xj) <= t.neg2ll_min + o.dchi2);
  }
}

// validate-locate's two-boom trials on tables with pair sections: every
// class through the library, none failed, and on the reference draws the
// full model makes the same calls.
static void validation_runs_on_the_library(void** state) {
  (void)state;
  PairValidationOptions po;
  po.trials = 8;
  po.search_trials = 4;
  po.reference_trials = 8;
  po.reference_search_trials = 4;
  po.threads = 2;
  po.model_sigma_rad = table_options().model_sigma_rad;
  const auto s = validate_pairs(sc(), po, &loaded());
  const char* src[4] = {"library", "library", "library tilts", "library tilts"};
  for (int c = 0; c < 4; ++c) {
    assert_string_equal(s[c].source.c_str(), src[c]);
    assert_int_equal(s[c].n, 2);
    assert_int_equal(s[c].failed, 0);
    assert_int_equal(s[c].covered, 2);
    assert_int_equal(s[c].ref_n, 2);
    assert_int_equal(s[c].ref_failed, 0);
    assert_int_equal(s[c].ref_same_call, 2);
    assert_int_equal(s[c].ref_same_point, s[c].ref_both_identifiable);
  }
  const auto q = validate_pair_search(sc(), po, &loaded());
  for (int c = 0; c < 4; ++c) {
    assert_string_equal(q[c].source.c_str(), src[c]);
    assert_int_equal(q[c].failed, 0);
    assert_int_equal(q[c].right, q[c].n);
    assert_int_equal(q[c].ref_n, 1);
    assert_int_equal(q[c].ref_same_best, 1);
    assert_true(q[c].ref_max_dp < 0.05);
  }
  // without pair sections (or without tables) the full model, as before
  po.trials = 4;
  po.reference_trials = 0;
  const auto m = validate_pairs(sc(), po, nullptr);
  for (int c = 0; c < 4; ++c) assert_string_equal(m[c].source.c_str(), "full model");
}

int main() {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(adjacent_severed),
      cmocka_unit_test(opposite_severed),
      cmocka_unit_test(adjacent_mixed_modes),
      cmocka_unit_test(table_likelihood_is_the_library_s),
      cmocka_unit_test(sequence_on_tables_is_the_model_s),
      cmocka_unit_test(validation_runs_on_the_library),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
