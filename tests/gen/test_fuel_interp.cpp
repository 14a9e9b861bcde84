// Fuel interpolation (lib/fuel.c) against the full model: the shipped tables
// tables/mms-like-f*.btab (all of them, found by tables/table_file's
// fuel_table_paths; fuel 0.0 .. 1.0, step 0.1) are loaded through the C
// library and bt_eval_fuel is compared to solve() at the fuel states halfway
// between neighbouring tables (0.05, 0.15, ..., 0.95), intact and with one
// boom shortened.  The error is split into the tables' own error (bt_eval at the
// table fuels against solve()) and what interpolation adds; linear
// interpolation between the two bracketing tables is measured alongside to
// show why the library uses the cubic stencil.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "boomtab.h"
#include "model/solver.hpp"
#include "tables/table_file.hpp"

#include "bt_test.h"

using namespace boomtab;

static constexpr double kDeg = 57.295779513082320876798154814105;

// The budget this test holds bt_eval_fuel to, on top of the tables' own
// error at the neighbouring table fuels (their stated fit budget).
static constexpr double kInterpMpaDeg = 0.0005;  // goal of the issue
static constexpr double kInterpCmM = 1e-5;
static constexpr double kInterpJRel = 1e-5;

struct Tables {
  std::vector<std::vector<unsigned char>> bytes;
  std::vector<bt_table> t;
  std::vector<const bt_table*> ptr;
};

static Tables* g_tables = nullptr;

// Loads every shipped table, sorted by fuel into T.t; T.ptr holds them in
// a shuffled order: bt_eval_fuel must not depend on the tables being sorted.
static bool load_all(Tables& T) {
  const std::vector<std::string> paths = fuel_table_paths("tables", "mms-like");
  if (paths.size() < 4) {
    std::fprintf(stderr, "only %zu tables in tables/ (run `make tables`)\n", paths.size());
    return false;
  }
  for (const std::string& path : paths) {
    std::ifstream in(path, std::ios::binary);
    T.bytes.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  T.t.resize(T.bytes.size());
  for (size_t i = 0; i < T.bytes.size(); i++) {
    const int rc = bt_table_load(&T.t[i], T.bytes[i].data(), T.bytes[i].size());
    if (rc != BT_OK) {
      std::fprintf(stderr, "%s: %s\n", paths[i].c_str(), bt_strerror(rc));
      return false;
    }
  }
  for (bt_table& t : T.t) T.ptr.push_back(&t);
  std::mt19937 rng(7);
  std::shuffle(T.ptr.begin(), T.ptr.end(), rng);
  return true;
}

static int setup(void** state) {
  (void)state;
  g_tables = new Tables;
  if (!load_all(*g_tables)) {
    delete g_tables;
    g_tables = nullptr;
    return -1;
  }
  return 0;
}
static int teardown(void** state) {
  (void)state;
  delete g_tables;
  g_tables = nullptr;
  return 0;
}

struct Case {
  int boom;
  double f;
  int mode;
};

static std::vector<Case> cases() {
  std::vector<Case> c = {{-1, 1.0, 0}};
  for (int b = 0; b < 4; b++)
    for (double f : {0.05, 0.2, 0.4, 0.6, 0.8, 0.95})
      for (int m = 0; m < 2; m++) c.push_back({b, f, m});
  return c;
}

struct Err {
  double mpa_deg = 0, cm_m = 0, j_rel = 0;
};

static Err compare(const bt_eval_result& r, const MassProps& mp) {
  Err e;
  double phi = 0;
  const double a[3] = {mp.mpa[0], mp.mpa[1], mp.mpa[2]};
  if (bt_phi_from_mpa(r.mpa, a, &phi) == BT_OK)
    e.mpa_deg = phi * kDeg;
  else
    e.mpa_deg = INFINITY;
  double jn = mp.inertia.norm();
  for (int i = 0; i < 3; i++) {
    e.cm_m = std::max(e.cm_m, std::fabs(r.cm_m[i] - mp.cm[i]));
    for (int j = 0; j < 3; j++)
      e.j_rel = std::max(e.j_rel, std::fabs(r.inertia[i][j] - mp.inertia(i, j)) / jn);
  }
  return e;
}

static void upd(Err& m, const Err& e) {
  m.mpa_deg = std::max(m.mpa_deg, e.mpa_deg);
  m.cm_m = std::max(m.cm_m, e.cm_m);
  m.j_rel = std::max(m.j_rel, e.j_rel);
}

static State model_state(const Spacecraft& sc, double fuel, const Case& c) {
  State st = intact_state(sc, fuel);
  if (c.boom >= 0) {
    st.booms[c.boom].fraction = c.f;
    st.booms[c.boom].mode = c.mode ? BoomMode::Undeployed : BoomMode::Severed;
  }
  return st;
}

static bt_state lib_state(const Case& c) {
  bt_state s;
  bt_state_init(&s, 4);
  if (c.boom >= 0) {
    s.boom[c.boom].fraction = c.f;
    s.boom[c.boom].mode = c.mode;
  }
  return s;
}

// Linear interpolation between the two bracketing tables, done here from
// bt_eval, only for the comparison.
static bt_eval_result linear(const Tables& T, size_t lo, double fuel, const bt_state& s) {
  const double w =
      (fuel - T.t[lo].fuel_fraction) / (T.t[lo + 1].fuel_fraction - T.t[lo].fuel_fraction);
  bt_eval_result a, b, r;
  assert_int_equal(bt_eval(&T.t[lo], &s, &a), BT_OK);
  assert_int_equal(bt_eval(&T.t[lo + 1], &s, &b), BT_OK);
  r = a;
  double tx = (1 - w) * a.mpa[0] / a.mpa[2] + w * b.mpa[0] / b.mpa[2];
  double ty = (1 - w) * a.mpa[1] / a.mpa[2] + w * b.mpa[1] / b.mpa[2];
  double n = std::sqrt(tx * tx + ty * ty + 1);
  r.mpa[0] = tx / n;
  r.mpa[1] = ty / n;
  r.mpa[2] = 1 / n;
  for (int i = 0; i < 3; i++) {
    r.cm_m[i] = (1 - w) * a.cm_m[i] + w * b.cm_m[i];
    for (int j = 0; j < 3; j++) r.inertia[i][j] = (1 - w) * a.inertia[i][j] + w * b.inertia[i][j];
  }
  return r;
}

static void fuel_interpolation_error(void** state) {
  (void)state;
  const Tables& T = *g_tables;
  const Spacecraft sc = default_spacecraft();
  const std::vector<Case> cs = cases();
  Err tab, cub, lin, excess;
  double worst_fuel = 0;
  const Case* worst = nullptr;
  // The tables' own error at every table fuel, per case: the floor any
  // interpolation between them stands on.
  std::vector<std::vector<Err>> own(T.t.size(), std::vector<Err>(cs.size()));
  for (size_t i = 0; i < T.t.size(); i++)
    for (size_t k = 0; k < cs.size(); k++) {
      bt_state s = lib_state(cs[k]);
      bt_eval_result r;
      assert_int_equal(bt_eval(&T.t[i], &s, &r), BT_OK);
      own[i][k] = compare(r, solve(sc, model_state(sc, T.t[i].fuel_fraction, cs[k])));
      upd(tab, own[i][k]);
    }
  for (size_t q = 1; q < T.t.size(); q++) {
    const double fuel = 0.5 * (T.t[q - 1].fuel_fraction + T.t[q].fuel_fraction);
    for (size_t k = 0; k < cs.size(); k++) {
      bt_state s = lib_state(cs[k]);
      bt_eval_result r;
      assert_int_equal(bt_eval_fuel(T.ptr.data(), unsigned(T.ptr.size()), fuel, &s, &r), BT_OK);
      const MassProps mp = solve(sc, model_state(sc, fuel, cs[k]));
      const Err e = compare(r, mp);
      upd(cub, e);
      upd(lin, compare(linear(T, q - 1, fuel, s), mp));
      // Interpolation's own share: the error beyond the worse of the two
      // bracketing tables' own errors for this state.
      const Err& a = own[q - 1][k];
      const Err& b = own[q][k];
      Err x;
      x.mpa_deg = e.mpa_deg - std::max(a.mpa_deg, b.mpa_deg);
      x.cm_m = e.cm_m - std::max(a.cm_m, b.cm_m);
      x.j_rel = e.j_rel - std::max(a.j_rel, b.j_rel);
      if (x.mpa_deg > excess.mpa_deg) {
        worst_fuel = fuel;
        worst = &cs[k];
      }
      upd(excess, x);
      const double phi1_ref = tilt_angles(sc, mp.mpa, 0).phi1_deg;
      assert_near(r.phi1_deg, phi1_ref, 0.01);
    }
  }
  std::printf("fuel interpolation, %zu states x %zu fuels (%.2f..%.2f), max over the grid:\n",
              cs.size(), T.t.size() - 1, 0.5 * (T.t[0].fuel_fraction + T.t[1].fuel_fraction),
              0.5 * (T.t[T.t.size() - 2].fuel_fraction + T.t.back().fuel_fraction));
  std::printf("  %-34s %12s %12s %12s\n", "", "MPA deg", "CM m", "J rel");
  std::printf("  %-34s %12.3e %12.3e %12.3e\n", "tables alone (at table fuels)", tab.mpa_deg,
              tab.cm_m, tab.j_rel);
  std::printf("  %-34s %12.3e %12.3e %12.3e\n", "bt_eval_fuel (cubic, 4 tables)", cub.mpa_deg,
              cub.cm_m, cub.j_rel);
  std::printf("  %-34s %12.3e %12.3e %12.3e\n", "linear between 2 tables", lin.mpa_deg, lin.cm_m,
              lin.j_rel);
  std::printf("  %-34s %12.3e %12.3e %12.3e\n", "cubic minus tables' own error", excess.mpa_deg,
              excess.cm_m, excess.j_rel);
  if (worst)
    std::printf("  largest added MPA error at fuel %.2f, boom %d f %.2f mode %d\n", worst_fuel,
                worst->boom + 1, worst->f, worst->mode);
  std::printf("  table budget (f%.2f): tilt %.3e deg, cm %.3e m, inertia %.3e rel\n",
              T.t[0].fuel_fraction, T.t[0].budget.tilt_deg, T.t[0].budget.cm_m,
              T.t[0].budget.inertia_rel);
  assert_true(excess.mpa_deg <= kInterpMpaDeg);
  assert_true(excess.cm_m <= kInterpCmM);
  assert_true(excess.j_rel <= kInterpJRel);
}

// Exactly on a table fuel the result is that table's bt_eval, bit for bit;
// at the range ends it is accepted, outside it is refused.
static void on_table_and_range(void** state) {
  (void)state;
  const Tables& T = *g_tables;
  const unsigned n = unsigned(T.ptr.size());
  const double lo = T.t.front().fuel_fraction, hi = T.t.back().fuel_fraction;
  bt_state s = lib_state({1, 0.5, 0});
  bt_eval_result a, b;
  assert_int_equal(bt_eval(&T.t[4], &s, &a), BT_OK);
  assert_int_equal(bt_eval_fuel(T.ptr.data(), n, T.t[4].fuel_fraction, &s, &b), BT_OK);
  for (int i = 0; i < 3; i++) assert_near(b.mpa[i], a.mpa[i], 0.0);
  assert_int_equal(bt_eval_fuel(T.ptr.data(), n, lo, &s, &b), BT_OK);
  assert_int_equal(bt_eval_fuel(T.ptr.data(), n, hi, &s, &b), BT_OK);
  assert_int_equal(bt_eval_fuel(T.ptr.data(), n, lo - 1e-7, &s, &b), BT_E_FUEL_RANGE);
  assert_int_equal(bt_eval_fuel(T.ptr.data(), n, hi + 1e-7, &s, &b), BT_E_FUEL_RANGE);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(fuel_interpolation_error),
      cmocka_unit_test(on_table_and_range),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
