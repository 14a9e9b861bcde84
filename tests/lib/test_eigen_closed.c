/* bt_eval's closed-form eigen-solver (lib/eigen3_closed.c) against the
 * contract of bt_eigen_sym3 and against it: residuals and orthogonality in
 * long double, agreement with cyclic Jacobi on random inertia-like tensors,
 * nearly equal pairs (a spinner's transverse moments), exact degeneracy,
 * extreme scales, and the bound of its cos(acos(r)/3) fit. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "bt_test.h"
#include "boomtab.h"
#include "../../lib/bt_internal.h" /* bti_eigen_closed */

/* Deterministic uniform in [0, 1) (no libc rand: same sequence everywhere). */
static double uni(uint64_t *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

/* A random rotation (from a random unit quaternion). */
static void rotation(uint64_t *s, double r[3][3]) {
  double q[4], n = 0;
  int i;
  for (i = 0; i < 4; i++) {
    q[i] = uni(s) - 0.5;
    n += q[i] * q[i];
  }
  n = sqrt(n);
  for (i = 0; i < 4; i++) q[i] /= n;
  r[0][0] = 1 - 2 * (q[2] * q[2] + q[3] * q[3]);
  r[0][1] = 2 * (q[1] * q[2] - q[0] * q[3]);
  r[0][2] = 2 * (q[1] * q[3] + q[0] * q[2]);
  r[1][0] = 2 * (q[1] * q[2] + q[0] * q[3]);
  r[1][1] = 1 - 2 * (q[1] * q[1] + q[3] * q[3]);
  r[1][2] = 2 * (q[2] * q[3] - q[0] * q[1]);
  r[2][0] = 2 * (q[1] * q[3] - q[0] * q[2]);
  r[2][1] = 2 * (q[2] * q[3] + q[0] * q[1]);
  r[2][2] = 1 - 2 * (q[1] * q[1] + q[2] * q[2]);
}

static void compose(const double r[3][3], const double d[3], double a[3][3]) {
  int i, j, k;
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) {
      a[i][j] = 0;
      for (k = 0; k < 3; k++) a[i][j] += r[i][k] * d[k] * r[j][k];
    }
  for (i = 0; i < 3; i++) /* exactly symmetric */
    for (j = 0; j < i; j++) a[i][j] = a[j][i];
}

/* The contract, measured in long double: descending values, unit
 * orthogonal columns with the largest-magnitude component positive, and
 * |A v - w v| <= tol |A| per column.  Returns the worst residual / |A|. */
static double check_contract(const double a[3][3], const double w[3], const double v[3][3]) {
  long double norm = 0, worst = 0;
  int i, j, k;
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++)
      if (fabsl(a[i][j]) > norm) norm = fabsl(a[i][j]);
  assert_true(w[0] >= w[1] && w[1] >= w[2]);
  for (j = 0; j < 3; j++) {
    int big = 0;
    for (i = 1; i < 3; i++)
      if (fabs(v[i][j]) > fabs(v[big][j])) big = i;
    assert_true(v[big][j] > 0);
    for (k = 0; k < 3; k++) {
      long double d = 0;
      for (i = 0; i < 3; i++) d += (long double)v[i][j] * v[i][k];
      assert_near((double)d, j == k ? 1.0 : 0.0, 8 * DBL_EPSILON);
    }
    for (i = 0; i < 3; i++) {
      long double r = -(long double)w[j] * v[i][j];
      for (k = 0; k < 3; k++) r += (long double)a[i][k] * v[k][j];
      if (norm > 0 && fabsl(r) / norm > worst) worst = fabsl(r) / norm;
    }
  }
  return (double)worst;
}

/* 20000 inertia-like tensors (moments 500..3000 kg m^2, random axes), and
 * as many with two moments within 1e-6 .. 1e-12 relative: residuals at
 * rounding level, eigenvalues as Jacobi's to a few eps |A|, the axis of
 * the set-apart moment as Jacobi's. */
static void agrees_with_jacobi(void **state) {
  uint64_t s = 42;
  double worst_res = 0, worst_w = 0, worst_v = 0;
  int n, i, j;
  (void)state;
  for (n = 0; n < 40000; n++) {
    double r[3][3], d[3], a[3][3], w[3], v[3][3], wj[3], vj[3][3], dot = 0;
    for (i = 0; i < 3; i++) d[i] = 500 + 2500 * uni(&s);
    if (n >= 20000) d[2] = d[1] * (1 + pow(10.0, -6 - 6 * uni(&s)));
    rotation(&s, r);
    compose(r, d, a);
    assert_int_equal(bti_eigen_closed((const double(*)[3])a, w, v), BT_OK);
    assert_int_equal(bt_eigen_sym3((const double(*)[3])a, wj, vj), BT_OK);
    worst_res = fmax(worst_res, check_contract((const double(*)[3])a, w, (const double(*)[3])v));
    for (i = 0; i < 3; i++) worst_w = fmax(worst_w, fabs(w[i] - wj[i]) / wj[0]);
    /* the axis of the moment set apart (largest or smallest) */
    j = (wj[0] - wj[1] > wj[1] - wj[2]) ? 0 : 2;
    for (i = 0; i < 3; i++) dot += v[i][j] * vj[i][j];
    worst_v = fmax(worst_v, fabs(1 - fabs(dot)));
  }
  assert_true(worst_res < 8 * DBL_EPSILON);
  assert_true(worst_w < 8 * DBL_EPSILON);
  assert_true(worst_v < 64 * DBL_EPSILON);
}

/* Two exactly equal moments, three, a diagonal matrix, zero. */
static void degenerate(void **state) {
  double d[3] = {1900, 1300, 1300}, r[3][3], a[3][3], w[3], v[3][3];
  uint64_t s = 7;
  int k;
  (void)state;
  for (k = 0; k < 100; k++) {
    rotation(&s, r);
    compose(r, d, a);
    assert_int_equal(bti_eigen_closed((const double(*)[3])a, w, v), BT_OK);
    assert_true(check_contract((const double(*)[3])a, w, (const double(*)[3])v) < 8 * DBL_EPSILON);
    /* the composed entries carry rounding of eps |A| themselves */
    assert_near(w[1], 1300, 8 * 1900 * DBL_EPSILON);
    assert_near(w[2], 1300, 8 * 1900 * DBL_EPSILON);
  }
  memset(a, 0, sizeof a);
  a[0][0] = a[1][1] = a[2][2] = 5;
  assert_int_equal(bti_eigen_closed((const double(*)[3])a, w, v), BT_OK);
  assert_near(w[0], 5, 0);
  assert_near(w[2], 5, 0);
  assert_near(v[0][0] + v[1][1] + v[2][2], 3, 0);
  a[0][0] = 2, a[1][1] = 7, a[2][2] = -1;
  assert_int_equal(bti_eigen_closed((const double(*)[3])a, w, v), BT_OK);
  assert_near(w[0], 7, 4 * 7 * DBL_EPSILON);
  assert_near(w[1], 2, 4 * 7 * DBL_EPSILON);
  assert_near(w[2], -1, 4 * 7 * DBL_EPSILON);
  assert_near(v[1][0], 1, 4 * DBL_EPSILON);
  memset(a, 0, sizeof a);
  assert_int_equal(bti_eigen_closed((const double(*)[3])a, w, v), BT_OK);
  assert_near(w[0], 0, 0);
  assert_near(v[0][0] * v[1][1] * v[2][2], 1, 0);
}

/* Scales where squares would overflow or vanish: the power-of-two scaling
 * keeps the contract; NaN and inf are refused. */
static void scales_and_nonfinite(void **state) {
  const double scale[4] = {1e-310, 1e-200, 1e200, 1e306};
  double d[3] = {3, 2, 1}, r[3][3], a[3][3], w[3], v[3][3];
  uint64_t s = 9;
  int k, i, j;
  (void)state;
  rotation(&s, r);
  for (k = 0; k < 4; k++) {
    double dd[3];
    for (i = 0; i < 3; i++) dd[i] = d[i] * scale[k];
    compose(r, dd, a);
    for (i = 0; i < 3; i++)
      for (j = 0; j < 3; j++) assert_true(isfinite(a[i][j]));
    assert_int_equal(bti_eigen_closed((const double(*)[3])a, w, v), BT_OK);
    for (i = 0; i < 3; i++) assert_rel_near(w[i], dd[i], k == 0 ? 1e-9 : 16 * DBL_EPSILON, 0);
    if (k > 0) /* subnormal inputs carry fewer digits */
      assert_true(check_contract((const double(*)[3])a, w, (const double(*)[3])v) <
                  8 * DBL_EPSILON);
  }
  a[1][2] = NAN;
  assert_int_equal(bti_eigen_closed((const double(*)[3])a, w, v), BT_E_INPUT_NONFINITE);
  a[1][2] = 0, a[0][0] = -INFINITY;
  assert_int_equal(bti_eigen_closed((const double(*)[3])a, w, v), BT_E_INPUT_NONFINITE);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(agrees_with_jacobi),
      cmocka_unit_test(degenerate),
      cmocka_unit_test(scales_and_nonfinite),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
