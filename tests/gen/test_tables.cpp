// Tables against the generator: the shipped tables regenerate byte for
// byte, and the C library's evaluation of them agrees with the full model
// within the error budget at break locations between the knots and on both
// sides of every knot and part boundary -- for the shipped spacecraft, the
// four test spacecraft and two extreme ones made here (8 booms of 250 m on
// 5000 kg, 2 booms of 5 m on 20 kg), where `gen` refines its knots until
// the goals hold.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

#include "boomtab.h"
#include "tables/budget.hpp"
#include "tables/build_table.hpp"
#include "tables/table_file.hpp"
#include "tables/table_write.hpp"

#include "bt_test.h"

using namespace boomtab;

static std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

static GenReport g_report;

// The options of `make tables`: with the compact pair grids.
static GenOptions shipped_options() {
  GenOptions o;
  o.compact_pairs = true;
  return o;
}

static const TableImage& image() {
  static const TableImage img =
      build_table(default_spacecraft(), 0.3, shipped_options(), &g_report);
  return img;
}

static void test_shipped_table_regenerates_identically(void**) {
  const std::vector<uint8_t> fresh = table_bytes(image());
  const std::vector<uint8_t> again =
      table_bytes(build_table(default_spacecraft(), 0.3, shipped_options()));
  assert_true(fresh == again);  // deterministic
  const std::vector<uint8_t> shipped = read_file("tables/mms-like-f0.30.btab");
  assert_int_equal(shipped.size(), fresh.size());
  assert_true(shipped == fresh);  // tables/ is current with the model
}

static void test_budget_within_goals(void**) {
  const ErrorBudget& b = image().budget;
  print_message("budget: tilt %.2e deg, cm %.2e m, inertia %.2e rel over %u samples, %.2f s\n",
                b.tilt_deg, b.cm_m, b.inertia_rel, b.samples, g_report.seconds);
  assert_true(g_report.met());
  assert_true(b.tilt_deg <= 3e-4);
  assert_true(b.cm_m <= 1e-6);
  assert_true(b.inertia_rel <= 1e-6);
  // >= 10 points per interval plus 1 um and 1 mm inside each end, both modes.
  assert_true(b.samples >= (10 + 2) * 4 * 2 * (image().booms[0].knots_m.size() - 1));
  for (int k : g_report.knots_added) assert_int_equal(k, 0);  // the default needs no refinement
  size_t single = 0;
  for (const BoomSection& s : image().booms)
    single += boom_section_bytes(s.knots_m.size(), s.part_ends_m.size());
  print_message("single-break sections %zu bytes (goal 16384)\n", single);
  assert_true(single <= 16384);
}

// Every interval is checked inside and 1 um and 1 mm from either end (where
// those lie inside it), so that each knot is checked on both sides.
static void test_check_points(void**) {
  const std::vector<double> x = interval_check_points(10.0, 20.0, 10);
  assert_int_equal(x.size(), 14);
  for (double want : {10.0 + 1e-6, 10.001, 20.0 - 1e-6, 19.999})
    assert_true(std::find_if(x.begin(), x.end(),
                             [&](double v) { return std::fabs(v - want) < 1e-12; }) != x.end());
  for (double v : x) assert_true(v > 10.0 && v < 20.0);
  // A doubled knot 10 um apart: the 1 um points only.
  const std::vector<double> y = interval_check_points(0.0, 1e-5, 10);
  assert_int_equal(y.size(), 12);
  const std::vector<double> all = check_points({0.0, 1.0, 1.00001, 3.0}, 10);
  assert_true(std::is_sorted(all.begin(), all.end()));
  assert_true(std::count(all.begin(), all.end(), 1.0) == 1);
}

// The library (bt_eval, the flight path) against the full model at a random
// point inside every knot interval and 1 um and 1 mm on both sides of every
// knot (part boundaries are knots), both modes, every boom.
struct Worst {
  double tilt = 0, cm = 0, inertia = 0;
  double x_tilt = 0, x_cm = 0, x_inertia = 0;
  int points = 0;
};

static Worst library_vs_model(const Spacecraft& sc, double fuel, const TableImage& img) {
  const std::vector<uint8_t> bytes = table_bytes(img);
  bt_table t;
  assert_int_equal(bt_table_load(&t, bytes.data(), bytes.size()), BT_OK);
  SolveOptions o;
  o.tol_rad = 1e-12;
  const double jscale = solve(sc, intact_state(sc, fuel), o).inertia.cwiseAbs().maxCoeff();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  Worst w;
  for (size_t k = 0; k < sc.booms.size(); ++k) {
    const std::vector<double>& kn = img.booms[k].knots_m;
    const double L = sc.booms[k].parts.length();
    std::vector<double> xs;
    for (size_t i = 0; i + 1 < kn.size(); ++i) xs.push_back(kn[i] + (kn[i + 1] - kn[i]) * u(rng));
    for (double x0 : kn)
      for (double d : {-1e-3, -1e-6, 1e-6, 1e-3})
        if (x0 + d > 0 && x0 + d < L) xs.push_back(x0 + d);
    for (int m = 0; m < 2; ++m)
      for (double x : xs) {
        State st = intact_state(sc, fuel);
        st.booms[k] = {x / L, m ? BoomMode::Undeployed : BoomMode::Severed};
        const MassProps mp = solve(sc, st, o);
        const Tilt tl = tilt_angles(sc, mp.mpa, int(k));
        bt_state s;
        bt_state_init(&s, uint32_t(sc.booms.size()));
        s.ref_boom = uint32_t(k);
        s.boom[k].fraction = x / L;
        s.boom[k].mode = m ? BT_MODE_UNDEPLOYED : BT_MODE_SEVERED;
        bt_eval_result r;
        assert_int_equal(bt_eval(&t, &s, &r), BT_OK);
        const double et =
            std::max(std::fabs(r.phi1_deg - tl.phi1_deg), std::fabs(r.phi2_deg - tl.phi2_deg));
        double ec = 0, ej = 0;
        for (int c = 0; c < 3; ++c) ec += std::pow(r.cm_m[c] - mp.cm[c], 2);
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            ej = std::max(ej, std::fabs(r.inertia[a][b] - mp.inertia(a, b)) / jscale);
        if (et > w.tilt) w.tilt = et, w.x_tilt = x;
        if (std::sqrt(ec) > w.cm) w.cm = std::sqrt(ec), w.x_cm = x;
        if (ej > w.inertia) w.inertia = ej, w.x_inertia = x;
        w.points++;
      }
  }
  return w;
}

static Spacecraft test_spacecraft(const std::string& name) {
  return load_spacecraft("tests/data/spacecraft/" + name + ".json");
}

// Two extremes of the "reasonable" range, made here.
static Spacecraft extreme_big() {
  std::string booms;
  for (int k = 0; k < 8; ++k) {
    const double a = k * M_PI / 4, c = std::cos(a), s = std::sin(a);
    char b[900];
    std::snprintf(
        b, sizeof b,
        "%s{\"attachment_m\": [%.6f, %.6f, 2.0], \"spool_m\": [%.6f, %.6f, 2.0], \"parts\": ["
        "{\"kind\": \"rod\", \"length_m\": 247.7, \"linear_density_kg_per_m\": 0.008},"
        "{\"kind\": \"cylinder\", \"length_m\": 0.15, \"radius_m\": 0.03, \"mass_kg\": 0.5},"
        "{\"kind\": \"rod\", \"length_m\": 2.0, \"linear_density_kg_per_m\": 0.0003},"
        "{\"kind\": \"sphere\", \"diameter_m\": 0.15, \"mass_kg\": 0.6}]}",
        k ? ", " : "", 2.5 * c, 2.5 * s, 2.0 * c, 2.0 * s);
    booms += b;
  }
  return spacecraft_from_json_text(
      "{\"format\": \"boomtab.spacecraft/1\", \"name\": \"big-eight\", \"body\": "
      "{\"dry_mass_kg\": 5000.0, \"dry_cm_m\": [0.004, -0.003, 1.2], \"dry_inertia_kgm2\": "
      "[[9000, 30, 5], [30, 9500, -4], [5, -4, 12000]]}, \"tanks\": [{\"position_m\": [1.0, 0, "
      "1.0], "
      "\"capacity_kg\": 600, \"radius_m\": 0.5}, {\"position_m\": [-1.0, 0, 1.0], \"capacity_kg\": "
      "600, \"radius_m\": 0.5}], \"booms\": [" +
          booms + "]}",
      "extreme_big");
}

static Spacecraft extreme_tiny() {
  return spacecraft_from_json_text(
      "{\"format\": \"boomtab.spacecraft/1\", \"name\": \"tiny-two\", \"body\": "
      "{\"dry_mass_kg\": 20.0, \"dry_cm_m\": [0.002, 0.001, 0.15], \"dry_inertia_kgm2\": "
      "[[0.9, 0.01, 0], [0.01, 1.0, 0], [0, 0, 1.4]]}, \"tanks\": [{\"position_m\": [0.05, 0.02, "
      "0.1], \"capacity_kg\": 1.5, \"radius_m\": 0.06}], \"booms\": ["
      "{\"attachment_m\": [0.15, 0, 0.2], \"spool_m\": [0.1, 0, 0.2], \"parts\": [{\"kind\": "
      "\"rod\", \"length_m\": 4.9, \"linear_density_kg_per_m\": 0.002}, {\"kind\": \"sphere\", "
      "\"diameter_m\": 0.1, \"mass_kg\": 0.1}]}, {\"attachment_m\": [-0.15, 0.01, 0.2], "
      "\"spool_m\": [-0.1, 0.01, 0.2], \"parts\": [{\"kind\": \"rod\", \"length_m\": 4.9, "
      "\"linear_density_kg_per_m\": 0.002}, {\"kind\": \"sphere\", \"diameter_m\": 0.1, "
      "\"mass_kg\": 0.1}]}]}",
      "extreme_tiny");
}

// `gen` meets every goal on any reasonable spacecraft, refining where
// needed, and the library agrees with the model within the goals at the
// points the generator's check does not choose itself.
static void test_budgets_on_other_spacecraft(void**) {
  std::vector<Spacecraft> all;
  for (const char* n : {"themis-like", "cluster-like", "hexa-long", "duo-short"})
    all.push_back(test_spacecraft(n));
  all.push_back(extreme_big());
  all.push_back(extreme_tiny());
  for (const Spacecraft& sc : all) {
    GenReport rep;
    const TableImage img = build_table(sc, 0.3, GenOptions{}, &rep);
    int added = 0;
    for (int k : rep.knots_added) added += k;
    const Worst w = library_vs_model(sc, 0.3, img);
    print_message(
        "%-12s gen: tilt %.2e deg, cm %.2e m, inertia %.2e rel, %d knots added, %.2f s; "
        "library vs model on %d points: tilt %.2e deg (X %.6f), cm %.2e m (X %.6f), inertia "
        "%.2e (X %.6f)\n",
        sc.name.c_str(), rep.budget.tilt_deg, rep.budget.cm_m, rep.budget.inertia_rel, added,
        rep.seconds, w.points, w.tilt, w.x_tilt, w.cm, w.x_cm, w.inertia, w.x_inertia);
    for (const auto& m : rep.misses) print_message("  missed: %s\n", m.c_str());
    assert_true(rep.met());
    assert_true(w.tilt <= 3e-4);
    assert_true(w.cm <= 1e-6);
    assert_true(w.inertia <= 1e-6);
  }
}

// Where the goals cannot be met within the size cap, the report names the
// quantity, the boom, the mode and X.
static void test_missed_budget_is_named(void**) {
  GenOptions o;
  o.max_knots = 14;  // the first knot vector of THEMIS-like's 25 m booms has 13 knots
  GenReport rep;
  build_table(test_spacecraft("themis-like"), 0.3, o, &rep);
  assert_false(rep.met());
  for (const auto& m : rep.misses) print_message("missed: %s\n", m.c_str());
  const std::string& m = rep.misses.front();
  assert_true(m.find("goal") != std::string::npos);
  assert_true(m.find("boom ") != std::string::npos);
  assert_true(m.find("severed") != std::string::npos || m.find("undeployed") != std::string::npos);
  assert_true(m.find("X = ") != std::string::npos);
  GenOptions bad;
  bad.knots_sphere = -1;
  bool threw = false;
  try {
    build_table(default_spacecraft(), 0.3, bad);
  } catch (const InputError&) {
    threw = true;
  }
  assert_true(threw);
}

static void test_library_matches_model_between_knots(void**) {
  const Spacecraft sc = default_spacecraft();
  const std::vector<uint8_t> bytes = table_bytes(image());
  bt_table t;
  assert_int_equal(bt_table_load(&t, bytes.data(), bytes.size()), BT_OK);
  std::mt19937_64 rng(3);
  SolveOptions o;
  o.tol_rad = 1e-12;
  double worst_tilt = 0, worst_cm = 0, worst_j = 0;
  for (int k = 0; k < 4; ++k) {
    const std::vector<double>& kn = image().booms[k].knots_m;
    for (int m = 0; m < 2; ++m) {
      for (size_t i = 0; i + 1 < kn.size(); ++i) {
        std::uniform_real_distribution<double> u(0.05, 0.95);  // strictly between knots
        const double x = kn[i] + (kn[i + 1] - kn[i]) * u(rng);
        State st = intact_state(sc, 0.3);
        st.booms[k].fraction = x / sc.booms[k].parts.length();
        st.booms[k].mode = m ? BoomMode::Undeployed : BoomMode::Severed;
        const MassProps mp = solve(sc, st, o);
        const Tilt tl = tilt_angles(sc, mp.mpa, k);
        bt_state s;
        bt_state_init(&s, 4);
        s.ref_boom = (uint32_t)k;
        s.boom[k].fraction = st.booms[k].fraction;
        s.boom[k].mode = m ? BT_MODE_UNDEPLOYED : BT_MODE_SEVERED;
        bt_eval_result r;
        assert_int_equal(bt_eval(&t, &s, &r), BT_OK);
        worst_tilt = std::max(
            {worst_tilt, std::fabs(r.phi1_deg - tl.phi1_deg), std::fabs(r.phi2_deg - tl.phi2_deg)});
        for (int c = 0; c < 3; ++c) worst_cm = std::max(worst_cm, std::fabs(r.cm_m[c] - mp.cm[c]));
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            worst_j = std::max(worst_j, std::fabs(r.inertia[a][b] - mp.inertia(a, b)) /
                                            mp.inertia.cwiseAbs().maxCoeff());
      }
    }
  }
  print_message("library vs model between knots: tilt %.2e deg, cm %.2e m, inertia %.2e rel\n",
                worst_tilt, worst_cm, worst_j);
  assert_true(worst_tilt <= 3e-4);
  assert_true(worst_cm <= 1e-6);
  assert_true(worst_j <= 1e-6);
}

// The paper's Eq. 35 numbers: about 6 m near the attachment, about 50 cm
// at the midpoint, 20-30 cm near the tip (MPA 3-sigma 0.003 deg, Delta PHI
// 0.006 deg), here through the library's inverse on the shipped table.
static void test_inverse_reproduces_paper_uncertainties(void**) {
  const std::vector<uint8_t> bytes = read_file("tables/mms-like-f0.30.btab");
  bt_table t;
  assert_int_equal(bt_table_load(&t, bytes.data(), bytes.size()), BT_OK);
  const double sigma_phi = 2 * 0.003 / 3 * M_PI / 180;  // 1-sigma of PHI
  struct Case {
    double x, lo, hi;
  } cases[] = {{1.0, 3.0, 12.0}, {29.45, 0.35, 0.65}, {56.0, 0.18, 0.32}};
  for (const Case& c : cases) {
    double phi = 0, dphi = 0;
    assert_int_equal(bt_curve_eval(&t, 0, BT_MODE_SEVERED, BT_Q_PHI, c.x, &phi, &dphi), BT_OK);
    bt_invert_result r;
    assert_int_equal(bt_invert(&t, 0, BT_MODE_SEVERED, phi, sigma_phi, &r), BT_OK);
    assert_near(r.x_m, c.x, 1e-6);
    print_message("break at %5.2f m: Eq. 35 3-sigma %.3f m, exact interval [%.3f, %.3f] m\n", c.x,
                  r.dx_3sigma_m, r.interval_m[0], r.interval_m[1]);
    assert_in_range((long)(1000 * r.dx_3sigma_m), (long)(1000 * c.lo), (long)(1000 * c.hi));
    assert_true(r.interval_m[0] <= c.x && c.x <= r.interval_m[1]);
  }
}

// Two booms shortened at once: the optional pair section, through the
// library, against the full model at random points inside the grid cells.
static void test_pair_section(void**) {
  const Spacecraft sc = default_spacecraft();
  GenOptions opt;
  opt.pairs = true;
  const TableImage img = build_table(sc, 0.3, opt);
  assert_int_equal(img.pairs.size(), 6);
  print_message("pair budget: %.2e deg\n", img.budget.pair_tilt_deg);
  assert_true(img.budget.pair_tilt_deg <= 1e-3);
  const std::vector<uint8_t> bytes = table_bytes(img);
  bt_table t;
  assert_int_equal(bt_table_load(&t, bytes.data(), bytes.size()), BT_OK);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  for (int n = 0; n < 120; ++n) {
    const int i = n % 4, j = (i + 1 + (n / 4) % 3) % 4;
    State st = intact_state(sc, 0.3);
    st.booms[i].fraction = u(rng);
    st.booms[j].fraction = u(rng);
    const MassProps mp = solve(sc, st);
    bt_state s;
    bt_state_init(&s, 4);
    s.boom[i].fraction = st.booms[i].fraction;
    s.boom[j].fraction = st.booms[j].fraction;
    bt_eval_result r;
    assert_int_equal(bt_eval(&t, &s, &r), BT_OK);
    worst =
        std::max(worst, angle_between(Vector3d(r.mpa[0], r.mpa[1], r.mpa[2]), mp.mpa) * 180 / M_PI);
  }
  print_message("two booms shortened, library vs model: worst MPA error %.2e deg\n", worst);
  assert_true(worst <= 1e-3);
}

// A spacecraft's tables in a directory: exactly the names table_stem gives,
// whatever the fuels, sorted by fuel; everything else is left alone.
// The shipped table's compact pair grids (every pair, both modes) through
// the library's bt_pair_tilt against the full model, at points the
// generator did not check: random inside the boom, and 0.5 um and 0.5 mm
// on both sides of every part boundary of either boom.
static void test_compact_pairs_shipped(void**) {
  const Spacecraft sc = default_spacecraft();
  const std::vector<uint8_t> bytes = read_file("tables/mms-like-f0.30.btab");
  bt_table t;
  assert_int_equal(bt_table_load(&t, bytes.data(), bytes.size()), BT_OK);
  assert_int_equal(t.compact_count, 24);
  assert_true(bytes.size() <= 65536);
  assert_true(t.budget.pair_tilt_deg <= 5e-4);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(0, 1);
  double worst = 0;
  int n = 0;
  for (uint32_t c = 0; c < t.compact_count; ++c) {
    const bt_compact_view& v = t.compact[c];
    const int bi = v.boom_i, bj = v.boom_j;
    std::vector<double> xi, xj;
    for (int k = 0; k < 6; ++k) {
      xi.push_back(u(rng) * sc.booms[bi].parts.length());
      xj.push_back(u(rng) * sc.booms[bj].parts.length());
    }
    for (double b : sc.booms[bi].parts.boundaries())
      for (double d : {-5e-4, -5e-7, 5e-7, 5e-4})
        if (b + d > 0 && b + d < sc.booms[bi].parts.length()) xi.push_back(b + d);
    for (size_t k = 0; k < xi.size(); ++k) {
      const double a = xi[k], b = xj[k % xj.size()];
      State st = intact_state(sc, 0.3);
      st.booms[bi] = {a / sc.booms[bi].parts.length(),
                      v.mode_i ? BoomMode::Undeployed : BoomMode::Severed};
      st.booms[bj] = {b / sc.booms[bj].parts.length(),
                      v.mode_j ? BoomMode::Undeployed : BoomMode::Severed};
      SolveOptions so;
      so.tol_rad = 1e-11;
      const MassProps mp = solve(sc, st, so);
      double tilt[2];
      assert_int_equal(bt_pair_tilt(&t, bi, v.mode_i, a, bj, v.mode_j, b, tilt), BT_OK);
      const Vector3d m(tilt[0], tilt[1], 1);
      worst = std::max(worst, angle_between(m, mp.mpa) * 180 / M_PI);
      ++n;
    }
  }
  print_message("compact pairs: %zu B table, worst tilt %.2e deg at %d new points (goal 5e-4)\n",
                bytes.size(), worst, n);
  assert_true(worst <= 5e-4);
}

static void test_fuel_table_paths(void**) {
  namespace fs = std::filesystem;
  char tmpl[] = "/tmp/bt_tables_XXXXXX";
  assert_non_null(mkdtemp(tmpl));
  const fs::path dir = tmpl;
  for (const char* f : {"sc-f0.50.btab", "sc-f0.05.btab", "sc-f1.00.btab", "sc-f0.00.btab",
                        "other-f0.30.btab", "sc-f0.3.btab", "sc-f1.50.btab", "sc-f0.30.btab.bak",
                        "sc-fx.btab", "sc-f-0.10.btab", "xsc-f0.40.btab"})
    std::ofstream(dir / f) << "x";
  fs::create_directory(dir / "sc-f0.20.btab");  // a directory, not a table
  const std::vector<std::string> got = fuel_table_paths(dir.string(), "sc");
  const std::vector<std::string> want = {"sc-f0.00.btab", "sc-f0.05.btab", "sc-f0.50.btab",
                                         "sc-f1.00.btab"};
  assert_int_equal(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i)
    assert_string_equal(got[i].c_str(), (dir / want[i]).string().c_str());
  assert_int_equal(fuel_table_paths((dir / "missing").string(), "sc").size(), 0);
  fs::remove_all(dir);
  // The shipped set: fuel 0.0 to 1.0 in steps of 0.1.
  const std::vector<std::string> shipped = fuel_table_paths("tables", default_spacecraft().name);
  assert_int_equal(shipped.size(), 11);
  assert_string_equal(shipped.front().c_str(), "tables/mms-like-f0.00.btab");
  assert_string_equal(shipped.back().c_str(), "tables/mms-like-f1.00.btab");
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_shipped_table_regenerates_identically),
      cmocka_unit_test(test_budget_within_goals),
      cmocka_unit_test(test_check_points),
      cmocka_unit_test(test_budgets_on_other_spacecraft),
      cmocka_unit_test(test_missed_budget_is_named),
      cmocka_unit_test(test_library_matches_model_between_knots),
      cmocka_unit_test(test_inverse_reproduces_paper_uncertainties),
      cmocka_unit_test(test_pair_section),
      cmocka_unit_test(test_compact_pairs_shipped),
      cmocka_unit_test(test_fuel_table_paths),
  };
  return cmocka_run_group_tests_name("tables", tests, NULL, NULL);
}
