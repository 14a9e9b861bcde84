// The structure tests of the adequacy check (diagnose/structure.hpp) on a
// linear model built by hand: on pure noise the family-wise p-value is
// uniform (its rate below 5 % and 1 % is the nominal one, within binomial
// spread over 400 noise sets), and a remainder linear in fuel, far below
// what the total chi2 can tell from noise, is found; a remainder inside
// the model's columns is not tested.
#include <cmath>
#include <random>

#include "diagnose/stats.hpp"
#include "diagnose/structure.hpp"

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

namespace {

constexpr int kRows = 40;

// Rows with fuel, time, spin and a boom state (a third broken, booms in
// turn); a model of one effect with two random columns.
struct Case {
  FitData d;
  Linearization L;
  LinFit fit;
  StructureInput in;
};

void make_case(Case& c, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  std::normal_distribution<double> N(0, 1);
  c.d.states.clear();
  c.in.t.clear();
  c.in.spin.clear();
  for (int i = 0; i < kRows; ++i) {
    ObsState s;
    s.fuel = 0.1 + 0.8 * U(rng);
    s.f.assign(4, 1.0);
    if (i % 3 == 0) s.f[size_t(i / 3) % 4] = 0.2 + 0.7 * U(rng);
    c.d.states.push_back(s);
    c.in.t.push_back(1000 * U(rng));
    c.in.spin.push_back(2.5 + U(rng));
  }
  c.in.has_time.assign(kRows, true);
  c.in.has_spin.assign(kRows, true);
  c.L.vocab = {"a"};
  c.L.col0 = {0};
  c.L.ncol = {2};
  c.L.toggle = {-1};
  c.L.in_base = {false};
  c.L.P = 2;
  c.L.F = 0;
  c.L.ustar = Eigen::VectorXd::Zero(2);
  c.L.X = Eigen::MatrixXd::Zero(2 * kRows, 3);
  for (int r = 0; r < 2 * kRows; ++r)
    for (int j = 0; j < 2; ++j) c.L.X(r, j) = N(rng);
  c.fit.mask = 1;
  c.fit.u = {0, 0};
  c.in.d = &c.d;
  c.in.L = &c.L;
  c.in.fit = &c.fit;
  c.in.simulations = 1000;
}

void set_noise(Case& c, std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  for (int r = 0; r < 2 * kRows; ++r) c.L.X(r, 2) = N(rng);
}

}  // namespace

static void null_is_uniform(void** state) {
  (void)state;
  std::mt19937_64 rng(17);
  Case c;
  make_case(c, rng);
  int below5 = 0, below1 = 0;
  const int sets = 400;
  for (int k = 0; k < sets; ++k) {
    set_noise(c, rng);
    c.in.seed = 1000 + k;
    const StructureScan s = structure_scan(c.in);
    assert_true(s.tests.size() >= 10);
    below5 += s.p_value < 0.05;
    below1 += s.p_value < 0.01;
  }
  // 5 % of 400 = 20 (binomial sd 4.4), 1 % = 4 (sd 2)
  print_message("noise: p < 0.05 in %d of %d, p < 0.01 in %d\n", below5, sets, below1);
  assert_in_range(below5, 8, 34);
  assert_in_range(below1, 0, 11);
}

// A tilt growing linearly with fuel, noise-free chi2 40 over 80 values:
// the total chi2 (80 + 40 against a 0.0025 threshold near 120) finds it
// about half the time; the structure tests at 0.0025 nearly always (a
// quarter of 0.01; the structure family's share of the adequacy level 0.05,
// 0.0125, is looser still).
static void finds_linear_in_fuel(void** state) {
  (void)state;
  std::mt19937_64 rng(23);
  Case c;
  make_case(c, rng);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(2 * kRows);
  for (int i = 0; i < kRows; ++i) g[2 * i + 1] = c.d.states[size_t(i)].fuel - 0.5;
  // off the model's columns, so the whole of it is the remainder
  const Eigen::MatrixXd Xm = c.L.X.leftCols(2);
  g -= Xm * (Xm.transpose() * Xm).ldlt().solve(Xm.transpose() * g);
  g *= std::sqrt(40.0) / g.norm();
  int found = 0, total = 0;
  const int sets = 50;
  for (int k = 0; k < sets; ++k) {
    set_noise(c, rng);
    c.L.X.col(2) += g;
    c.in.seed = 1 + k;
    const StructureScan s = structure_scan(c.in);
    found += s.p_value < 0.0025;
    total += chi2_sf(c.L.X.col(2).squaredNorm(), 2 * kRows - 2) < 0.0025;
  }
  print_message("fuel-linear remainder: structure %d of %d, total chi2 %d\n", found, sets, total);
  assert_true(found >= 42);
  assert_true(found > total);
}

// A remainder along the model's own columns is the model's to fit: no
// test sees it, however large.
static void model_columns_not_tested(void** state) {
  (void)state;
  std::mt19937_64 rng(29);
  Case c;
  make_case(c, rng);
  set_noise(c, rng);
  const StructureScan before = structure_scan(c.in);
  c.L.X.col(2) += 100 * c.L.X.col(0);
  const StructureScan after = structure_scan(c.in);
  assert_int_equal(before.tests.size(), after.tests.size());
  for (size_t j = 0; j < before.tests.size(); ++j)
    assert_near(before.tests[j].chi2, after.tests[j].chi2, 1e-6 * (1 + before.tests[j].chi2));
  assert_near(before.p_value, after.p_value, 1e-12);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(null_is_uniform),
      cmocka_unit_test(finds_linear_in_fuel),
      cmocka_unit_test(model_columns_not_tested),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
