// What the vocabulary cannot explain: out-of-vocabulary truths and another
// spacecraft's observations are "not explained", never decisive; a gap
// that appears at an epoch is located in time; a confused verdict comes
// with a plan of further rows that separates it; a correction fitted in a
// narrow fuel band warns when used elsewhere. Also the time-axis and
// hidden-gap helpers on cases with known answers.
#include <algorithm>
#include <cmath>
#include <string>

#include "diagnose/adequacy.hpp"
#include "diagnose/diagnose.hpp"
#include "diagnose/next_obs.hpp"
#include "diagnose/probes.hpp"
#include "diagnose/regimes.hpp"
#include "diagnose/report.hpp"
#include "diagnose/synth.hpp"
#include "diagnose/validate_sets.hpp"

#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
extern "C" {  // cmocka 1.1.5 declares print_error without C linkage
#include <cmocka.h>
}

#include "bt_test.h"

using namespace boomtab;
using namespace boomtab::diag;

static ObsSet as_read(const Spacecraft& sc, const std::vector<ObsRow>& rows) {
  return read_obs_text(write_obs_text(rows, sc.booms.size()), "gaps.csv", sc.booms.size());
}

static Diagnosis run(const Spacecraft& sc, const ObsSet& obs) {
  DiagnoseOptions o;
  o.threads = 2;
  return diagnose(sc, obs, o);
}

static void print_long(const std::string& s) {
  for (size_t at = 0; at < s.size(); at += 400) print_error("%s", s.substr(at, 400).c_str());
}

static void expect_not_explained(const Spacecraft& sc, const Diagnosis& d) {
  if (d.verdict.explained || d.verdict.evidence == "decisive" ||
      d.verdict.headline.rfind("not explained", 0) != 0) {
    print_long(full_report(sc, d));
    fail();
  }
  assert_false(d.adequacy.reason.empty());
}

// A body CM offset that appears half way through: flagged, and the change
// point's interval holds the true epoch.
static void epoch_step(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  const MadeSet m = make_set(sc, {"oov", {"late_cm_shift"}, {3000}, 11});
  const Diagnosis d = run(sc, as_read(sc, m.rows));
  const double epoch = m.truth.t0 + m.truth.oov_params[2] * (m.truth.t1 - m.truth.t0);
  const ChangePoint& t = d.gap.time.size;  // the gap appears: its size changes
  if (!(epoch >= t.epoch_lo && epoch <= t.epoch_hi))
    print_error("epoch %g, interval [%g, %g]\n", epoch, t.epoch_lo, t.epoch_hi);
  assert_true(t.found);
  assert_true(t.p_value < 1e-3);
  assert_true(epoch >= t.epoch_lo && epoch <= t.epoch_hi);
  assert_true(d.verdict.time_dependent_gap);
  if (!d.verdict.explained)
    expect_not_explained(sc, d);
  else
    assert_false(d.verdict.time_note.empty());  // never blamed silently on a constant effect
}

// Wire density varying along the boom (the same mass): no effect of the
// vocabulary takes it all.
static void density_gradient(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  const MadeSet m = make_set(sc, {"oov", {"density_gradient"}, {3000}, 21});
  expect_not_explained(sc, run(sc, as_read(sc, m.rows)));
}

// Observations of another spacecraft (same boom count) against the default.
static void other_spacecraft(void** state) {
  (void)state;
  const Spacecraft other = load_spacecraft("tests/data/spacecraft/cluster-like.json");
  const Spacecraft sc = default_spacecraft();
  std::mt19937_64 rng(4);
  std::vector<ObsRow> rows = random_rows(other, 40, StateDraw{}, rng);
  synth_rows(other, {}, rows, 0.001, rng);
  expect_not_explained(sc, run(sc, as_read(sc, rows)));
}

// Sets made like the validation's where a boom effect carried by a few
// broken rows is confused with another: the first three with a plan, each
// with the plan's rows observed from its truth and diagnosed again; at
// least two of the three come out separated (the plan aims at 90 %).
static void plan_separates(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  int tried = 0, separated = 0;
  for (uint64_t seed = 1; seed <= 60 && tried < 3; ++seed) {
    const MadeSet m = make_set(sc, {"single", {"attachment_height"}, {150}, seed});
    const Diagnosis d = run(sc, as_read(sc, m.rows));
    if (d.verdict.confused_with.empty() || m.gap < 30) continue;
    if (d.next.plan.empty() || !d.next.separates_all) continue;  // not separable within 500 rows
    ++tried;
    for (const auto& a : d.next.against) assert_true(a.expected_delta_bic >= kPlanBic);
    std::mt19937_64 rng(seed);
    std::vector<ObsRow> more = m.rows;
    for (const PlanStep& step : d.next.plan)
      for (auto& r : further_rows(sc, m.truth, step, more, rng)) more.push_back(r);
    const Diagnosis d2 = run(sc, as_read(sc, more));
    bool apart = std::find(d.next.group.begin(), d.next.group.end(), d2.verdict.effect) !=
                 d.next.group.end();
    for (const auto& c : d2.verdict.confused_with)
      apart = apart && std::find(d.next.group.begin(), d.next.group.end(), c) == d.next.group.end();
    separated += apart;
  }
  assert_int_equal(tried, 3);
  assert_true(separated >= 2);
}

// The tilt effects confused four ways in a narrow fuel band, where the
// verdict is not the truth: the plan must tell every two of the group apart
// (the truth is one of the alternatives), so each two-alternative pair gets
// an expected |dBIC| too, and the rows observed from the truth come out
// separated in at least two of three sets.
static void plan_separates_alternatives(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  int tried = 0, separated = 0;
  for (uint64_t seed = 1; seed <= 80 && tried < 3; ++seed) {
    const MadeSet m = make_set(sc, {"single", {"mpa_bias"}, {150}, seed});
    const Diagnosis d = run(sc, as_read(sc, m.rows));
    const size_t alts = d.verdict.confused_with.size();
    if (alts < 2 || d.verdict.effect == "mpa_bias" || !d.next.separates_all) continue;
    ++tried;
    assert_int_equal(d.next.between.size(), alts * (alts - 1) / 2);
    for (const auto& b : d.next.between) assert_true(b.expected_delta_bic >= kPlanBic);
    std::mt19937_64 rng(seed);
    std::vector<ObsRow> more = m.rows;
    for (const PlanStep& step : d.next.plan)
      for (auto& r : further_rows(sc, m.truth, step, more, rng)) more.push_back(r);
    const Diagnosis d2 = run(sc, as_read(sc, more));
    const auto& g = d.next.group;
    bool apart = std::find(g.begin(), g.end(), d2.verdict.effect) != g.end();
    for (const auto& c : d2.verdict.confused_with)
      apart = apart && std::find(g.begin(), g.end(), c) == g.end();
    separated += apart;
  }
  assert_int_equal(tried, 3);
  assert_true(separated >= 2);
}

// Band nodes: each probe's three nodes are a quadrature of its 0.1-wide fuel
// band, the rows a plan asks for there being drawn uniformly across it: the
// weights sum to 1, the weighted mean fuel is the band's centre and the
// weighted mean square of the offset is the uniform band's variance,
// 0.1^2 / 12. Without band nodes a probe stands for itself alone.
static void probe_band_nodes(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  FitData d;
  d.sc = &sc;
  std::mt19937_64 rng(8);
  for (const ObsRow& r : random_rows(sc, 6, StateDraw{}, rng)) d.states.push_back(r.state);
  Domain dom;
  dom.fuel_lo = 0.4;
  dom.fuel_hi = 0.6;
  const Point nominal;
  for (bool band : {false, true}) {
    const ProbeSet P = make_probes(d, dom, nominal, {"mpa_bias"}, 1e-5, band);
    assert_true(P.probes.size() >= 10);
    for (size_t i = 0; i < P.probes.size(); ++i) {
      const Probe& p = P.probes[i];
      if (!band) {
        assert_int_equal(p.nodes.size(), 1);
        assert_int_equal(p.nodes[0], i);
        continue;
      }
      assert_int_equal(p.nodes.size(), 3);
      double w = 0, mean = 0, var = 0;
      for (size_t j = 0; j < 3; ++j) {
        const double off = P.data->states[p.nodes[j]].fuel - p.state.fuel;
        w += p.weights[j];
        mean += p.weights[j] * off;
        var += p.weights[j] * off * off;
      }
      assert_near(w, 1, 1e-12);
      assert_near(mean, 0, 1e-12);
      assert_near(var, 0.01 / 12, 1e-12);
    }
  }
}

// A tank asymmetry fitted in a 0.05-wide band: used at other fuels the
// correction is uncertain beyond the noise floor, and the report says so.
static void domain_warning(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  std::mt19937_64 rng(6);
  StateDraw draw;
  draw.fuel_lo = 0.45;
  draw.fuel_hi = 0.50;
  draw.p_broken = 0.15;
  std::vector<ObsRow> rows = random_rows(sc, 40, draw, rng);
  synth_rows(sc, {{"fuel_asymmetry", {0.3, -0.2, 0.1, -0.2}}}, rows, 0.001, rng);
  DiagnoseOptions o;
  o.threads = 2;
  o.effects = {"fuel_asymmetry"};
  const Diagnosis d = diagnose(sc, as_read(sc, rows), o);
  assert_string_equal(d.verdict.effect.c_str(), "fuel_asymmetry");
  assert_false(d.domain.warnings.empty());
  int outside_bad = 0, inside = 0;
  for (const auto& p : d.domain.probes) {
    if (p.observed)
      ++inside;
    else
      outside_bad += p.unconstrained || p.sigma_pred_deg > d.noise_floor_deg;
  }
  assert_true(inside > 0 && outside_bad > 0);
}

// A step of (5e-5, 0) rad at t = 19.5 in noise-free residuals: the change
// point is exactly there; no step: nothing found.
static void time_axis_step(void** state) {
  (void)state;
  std::vector<double> t;
  std::vector<bool> has;
  std::vector<Vector2d> r, flat;
  std::vector<Eigen::Matrix2d> W;
  const double s = 1.7e-5;
  for (int i = 0; i < 40; ++i) {
    t.push_back(i);
    has.push_back(true);
    r.push_back(i >= 20 ? Vector2d(5e-5, 0) : Vector2d::Zero());
    flat.push_back(Vector2d(1e-6, -2e-6));
    W.push_back(Eigen::Matrix2d::Identity() / (s * s));
  }
  const TimeAxis a = time_axis(t, has, false, r, W);
  assert_true(a.step.found);
  assert_near(a.step.epoch, 19.5, 0);
  assert_near(a.step.epoch_lo, 19, 0);
  assert_near(a.step.epoch_hi, 20, 0);
  assert_near(a.step.shift_deg.x(), 5e-5 * 180 / M_PI, 1e-15);
  assert_true(a.step.p_value < 1e-6);
  const TimeAxis b = time_axis(t, has, false, flat, W);
  assert_true(b.step.p_value > 0.5 && b.trend_p > 0.5);
}

static void hidden_gap(void** state) {
  (void)state;
  for (double dof : {20.0, 120.0, 1000.0}) {
    const double x = dof + 3 * std::sqrt(2 * dof);
    const double lam = hidden_gap_95(x, dof);
    assert_near((x - dof - lam) / std::sqrt(2 * (dof + 2 * lam)), -1.645, 1e-6);
  }
  assert_near(hidden_gap_95(1.0, 120.0), 0.0, 0.0);  // far below the noise: nothing can hide
}

static void time_text(void** state) {
  (void)state;
  assert_string_equal(format_time(1772366400.0, true).c_str(), "2026-03-01T12:00:00Z");
  double t = 0;
  bool iso = false;
  assert_true(parse_time_tag("2026-03-01T12:00:00Z", &t, &iso) && iso);
  assert_near(t, 1772366400.0, 0);
  assert_true(parse_time_tag("1e-310", &t, &iso) && !iso);
  assert_false(parse_time_tag("2026-13-01", &t, &iso));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(epoch_step),
      cmocka_unit_test(density_gradient),
      cmocka_unit_test(other_spacecraft),
      cmocka_unit_test(plan_separates),
      cmocka_unit_test(plan_separates_alternatives),
      cmocka_unit_test(probe_band_nodes),
      cmocka_unit_test(domain_warning),
      cmocka_unit_test(time_axis_step),
      cmocka_unit_test(hidden_gap),
      cmocka_unit_test(time_text),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
