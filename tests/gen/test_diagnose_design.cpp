// The design of further rows (diagnose/next_obs.hpp) on cases small enough
// to solve by hand: the expected loss against its closed form, a pair that
// only two states together can separate (one shows the difference, the
// other pins the parameter that would absorb it: no single state does, at
// any number of rows), two pairs that each need a state of their own, and
// a budget too small for the target.
#include <cmath>
#include <vector>

#include "diagnose/next_obs.hpp"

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

constexpr double kPrior = 1e-3;  // what the rows so far know of the parameter

// One refitting parameter; probe 0 sees a difference of 1 sigma that the
// parameter can absorb, probe 1 sees no difference but the same parameter.
DesignDir absorbed_case() {
  DesignDir q;
  q.prior = Eigen::MatrixXd::Constant(1, 1, kPrior);
  q.D = {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 0)};
  Eigen::MatrixXd J(2, 1);
  J << 1, 0;
  q.J = {J, J};
  return q;
}

// By hand: min over t of m0 (1 - t)^2 + m1 t^2 + p t^2 = m0 (m1 + p) / (m0 + m1 + p).
double absorbed_loss(double m0, double m1) {
  return m0 * (m1 + kPrior) / (m0 + m1 + kPrior);
}

// No parameters: the loss is the rows times |D|^2 at the probe.
DesignDir fixed_case(double d0, double d1) {
  DesignDir q;
  q.prior = Eigen::MatrixXd(0, 0);
  q.D = {Eigen::Vector2d(d0, 0), Eigen::Vector2d(0, d1)};
  q.J = {Eigen::MatrixXd(2, 0), Eigen::MatrixXd(2, 0)};
  return q;
}

}  // namespace

static void loss_matches_closed_form(void** state) {
  (void)state;
  const DesignDir q = absorbed_case();
  for (double m0 : {0.0, 1.0, 30.0, 400.0})
    for (double m1 : {0.0, 2.0, 50.0, 250.0})
      assert_near(design_loss(q, {m0, m1}), absorbed_loss(m0, m1),
                  1e-9 * (1 + absorbed_loss(m0, m1)));
  const DesignDir f = fixed_case(1.0, 0.5);
  assert_near(design_loss(f, {20, 80}), 20 * 1.0 + 80 * 0.25, 1e-9);
}

// Neither probe alone ever reaches 20 (probe 0 alone at most p = 1e-3,
// probe 1 alone 0): a plan of one state, however many rows, is out of
// reach. Together m0 m1 / (m0 + m1) reaches 20 first at 40 + 40 rows.
static void two_states_together(void** state) {
  (void)state;
  const DesignDir q = absorbed_case();
  assert_true(design_loss(q, {500, 0}) < 1);
  assert_true(design_loss(q, {0, 500}) < 1);
  const std::vector<int> rows = design_rows({q}, 20, 500, 6);
  assert_int_equal(rows.size(), 2);
  assert_true(rows[0] > 0 && rows[1] > 0);
  const int total = rows[0] + rows[1];
  print_message("two states together: %d + %d rows, expected loss %.2f\n", rows[0], rows[1],
                design_loss(q, {double(rows[0]), double(rows[1])}));
  assert_true(design_loss(q, {double(rows[0]), double(rows[1])}) >= 20);
  assert_true(total >= 80 && total <= 84);
}

// Pair A is seen only at probe 0 (|D|^2 = 1 a row), pair B only at probe 1
// (0.25 a row): the fewest rows bringing both to 20 are 20 and 80.
static void each_pair_its_state(void** state) {
  (void)state;
  const std::vector<DesignDir> dirs = {fixed_case(1.0, 0.0), fixed_case(0.0, 0.5)};
  const std::vector<int> rows = design_rows(dirs, 20, 500, 6);
  assert_int_equal(rows.size(), 2);
  assert_true(std::abs(rows[0] - 20) <= 1);
  assert_true(std::abs(rows[1] - 80) <= 1);
  for (const DesignDir& q : dirs)
    assert_true(design_loss(q, {double(rows[0]), double(rows[1])}) >= 20 - 1e-9);
}

// With 50 rows the target is out of reach: the whole budget, shared so the
// least separated pair gets the most (m0 = m1 / 4: both at 10).
static void out_of_reach_uses_budget(void** state) {
  (void)state;
  const std::vector<DesignDir> dirs = {fixed_case(1.0, 0.0), fixed_case(0.0, 0.5)};
  const std::vector<int> rows = design_rows(dirs, 20, 50, 6);
  assert_int_equal(rows[0] + rows[1], 50);
  assert_true(std::abs(rows[0] - 10) <= 1);
  double lo = INFINITY;
  for (const DesignDir& q : dirs)
    lo = std::min(lo, design_loss(q, {double(rows[0]), double(rows[1])}));
  assert_true(lo >= 9 && lo < 20);
}

// At most max_steps states are planned.
static void steps_capped(void** state) {
  (void)state;
  std::vector<DesignDir> dirs;
  const int np = 8;
  for (int k = 0; k < np; ++k) {
    DesignDir q;
    q.prior = Eigen::MatrixXd(0, 0);
    for (int i = 0; i < np; ++i) {
      q.D.push_back(Eigen::Vector2d(i == k ? 1.0 : 0.0, 0));
      q.J.push_back(Eigen::MatrixXd(2, 0));
    }
    dirs.push_back(q);
  }
  const std::vector<int> rows = design_rows(dirs, 20, 500, 3);
  int used = 0;
  for (int r : rows) used += r > 0;
  assert_true(used <= 3);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(loss_matches_closed_form),
      cmocka_unit_test(two_states_together),
      cmocka_unit_test(each_pair_its_state),
      cmocka_unit_test(out_of_reach_uses_budget),
      cmocka_unit_test(steps_capped),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
