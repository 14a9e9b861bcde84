// synth -> obs text -> reader -> diagnose round trips: each effect of the
// vocabulary at a large magnitude is found exactly, with its parameters,
// and explained (or, where the set's single-effect table names effects the
// data cannot tell from it, one of that group is, explained); pure noise gives `none`; the report
// has the format's keys, the provenance and every row. Expectations come from the model, not
// numbers.
#include <cmath>
#include <string>

#include "diagnose/diagnose.hpp"
#include "diagnose/report.hpp"
#include "diagnose/stats.hpp"
#include "diagnose/synth.hpp"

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

static ObsSet make_obs(const std::vector<Effect>& truth, uint64_t seed, int n = 30) {
  const Spacecraft sc = default_spacecraft();
  std::mt19937_64 rng(seed);
  StateDraw d;
  d.p_broken = 0.6;
  d.p_tip_cut = 0.5;
  std::vector<ObsRow> rows = random_rows(sc, n, d, rng);
  synth_rows(sc, truth, rows, 0.001, rng);
  return read_obs_text(write_obs_text(rows, sc.booms.size()), "roundtrip.csv", sc.booms.size());
}

static Diagnosis run(const std::vector<Effect>& truth, uint64_t seed) {
  DiagnoseOptions opt;
  opt.threads = 2;
  return diagnose(default_spacecraft(), make_obs(truth, seed), opt);
}

// Effects the data of this set cannot tell from the truth: those the
// single-effect table reports confused with it.
static std::vector<std::string> confused_alone(const Diagnosis& d, const std::string& name) {
  for (const auto& e : d.effects)
    if (e.name == name) return e.confused_with;
  return {};
}

static void round_trip(const Effect& truth) {
  const Diagnosis d = run({truth}, 20240 + truth.name.size());
  const std::vector<std::string> alike = confused_alone(d, truth.name);
  if (!alike.empty()) {
    // Where the data cannot tell (on this body a product of inertia and a
    // sensor bias, say), the verdict must be one of the group, explained
    // and fitted down to the noise; which one is not the data's to say.
    bool in_group = d.verdict.effect == truth.name;
    for (const auto& a : alike) in_group = in_group || d.verdict.effect == a;
    if (!in_group || !d.verdict.explained) {
      print_error("%s: verdict %s\n", truth.name.c_str(), d.verdict.headline.c_str());
      fail();
    }
    assert_true(d.verdict.heldout_after_deg < 1.3 * d.noise_floor_deg * std::sqrt(2.0));
    return;
  }
  if (d.verdict.effect != truth.name || !d.verdict.explained) {
    print_error("%s: verdict %s\n%s", truth.name.c_str(), d.verdict.headline.c_str(),
                full_report(default_spacecraft(), d).c_str());
    fail();
  }
  assert_int_equal(d.added().size(), 0);
  assert_true(d.final_effects().size() == 1);
  double big = 0;
  for (double p : truth.params) big = std::fmax(big, std::fabs(p));
  for (size_t k = 0; k < truth.params.size(); ++k) {
    // Within 4 sigma of the fit covariance, or 3 % of the effect's size
    // (the covariance is a linearisation; it is tiny at large magnitude).
    const double tol = std::fmax(4 * d.final_sigma()[0][k], 0.03 * big);
    assert_near(d.final_effects()[0].params[k], truth.params[k], tol);
  }
  assert_true(d.verdict.heldout_after_deg < 1.3 * d.noise_floor_deg * std::sqrt(2.0));
  assert_string_equal(d.verdict.evidence.c_str(), "decisive");
}

static void fuel_asymmetry(void** s) {
  (void)s;
  round_trip({"fuel_asymmetry", {0.05, -0.02, -0.04, 0.01}});
}
static void body_cm_offset(void** s) {
  (void)s;
  round_trip({"body_cm_offset", {0.004, -0.003}});
}
static void body_products(void** s) {
  (void)s;
  round_trip({"body_products", {0.05, -0.04}});
}
static void mpa_bias(void** s) {
  (void)s;
  round_trip({"mpa_bias", {0.01, -0.006}});
}
static void boom_density_scale(void** s) {
  (void)s;
  round_trip({"boom_density_scale", {0.1}});
}
static void tip_mass_scale(void** s) {
  (void)s;
  round_trip({"tip_mass_scale", {0.15}});
}
static void attachment_height(void** s) {
  (void)s;
  round_trip({"attachment_height", {0.03}});
}
static void undeployed_on_spool(void** s) {
  (void)s;
  round_trip({"undeployed_on_spool", {}});
}
static void lumped_hardware(void** s) {
  (void)s;
  round_trip({"lumped_hardware", {}});
}

static void pure_noise(void** s) {
  (void)s;
  for (uint64_t seed : {7u, 8u}) {
    const Diagnosis d = run({}, seed);
    if (d.verdict.effect != "none" || !d.verdict.explained) {
      print_error("verdict %s on pure noise\n", d.verdict.headline.c_str());
      fail();
    }
    assert_int_equal(d.verdict.members.size(), 0);
    assert_string_equal(d.verdict.evidence.c_str(), "noise");
    for (const auto& e : d.effects) assert_false(e.beats_noise);
  }
}

// The formats README's keys (boomtab.diagnosis/1) are all still there in
// /2, with the provenance, the verdict's new keys and one entry per row.
static void report_shape(void** s) {
  (void)s;
  const Spacecraft sc = default_spacecraft();
  DiagnoseOptions opt;
  opt.threads = 2;
  opt.prov.tool_version = "boomtab test";
  opt.prov.inputs = {"in.csv"};
  const ObsSet obs = make_obs({{"body_cm_offset", {0.004, -0.003}}}, 5);
  const Diagnosis d = diagnose(sc, obs, opt);
  const nlohmann::json j = to_json(sc, d);
  assert_string_equal(j["format"].get<std::string>().c_str(), "boomtab.diagnosis/2");
  assert_string_equal(j["tool"]["version"].get<std::string>().c_str(), "boomtab test");
  assert_string_equal(j["spacecraft"]["name"].get<std::string>().c_str(), sc.name.c_str());
  assert_string_equal(j["spacecraft"]["hash"].get<std::string>().c_str(),
                      hex_hash(spacecraft_hash(sc)).c_str());
  assert_string_equal(j["inputs"][0].get<std::string>().c_str(), "in.csv");
  assert_int_equal(j["n_obs"].get<int>(), 30);
  for (const char* k : {"rms_deg", "chi2_per_dof", "by_regime", "time"})
    assert_true(j["gap"].contains(k));
  assert_true(j["effects"].size() == effect_names().size());  // the whole vocabulary and none
  for (const auto& e : j["effects"])
    for (const char* k : {"name", "params", "sigma", "delta_bic", "heldout_rms_before_deg",
                          "heldout_rms_after_deg", "shrink", "confused_with", "beats_noise"})
      assert_true(e.contains(k));
  for (size_t i = 1; i < j["effects"].size(); ++i)  // best first
    assert_true(j["effects"][i - 1]["delta_bic"].get<double>() <=
                j["effects"][i]["delta_bic"].get<double>());
  for (const char* k : {"effect", "evidence", "confused_with", "added", "explained", "gap_removed",
                        "headline", "remaining"})
    assert_true(j["verdict"].contains(k));
  assert_true(j["rows"].size() == obs.rows.size());
  for (size_t i = 0; i < obs.rows.size(); ++i) {
    const auto& r = j["rows"][i];
    assert_string_equal(r["id"].get<std::string>().c_str(), obs.rows[i].id.c_str());
    // before: the nominal residual, recomputed here from the row itself
    const Vector2d b =
        tangent_residual(predict_mpa(apply_effects(sc, {}), obs.rows[i].state), obs.rows[i].mpa) *
        180 / M_PI;
    assert_near(r["before_deg"][0].get<double>(), b.x(), 1e-9);
    assert_near(r["before_deg"][1].get<double>(), b.y(), 1e-9);
    assert_true(r.contains("after_deg") && r.contains("after_fit_deg"));
  }
  for (const char* k : {"fuel_range", "states", "probes", "warnings"})
    assert_true(j["domain"].contains(k));
}

static void options_checked(void** s) {
  (void)s;
  const Spacecraft sc = default_spacecraft();
  const ObsSet obs = make_obs({}, 3, 20);
  for (int folds : {1, 0, 21}) {
    DiagnoseOptions o;
    o.folds = folds;
    bool threw = false;
    try {
      diagnose(sc, obs, o);
    } catch (const InputError& e) {
      threw = std::string(e.what()).find("--folds") != std::string::npos;
    }
    assert_true(threw);
  }
  DiagnoseOptions o;
  o.threads = 0;
  bool threw = false;
  try {
    diagnose(sc, obs, o);
  } catch (const InputError&) {
    threw = true;
  }
  assert_true(threw);
  for (double a : {0.0, 1.0, -0.5, std::nan("")}) {
    DiagnoseOptions oa;
    oa.adequacy_alpha = a;
    bool refused = false;
    try {
      diagnose(sc, obs, oa);
    } catch (const InputError& e) {
      refused = std::string(e.what()).find("adequacy alpha") != std::string::npos;
    }
    assert_true(refused);
  }
}

// The adequacy tests have their own level: changing it changes whether the
// gap is explained, never what the selection chose, and a set flagged at a
// stricter level stays flagged at a looser one.
static void adequacy_alpha_apart(void** s) {
  (void)s;
  const Spacecraft sc = default_spacecraft();
  for (uint64_t seed : {3u, 4u, 5u}) {
    const ObsSet obs = make_obs({{"tip_mass_scale", {0.02}}}, seed);
    Diagnosis d[2];
    const double levels[2] = {0.01, 0.2};
    for (int k = 0; k < 2; ++k) {
      DiagnoseOptions o;
      o.threads = 2;
      o.adequacy_alpha = levels[k];
      d[k] = diagnose(sc, obs, o);
      assert_near(d[k].adequacy.alpha, levels[k], 0);
    }
    assert_string_equal(d[0].verdict.effect.c_str(), d[1].verdict.effect.c_str());
    assert_int_equal(d[0].verdict.members.size(), d[1].verdict.members.size());
    for (size_t m = 0; m < d[0].verdict.members.size(); ++m)
      for (size_t p = 0; p < d[0].verdict.members[m].fitted.params.size(); ++p)
        assert_near(d[0].verdict.members[m].fitted.params[p],
                    d[1].verdict.members[m].fitted.params[p], 0);
    assert_near(d[0].adequacy.heldout_chi2, d[1].adequacy.heldout_chi2, 0);
    if (!d[0].verdict.explained) assert_false(d[1].verdict.explained);
  }
}

// The tail probabilities against closed forms: chi2(2) is exp(-x/2),
// chi2(1) is erfc(sqrt(x/2)), chi2(4) is (1 + x/2) exp(-x/2).
static void tail_probabilities(void** state) {
  (void)state;
  const double xs[] = {1e-6, 0.5, 3.0, 11.83, 40.0, 200.0};
  for (double x : xs) {
    assert_rel_near(diag::chi2_sf(x, 2), std::exp(-x / 2), 1e-12, 1e-300);
    assert_rel_near(diag::chi2_sf(x, 1), std::erfc(std::sqrt(x / 2)), 1e-10, 1e-300);
    assert_rel_near(diag::chi2_sf(x, 4), (1 + x / 2) * std::exp(-x / 2), 1e-10, 1e-300);
  }
  assert_near(diag::chi2_sf(0.0, 3), 1.0, 0.0);
  assert_near(diag::chi2_sf(-1.0, 3), 1.0, 0.0);
  assert_near(diag::normal_sf(0.0), 0.5, 1e-15);
  assert_rel_near(diag::normal_sf(3.0), 1.3498980316300946e-3, 1e-12, 1e-300);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(fuel_asymmetry),       cmocka_unit_test(body_cm_offset),
      cmocka_unit_test(body_products),        cmocka_unit_test(mpa_bias),
      cmocka_unit_test(boom_density_scale),   cmocka_unit_test(tip_mass_scale),
      cmocka_unit_test(attachment_height),    cmocka_unit_test(undeployed_on_spool),
      cmocka_unit_test(lumped_hardware),      cmocka_unit_test(pure_noise),
      cmocka_unit_test(report_shape),         cmocka_unit_test(options_checked),
      cmocka_unit_test(adequacy_alpha_apart), cmocka_unit_test(tail_probabilities),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
