// Break location for any spacecraft (gen/locate): regions from each boom's
// own parts, the shift-consistency check, the checks of a table set (one
// spacecraft, distinct fuels, the spacecraft given, the fuel inside), the
// locate computation (fuel required, provenance, consistency flagged) and
// the single-boom Monte Carlo, whose failed trials count as failures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "boomtab.h"
#include "locate/consistency.hpp"
#include "locate/locate.hpp"
#include "locate/regions.hpp"
#include "locate/table_set.hpp"
#include "locate/validate_single.hpp"
#include "tables/build_table.hpp"
#include "tables/table_write.hpp"

#include "bt_test.h"

using namespace boomtab;

static const std::vector<std::string> kShipped = {
    "tables/mms-like-f0.20.btab", "tables/mms-like-f0.30.btab", "tables/mms-like-f0.40.btab"};

static Spacecraft themis() {
  return load_spacecraft("tests/data/spacecraft/themis-like.json");
}

// Throws, and the message holds every one of `parts`.
template <class F>
static bool refused(F f, std::vector<std::string> parts) {
  try {
    f();
  } catch (const std::exception& e) {
    const std::string m = e.what();
    for (const auto& p : parts)
      if (m.find(p) == std::string::npos) {
        print_message("message lacks '%s': %s\n", p.c_str(), m.c_str());
        return false;
      }
    return true;
  }
  return false;
}

static void regions_from_parts(void**) {
  const Spacecraft mms = default_spacecraft();
  const auto r = spacecraft_regions(mms);
  assert_int_equal(r.size(), 6);
  const char* names[6] = {"main wire, inner 3.5 %", "main wire", "main wire, outer 1.75 %",
                          "preamplifier",           "thin wire", "sphere"};
  for (int i = 0; i < 6; ++i) {
    assert_string_equal(r[i].name.c_str(), names[i]);
    assert_int_equal(r[i].booms.size(), 4);
    assert_true(r[i].tip == (i == 5));
  }
  const auto b = boom_regions(mms.booms[0].parts);
  assert_near(b[0].hi_m, 0.035 * 57.0, 1e-12);          // 1.995 m
  assert_near(b[2].lo_m, 57.0 - 0.0175 * 57.0, 1e-12);  // 56.0025 m
  assert_near(b[5].hi_m, mms.booms[0].parts.length(), 1e-12);
  // A wire and a sphere only: four regions, the sphere the tip.
  const auto t = spacecraft_regions(themis());
  assert_int_equal(t.size(), 4);
  assert_string_equal(t[3].name.c_str(), "sphere");
  assert_true(t[3].tip);
  const auto tb = boom_regions(themis().booms[2].parts);  // a 25 m boom
  assert_near(tb[1].hi_m, 24.9 * (1 - 0.0175), 1e-12);
}

static void shift_consistency(void**) {
  const double s2 = 2e-10, g0[2] = {0, 0};
  const double d[2] = {1e-3, 2e-3};
  // Along the prediction, with noise: consistent.
  const double s1[2] = {1.0e-3 + 1e-5, 2.0e-3 - 5e-6};
  ShiftCheck c = check_shift(s1, d, g0, s2, 0);
  assert_true(c.consistent);
  assert_true(c.chi2_across < 9);
  // Ten sigma across: chi2 100, inconsistent, and said so.
  const double n[2] = {-2.0 / std::sqrt(5.0), 1.0 / std::sqrt(5.0)}, k = 10 * std::sqrt(s2);
  const double s3[2] = {d[0] + k * n[0], d[1] + k * n[1]};
  c = check_shift(s3, d, g0, s2, 0);
  assert_near(c.chi2_across, 100.0, 1e-6);
  assert_false(c.consistent);
  assert_true(c.why(3).find("boom 3") != std::string::npos);
  // The fuel uncertainty across widens the noise: the same offset passes.
  const double g[2] = {n[0] * 1e-2, n[1] * 1e-2};
  assert_true(check_shift(s3, d, g, s2, 1e-4).consistent);
  // Against the prediction: points away.
  const double s4[2] = {-d[0], -d[1]};
  c = check_shift(s4, d, g0, s2, 0);
  assert_true(c.points_away);
  assert_false(c.consistent);
  // No predicted shift (a break at the tip): nothing to test against.
  const double z[2] = {0, 0};
  assert_true(check_shift(s1, z, g0, s2, 0).consistent);
}

static std::string write_temp(const std::vector<uint8_t>& b, const std::string& name) {
  const std::string p = "build/tests/gen/" + name;
  std::ofstream(p, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
  return p;
}

static void table_set_checks(void**) {
  Loaded L;
  load(L, kShipped);
  assert_near(L.fuel_min(), 0.2, 1e-12);
  assert_near(L.fuel_max(), 0.4, 1e-12);
  // The same fuel twice.
  assert_true(refused(
      [] {
        Loaded M;
        load(M, {kShipped[1], kShipped[1]});
      },
      {"fuel 0.3"}));
  // Another spacecraft's table in the set: both files named, both hashes.
  const Spacecraft th = themis();
  const std::string other =
      write_temp(table_bytes(build_table(th, 0.3, GenOptions{})), "themis-like-f0.30.btab");
  assert_true(refused(
      [&] {
        Loaded M;
        load(M, {kShipped[0], other});
      },
      {kShipped[0], other, "different spacecraft", "0x"}));
  // The spacecraft given must be the tables': both names and hashes.
  assert_true(refused([&] { require_spacecraft(L, th, "themis.json", "locate"); },
                      {"mms-like", "themis-like", "themis.json", "0x", "hash differs"}));
  require_spacecraft(L, default_spacecraft(), "the shipped default", "locate");
  // No extrapolation in fuel.
  assert_true(refused([&] { require_fuel_inside(L, 0.05, "--fuel", "locate"); },
                      {"--fuel", "0.05", "0.2", "0.4"}));
  require_fuel_inside(L, 0.25, "--fuel", "locate");
}

static Vector3d mpa_of(const Spacecraft& sc, double fuel, std::vector<std::pair<int, double>> f) {
  State st = intact_state(sc, fuel);
  for (const auto& b : f) st.booms[b.first].fraction = b.second;
  return solve(sc, st).mpa;
}

static void locate_fuel_provenance_consistency(void**) {
  Loaded L;
  load(L, kShipped);
  const Spacecraft sc = default_spacecraft();
  LocateRequest q;
  q.before = mpa_of(sc, 0.3, {});
  q.after = {mpa_of(sc, 0.3, {{3, 0.6}})};
  // Several fuel states and no fuel: refused, naming the option.
  assert_true(refused([&] { run_locate(L, nullptr, q); }, {"--fuel is required"}));
  q.fuel = 0.3;
  q.fuel_sigma = 0.01;
  LocateResult r = run_locate(L, nullptr, q);
  assert_near(r.fuel, 0.3, 0);
  assert_string_equal(r.fuel_source.c_str(), "--fuel");
  assert_string_equal(r.spacecraft_name.c_str(), "mms-like");
  assert_true(r.spacecraft_hash == spacecraft_hash(sc));
  assert_int_equal(r.table_files.size(), 3);
  assert_true(r.tool_version.find("boomtab") == 0);
  assert_int_equal(r.single.candidate[0].boom, 3);
  assert_true(r.consistent && r.checks[0].consistent);
  const nlohmann::json j = locate_json(r);
  assert_true(j["fuel"]["fraction"].get<double>() == 0.3);
  assert_true(j["provenance"]["spacecraft"]["hash"].get<std::string>().rfind("0x", 0) == 0);
  assert_true(locate_text(r).find("fuel          0.300") != std::string::npos);
  // One table: its own fuel, said so; another fuel with it is refused.
  Loaded one;
  load(one, {kShipped[1]});
  LocateRequest q1 = q;
  q1.fuel = NAN;
  r = run_locate(one, nullptr, q1);
  assert_string_equal(r.fuel_source.c_str(), "the one table's");
  q1.fuel = 0.35;
  assert_true(refused([&] { run_locate(one, nullptr, q1); }, {"--fuel", "one table"}));
  // Two booms 90 degrees apart: no single boom explains the shift; the
  // tables carry pair grids, so the library estimates the pair without the
  // model, and finds it.
  q.after = {mpa_of(sc, 0.3, {{0, 0.5}, {2, 0.7}})};
  r = run_locate(L, nullptr, q);
  assert_false(r.consistent && r.status == BT_OK);
  assert_true(r.two_boom_run);
  assert_true(r.two_boom_source.rfind("library", 0) == 0);
  assert_true(!r.pairs.empty() && r.pairs[0].h.first == 0 && r.pairs[0].h.second == 2);
  assert_true(r.two_boom_probability > 0.5);
  // A sequence on the same tables: the generator's search on the library's
  // tilts, without the model; boom 1 then boom 3 (ordered) is found.
  q.after = {mpa_of(sc, 0.3, {{0, 0.5}}), mpa_of(sc, 0.3, {{0, 0.5}, {2, 0.7}})};
  r = run_locate(L, nullptr, q);
  assert_true(r.sequence && r.two_boom_run);
  assert_true(r.two_boom_source.rfind("library tilts", 0) == 0);
  assert_true(!r.pairs.empty() && r.pairs[0].h.first == 0 && r.pairs[0].h.second == 2);
  const auto truth = std::find_if(r.pairs.begin(), r.pairs.end(), [](const PairResult& p) {
    return p.h.first == 0 && p.h.second == 2 && p.h.mode_first == BoomMode::Severed &&
           p.h.mode_second == BoomMode::Severed;
  });
  assert_true(truth != r.pairs.end() && truth->identifiable);
  assert_near(truth->x_m(0), 0.5 * sc.booms[0].parts.length(), 3 * truth->sigma_m(0));
  assert_near(truth->x_m(1), 0.7 * sc.booms[2].parts.length(), 3 * truth->sigma_m(1));
}

static void validation_counts_failures(void**) {
  Loaded L;
  load(L, kShipped);
  SingleValidationOptions o;
  o.trials = 60;
  o.noise_trials = 20;
  o.threads = 2;
  SingleValidation v = validate_single(default_spacecraft(), L, o);
  assert_int_equal(v.regions.size(), 6);
  int n = 0;
  for (const auto& r : v.regions) n += r.n;
  assert_int_equal(n, 60);
  assert_int_equal(v.all.failed, 0);
  assert_int_equal(v.noise_n, 20);
  // A noise so large the library refuses it: every trial fails, and fails
  // visibly (counted, the goals missed), nothing thrown past the study.
  o.sigma_rad = 1e160;
  v = validate_single(default_spacecraft(), L, o);
  assert_int_equal(v.all.failed, 60);
  assert_int_equal(v.noise_failed, 20);
  assert_int_equal(v.noise_false, 20);
  assert_false(v.met());
  // The truth must be the tables' spacecraft.
  assert_true(refused([&] { validate_single(themis(), L, SingleValidationOptions{}); },
                      {"themis-like", "mms-like"}));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(regions_from_parts),
      cmocka_unit_test(shift_consistency),
      cmocka_unit_test(table_set_checks),
      cmocka_unit_test(locate_fuel_provenance_consistency),
      cmocka_unit_test(validation_counts_failures),
  };
  return cmocka_run_group_tests_name("locate_any", tests, NULL, NULL);
}
