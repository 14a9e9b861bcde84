// Tables against the generator: the shipped tables regenerate byte for
// byte, and the C library's evaluation of them agrees with the full model
// within the error budget at break locations between the knots.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <vector>

#include "boomtab.h"
#include "tables/build_table.hpp"
#include "tables/table_file.hpp"
#include "tables/table_write.hpp"

#include "bt_test.h"

using namespace boomtab;

static std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(f), {});
}

static const TableImage& image() {
  static const TableImage img = build_table(default_spacecraft(), 0.3, GenOptions{});
  return img;
}

static void test_shipped_table_regenerates_identically(void**) {
  const std::vector<uint8_t> fresh = table_bytes(image());
  const std::vector<uint8_t> again =
      table_bytes(build_table(default_spacecraft(), 0.3, GenOptions{}));
  assert_true(fresh == again);  // deterministic
  const std::vector<uint8_t> shipped = read_file("tables/mms-like-f0.30.btab");
  assert_int_equal(shipped.size(), fresh.size());
  assert_true(shipped == fresh);  // tables/ is current with the model
}

static void test_budget_within_goals(void**) {
  const ErrorBudget& b = image().budget;
  print_message("budget: tilt %.2e deg, cm %.2e m, inertia %.2e rel over %u samples\n", b.tilt_deg,
                b.cm_m, b.inertia_rel, b.samples);
  assert_true(b.tilt_deg <= 3e-4);
  assert_true(b.cm_m <= 1e-6);
  assert_true(b.inertia_rel <= 1e-6);
  assert_true(b.samples >= 10 * 4 * 2 * (image().booms[0].knots_m.size() - 1));
  size_t single = 0;
  for (const BoomSection& s : image().booms)
    single += boom_section_bytes(s.knots_m.size(), s.part_ends_m.size());
  assert_true(single <= 16384);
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
      cmocka_unit_test(test_library_matches_model_between_knots),
      cmocka_unit_test(test_inverse_reproduces_paper_uncertainties),
      cmocka_unit_test(test_pair_section),
      cmocka_unit_test(test_fuel_table_paths),
  };
  return cmocka_run_group_tests_name("tables", tests, NULL, NULL);
}
