// The three outer solvers: ours never fails on the robustness grid and stays
// within its bounds, stops within 1 mas of the exact fixed point, and meets
// the per-state iteration goal against the paper's two methods; the paper's
// accelerated method fails cleanly, naming the state.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "calibrate/paper.hpp"
#include "model/sample_states.hpp"
#include "model/solver.hpp"

// cmocka (through bt_test.h) after the C++ headers.
#include "bt_test.h"

using namespace boomtab;

static constexpr double kMas = 4.84813681109536e-9;

static MassProps run(const Spacecraft& sc, const State& st, Solver s, double tol = kMas) {
  SolveOptions o;
  o.solver = s;
  o.tol_rad = tol;
  return solve(sc, st, o);
}

// Independent reference: the plain iteration run to a 1e-14 rad step (its
// linear tail leaves a few 1e-13 rad at most on these states).
static MassProps plain_reference(const Spacecraft& sc, const State& st) {
  SolveOptions o;
  o.solver = Solver::Plain;
  o.tol_rad = 1e-14;
  o.max_outer = 100000;
  return solve(sc, st, o);
}

static void test_fast_on_the_robustness_grid(void**) {
  const Spacecraft sc = default_spacecraft();
  const std::vector<State> grid = robustness_grid(sc);
  assert_int_equal(grid.size(), 3u * 9 * 9 * 9 * 9);
  int max_inner = 0, max_outer = 0;
  double worst = 0;
  for (size_t i = 0; i < grid.size(); ++i) {
    MassProps mp;
    try {
      mp = run(sc, grid[i], Solver::Fast);
    } catch (const ConvergenceError& e) {
      fail_msg("%s", e.what());
    }
    max_inner = std::max(max_inner, mp.inner_iterations);
    max_outer = std::max(max_outer, mp.outer_iterations);
    assert_true(mp.error_estimate_rad < kMas);
    // Spin axis and MPA agree and the booms are radial.
    for (const Vector3d& b : mp.boom_dirs) assert_near(b.dot(mp.mpa), 0.0, kMas);
    if (i % 97 == 0) {  // a subsample against the independent reference
      const MassProps ref = plain_reference(sc, grid[i]);
      const double e = angle_between(mp.mpa, ref.mpa);
      worst = std::max(worst, e);
      assert_true(e < kMas);
      assert_near((mp.cm - ref.cm).norm(), 0.0, 1e-9);
    }
  }
  print_message(
      "fast on %zu grid states: max %d inner, %d outer iterations; worst error on the subsample "
      "%.3g mas\n",
      grid.size(), max_inner, max_outer, worst / kMas);
  assert_true(max_inner <= 6);
  assert_true(max_outer <= 8);
}

static void test_per_state_iteration_ratios(void**) {
  const Spacecraft sc = default_spacecraft();
  std::vector<State> states = table1_states(sc);
  for (const State& st : random_boom_states(sc, 40, 11)) states.push_back(st);
  double worst_p = 0, worst_a = 0;
  int aitken_ok = 0;
  for (const State& st : states) {
    const MassProps f = run(sc, st, Solver::Fast), p = run(sc, st, Solver::Plain);
    const double rp = (double)f.inner_iterations / p.inner_iterations;
    worst_p = std::max(worst_p, rp);
    if (!(rp <= 0.1))
      fail_msg("%s: fast %d vs plain %d inner iterations", describe_state(st).c_str(),
               f.inner_iterations, p.inner_iterations);
    try {
      const MassProps a = run(sc, st, Solver::Aitken);
      ++aitken_ok;
      const double ra = (double)f.inner_iterations / a.inner_iterations;
      worst_a = std::max(worst_a, ra);
      if (!(ra <= 0.5))
        fail_msg("%s: fast %d vs aitken %d inner iterations", describe_state(st).c_str(),
                 f.inner_iterations, a.inner_iterations);
    } catch (const ConvergenceError&) {
      // test_aitken_fails_cleanly covers these
    }
  }
  print_message(
      "per state over %zu states: worst fast/plain %.3f, worst fast/aitken %.3f (%d where aitken "
      "converged)\n",
      states.size(), worst_p, worst_a, aitken_ok);
}

static void test_true_error_within_1mas(void**) {
  const Spacecraft sc = default_spacecraft();
  std::vector<State> states = table1_states(sc);
  for (const State& st : random_boom_states(sc, 20, 5)) states.push_back(st);
  for (const State& st : states) {
    const MassProps ref = plain_reference(sc, st);
    const MassProps f = run(sc, st, Solver::Fast);
    assert_true(angle_between(f.mpa, ref.mpa) < kMas);
    // Ours at 1e-12 rad agrees with the independent reference to its tail.
    assert_true(angle_between(run(sc, st, Solver::Fast, 1e-12).mpa, ref.mpa) < 1e-11);
  }
}

static void test_aitken_fails_cleanly(void**) {
  const Spacecraft sc = default_spacecraft();
  int failures = 0, n = 0;
  for (const State& st : random_boom_states(sc, 60, 11)) {
    ++n;
    try {
      run(sc, st, Solver::Aitken);
    } catch (const ConvergenceError& e) {
      ++failures;
      const std::string w = e.what();
      assert_true(w.rfind("aitken solver failed for state (" + describe_state(st) + "): ", 0) == 0);
      assert_true(w.find("Eq. 30") != std::string::npos ||
                  w.find("unit sphere") != std::string::npos ||
                  w.find("no convergence") != std::string::npos);
    }
  }
  print_message("aitken failed cleanly on %d of %d random states\n", failures, n);
  assert_true(failures > 0);
}

static void test_fast_bound_is_an_error(void**) {
  const Spacecraft sc = default_spacecraft();
  State st = intact_state(sc, 0.3);
  st.booms[2].fraction = 0.25;
  SolveOptions o;
  o.max_outer = 1;
  bool thrown = false;
  try {
    solve(sc, st, o);
  } catch (const ConvergenceError& e) {
    thrown = std::strstr(e.what(), "fast solver failed for state (fuel 0.3, booms [1,1,0.25,1])") !=
             nullptr;
  }
  assert_true(thrown);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_fast_on_the_robustness_grid),
      cmocka_unit_test(test_per_state_iteration_ratios),
      cmocka_unit_test(test_true_error_within_1mas),
      cmocka_unit_test(test_aitken_fails_cleanly),
      cmocka_unit_test(test_fast_bound_is_an_error),
  };
  return cmocka_run_group_tests_name("solvers", tests, NULL, NULL);
}
