// Two booms at once (gen/locate/two_boom): known answers from the full model
// (noise-free shifts of a known (X_i, X_j) give it back), the consistent
// curve of an opposite pair (every sample inside the set, the truth on it),
// a sequence of two observations resolving that pair, the hypothesis list,
// the likelihood constant shared with bt_locate, and the input rules.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "boomtab.h"
#include "locate/two_boom.hpp"
#include "locate/validate_pairs.hpp"

#include "bt_test.h"

using namespace boomtab;

static const Spacecraft& sc() {
  static const Spacecraft s = default_spacecraft();
  return s;
}

// Noise-free MPAs: before, then after each listed break (cumulative).
static TwoBoomObservation observe(const std::vector<std::pair<int, double>>& breaks, bool sequence,
                                  BoomMode mi = BoomMode::Severed,
                                  BoomMode mj = BoomMode::Severed) {
  State st = intact_state(sc(), 0.3);
  TwoBoomObservation o;
  o.before = solve(sc(), st).mpa;
  for (size_t k = 0; k < breaks.size(); ++k) {
    const int b = breaks[k].first;
    st.booms[b] = {breaks[k].second / sc().booms[b].parts.length(), k == 0 ? mi : mj};
    if (sequence || k + 1 == breaks.size()) o.after.push_back(solve(sc(), st).mpa);
  }
  return o;
}

static TwoBoomOptions options() {
  TwoBoomOptions o;
  o.fuel = 0.3;
  o.fuel_sigma = 0.01;
  o.threads = 1;
  return o;
}

// Booms 1 and 3 (0-based 0, 2) are 90 degrees apart, 1 and 2 opposite.
static void geometry(void** state) {
  (void)state;
  const MassProps p = solve(sc(), intact_state(sc(), 0.3));
  assert_true(p.boom_dirs[0].dot(p.boom_dirs[2]) > -0.5 &&
              p.boom_dirs[0].dot(p.boom_dirs[2]) < 0.5);
  assert_true(p.boom_dirs[0].dot(p.boom_dirs[1]) < -0.9);
}

static void adjacent_known_answer(void** state) {
  (void)state;
  const double xs[][2] = {{30.0, 40.0}, {20.0, 52.0}, {57.03, 20.0}};
  for (const auto& x : xs) {
    const PairHypothesis h{0, 2, BoomMode::Severed, BoomMode::Severed};
    const PairResult r = locate_pair(sc(), observe({{0, x[0]}, {2, x[1]}}, false), options(), h);
    assert_true(r.identifiable);
    assert_int_equal(r.rank, 2);
    assert_true(std::isfinite(r.condition) && r.condition >= 1.0);
    assert_near(r.x_m(0), x[0], 0.01);
    assert_near(r.x_m(1), x[1], 0.01);
    assert_near(r.chi2_min, 0.0, 1e-4);
    for (int a = 0; a < 2; ++a) {
      assert_true(r.interval_m(a, 0) <= x[a] && x[a] <= r.interval_m(a, 1));
      assert_true(r.sigma_m(a) > 0 && r.sigma_m(a) < 5.0);
    }
  }
}

static void opposite_curve(void** state) {
  (void)state;
  const PairHypothesis h{0, 1, BoomMode::Severed, BoomMode::Severed};
  const TwoBoomObservation obs = observe({{0, 30.0}, {1, 40.0}}, false);
  const TwoBoomOptions o = options();
  const PairResult r = locate_pair(sc(), obs, o, h);
  assert_false(r.identifiable);
  assert_true(r.weak_extent_m > 0.1 * sc().booms[0].parts.length());
  assert_true(r.curve.size() >= 20u);
  const PairLikelihood like(sc(), obs, o, h);
  double lo = 1e9, hi = -1e9, dmin = 1e9;
  for (const auto& c : r.curve) {
    const double f = like.neg2ll(c.xi, c.xj);
    assert_near(f, c.neg2ll, 1e-9);
    assert_true(f <= r.neg2ll_min + o.dchi2 + 1e-9);
    lo = std::min(lo, c.xi);
    hi = std::max(hi, c.xi);
    dmin = std::min(dmin, std::hypot(c.xi - 30.0, c.xj - 40.0));
  }
  assert_true(hi - lo > 20.0);  // a curve, not a point
  assert_true(dmin < 1.0);      // through the truth (samples ~0.8 m apart)
  assert_true(like.neg2ll(30.0, 40.0) <= r.neg2ll_min + o.dchi2);
}

static void sequence_resolves_opposite(void** state) {
  (void)state;
  const PairHypothesis h{0, 1, BoomMode::Severed, BoomMode::Severed};
  const PairResult r = locate_pair(sc(), observe({{0, 30.0}, {1, 40.0}}, true), options(), h);
  assert_true(r.identifiable);
  assert_near(r.x_m(0), 30.0, 0.01);
  assert_near(r.x_m(1), 40.0, 0.01);
  // the wrong order (boom 2 first) cannot explain the first observation
  const PairHypothesis w{1, 0, BoomMode::Severed, BoomMode::Severed};
  const PairResult rw = locate_pair(sc(), observe({{0, 30.0}, {1, 40.0}}, true), options(), w);
  assert_true(rw.chi2_min > 100.0);
}

static void hypotheses_and_probabilities(void** state) {
  (void)state;
  assert_int_equal(pair_hypotheses(4, false).size(), 24);
  assert_int_equal(pair_hypotheses(4, true).size(), 48);
  assert_int_equal(pair_hypotheses(4, false, 2, 0).size(), 4);
  const auto seq = pair_hypotheses(4, true, 1, 3);
  assert_int_equal(seq.size(), 4);
  for (const auto& h : seq) assert_true(h.first == 1 && h.second == 3);
  TwoBoomOptions o = options();
  o.threads = 2;
  const auto rs = locate_pairs(sc(), observe({{0, 30.0}, {2, 40.0}}, false), o,
                               pair_hypotheses(4, false, 0, 2));
  double sum = 0;
  for (size_t k = 0; k < rs.size(); ++k) {
    sum += rs[k].probability;
    if (k) assert_true(rs[k - 1].probability >= rs[k].probability);
  }
  assert_near(sum, 1.0, 1e-12);
}

// With the second boom intact the pair likelihood is a single-boom one: it
// must agree with the library's (same constant) to the tables' accuracy.
static void same_constant_as_library(void** state) {
  (void)state;
  std::vector<std::vector<unsigned char>> bytes;
  std::vector<bt_table> t(3);
  std::vector<const bt_table*> tp;
  for (int k = 0; k < 3; ++k) {
    char path[64];
    std::snprintf(path, sizeof path, "tables/mms-like-f%.2f.btab", 0.2 + 0.1 * k);
    std::ifstream in(path, std::ios::binary);
    assert_true(in.good());
    bytes.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  for (int k = 0; k < 3; ++k) {
    assert_int_equal(bt_table_load(&t[k], bytes[k].data(), bytes[k].size()), BT_OK);
    tp.push_back(&t[k]);
  }
  const double L = sc().booms[1].parts.length();
  const TwoBoomObservation obs = observe({{0, 25.0}}, false);
  TwoBoomOptions o = options();
  const PairLikelihood like(sc(), obs, o, {0, 1, BoomMode::Severed, BoomMode::Severed});
  bt_locate_options lo;
  bt_locate_options_init(&lo);
  lo.mpa_sigma_rad = o.sigma_rad;
  lo.fuel_fraction = o.fuel;
  lo.fuel_sigma = o.fuel_sigma;
  const double xs[3] = {24.0, 25.0, 26.5};
  double f[3];
  assert_int_equal(bt_locate_neg2ll(tp.data(), 3, obs.before.data(), obs.after[0].data(), &lo, 0,
                                    BT_MODE_SEVERED, 3, xs, f),
                   BT_OK);
  for (int k = 0; k < 3; ++k) assert_near(like.neg2ll(xs[k], L), f[k], 0.05 + 0.02 * f[k]);
}

static void input_rules(void** state) {
  (void)state;
  const TwoBoomObservation good = observe({{0, 30.0}, {2, 40.0}}, false);
  const PairHypothesis h{0, 2, BoomMode::Severed, BoomMode::Severed};
  auto refused = [&](TwoBoomObservation obs, TwoBoomOptions o, PairHypothesis hh) {
    try {
      PairLikelihood like(sc(), obs, o, hh);
    } catch (const InputError& e) {
      return std::string(e.what()).find("two-boom locate:") == 0;
    }
    return false;
  };
  TwoBoomOptions o = options();
  o.sigma_rad = 0;
  assert_true(refused(good, o, h));
  o.sigma_rad = -1e-5;
  assert_true(refused(good, o, h));
  o = options();
  o.fuel = 1.5;
  assert_true(refused(good, o, h));
  o = options();
  o.fuel_sigma = NAN;
  assert_true(refused(good, o, h));
  assert_true(refused(good, options(), {0, 0, BoomMode::Severed, BoomMode::Severed}));
  assert_true(refused(good, options(), {0, 4, BoomMode::Severed, BoomMode::Severed}));
  TwoBoomObservation bad = good;
  bad.after.clear();
  assert_true(refused(bad, options(), h));
  bad = good;
  bad.after.assign(3, good.after[0]);
  assert_true(refused(bad, options(), h));
  bad = good;
  bad.before = Vector3d(0, 0, -1);
  assert_true(refused(bad, options(), h));
  bad = good;
  bad.after[0] = Vector3d(NAN, 0, 1);
  assert_true(refused(bad, options(), h));
  bad = good;
  bad.before = Vector3d::Zero();
  assert_true(refused(bad, options(), h));
  assert_false(refused(good, options(), h));
  // a shift no pair can explain (the MPA tipped by 20 degrees): an answer
  // with a huge chi2, no crash, no made-up fit
  TwoBoomObservation far = good;
  far.after[0] = Vector3d(std::sin(0.35), 0, std::cos(0.35));
  const PairResult rf = locate_pair(sc(), far, options(), h);
  assert_true(std::isfinite(rf.chi2_min) && rf.chi2_min > 1e4);
  // non-unit vectors: the same answer
  TwoBoomObservation scaled = good;
  scaled.before *= 3.0;
  scaled.after[0] *= 0.25;
  const PairLikelihood a(sc(), good, options(), h), b(sc(), scaled, options(), h);
  assert_near(a.neg2ll(31.0, 39.0), b.neg2ll(31.0, 39.0), 1e-6);
}

// Another spacecraft (THEMIS-like: booms of 20 and 25 m, 80 kg): an
// adjacent pair is found from one observation, as on the default one.
static void other_spacecraft_known_answer(void** state) {
  (void)state;
  const Spacecraft th = load_spacecraft("tests/data/spacecraft/themis-like.json");
  State st = intact_state(th, 0.3);
  TwoBoomObservation obs;
  obs.before = solve(th, st).mpa;
  st.booms[0].fraction = 12.0 / th.booms[0].parts.length();
  st.booms[2].fraction = 15.0 / th.booms[2].parts.length();
  obs.after.push_back(solve(th, st).mpa);
  const PairResult r =
      locate_pair(th, obs, options(), {0, 2, BoomMode::Severed, BoomMode::Severed});
  assert_true(r.identifiable);
  assert_near(r.x_m(0), 12.0, 0.02);
  assert_near(r.x_m(1), 15.0, 0.02);
}

// The two-boom study on a spacecraft with two opposite booms only: the
// adjacent classes do not exist there (n/a, not failures), the opposite
// ones run and none fails.
static void pair_validation_two_booms(void** state) {
  (void)state;
  const Spacecraft duo = load_spacecraft("tests/data/spacecraft/duo-short.json");
  PairValidationOptions o;
  o.trials = 8;
  o.search_trials = 4;
  o.threads = 2;
  const auto s = validate_pairs(duo, o);
  assert_false(s[0].possible);
  assert_false(s[2].possible);
  assert_int_equal(s[0].n + s[2].n, 0);
  for (int c : {1, 3}) {
    assert_true(s[c].possible);
    assert_int_equal(s[c].n, 2);
    assert_int_equal(s[c].failed, 0);
  }
  assert_true(pair_validation_text(s, o).find("n/a") != std::string::npos);
  const auto q = validate_pair_search(duo, o);
  assert_false(q[0].possible);
  assert_int_equal(q[1].n, 1);
  assert_int_equal(q[1].failed, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(geometry),
      cmocka_unit_test(adjacent_known_answer),
      cmocka_unit_test(opposite_curve),
      cmocka_unit_test(sequence_resolves_opposite),
      cmocka_unit_test(hypotheses_and_probabilities),
      cmocka_unit_test(same_constant_as_library),
      cmocka_unit_test(input_rules),
      cmocka_unit_test(other_spacecraft_known_answer),
      cmocka_unit_test(pair_validation_two_booms),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
