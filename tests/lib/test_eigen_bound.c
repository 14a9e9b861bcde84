/* The failure path of bt_eigen_sym3: its sweep bound (BT_JACOBI_MAX_SWEEPS,
 * 32) is a stated limit that no real input reaches (cyclic Jacobi converges
 * quadratically; a 3x3 takes a handful of sweeps), so the library's own
 * build can never show that running out of sweeps returns
 * BT_E_NO_CONVERGENCE and leaves the outputs alone.  This test compiles
 * lib/eigen3.c once more, in this translation unit, with the bound lowered
 * to one sweep and the function renamed, and drives it into the bound. */
#include <string.h>

#include "bt_test.h"
#include "boomtab.h"

#undef BT_JACOBI_MAX_SWEEPS
#define BT_JACOBI_MAX_SWEEPS 1
#define bt_eigen_sym3 bound1_eigen_sym3
#include "../../lib/eigen3.c"
#undef bt_eigen_sym3

/* A tensor with all three products of inertia non-zero: one sweep of three
 * rotations does not make it diagonal. */
static const double full[3][3] = {{1200.0, 35.0, -12.0}, {35.0, 1150.0, 8.0}, {-12.0, 8.0, 2100.0}};

static void runs_out_of_sweeps(void **state) {
  double w[3] = {-1.0, -2.0, -3.0}, v[3][3];
  int i, j;
  (void)state;
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) v[i][j] = 7.0;
  assert_int_equal(bound1_eigen_sym3(full, w, v), BT_E_NO_CONVERGENCE);
  /* Nothing half-finished is handed back. */
  assert_near(w[0], -1.0, 0.0);
  assert_near(w[1], -2.0, 0.0);
  assert_near(w[2], -3.0, 0.0);
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) assert_near(v[i][j], 7.0, 0.0);
  assert_true(strlen(bt_strerror(BT_E_NO_CONVERGENCE)) > 0);
}

/* The library's own build (bound 32) solves the same tensor: the lowered
 * bound, not the tensor, is what fails above. */
static void library_bound_solves_it(void **state) {
  double w[3], v[3][3];
  int j;
  (void)state;
  assert_int_equal(bt_eigen_sym3(full, w, v), BT_OK);
  for (j = 0; j < 3; j++) {
    const double r0 = full[0][0] * v[0][j] + full[0][1] * v[1][j] + full[0][2] * v[2][j];
    assert_near(r0, w[j] * v[0][j], 1e-9 * 2100.0);
  }
}

/* A diagonal tensor needs no sweep, so even the one-sweep bound solves it. */
static void diagonal_needs_no_sweep(void **state) {
  const double d[3][3] = {{3.0, 0.0, 0.0}, {0.0, 5.0, 0.0}, {0.0, 0.0, 4.0}};
  double w[3], v[3][3];
  (void)state;
  assert_int_equal(bound1_eigen_sym3(d, w, v), BT_OK);
  assert_near(w[0], 5.0, 0.0);
  assert_near(w[1], 4.0, 0.0);
  assert_near(w[2], 3.0, 0.0);
  assert_near(v[1][0], 1.0, 0.0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(runs_out_of_sweeps),
      cmocka_unit_test(library_bound_solves_it),
      cmocka_unit_test(diagonal_needs_no_sweep),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
