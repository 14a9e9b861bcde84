/* bt_eval's principal solver (lib/eigen3_mpa.c): the moments and the frame
 * about a given MPA, on random inertia-like tensors with the MPA tilted
 * from the tensor's own major axis by 0 to 5e-5 rad (the fast path: the
 * Schur step) and by 1e-3 to 0.3 rad (the eigen-solve fallback), nearly
 * equal and equal transverse moments (a spinner's), a multiple of I, zero,
 * and the refusals (NaN, squares that overflow).  Every result is checked
 * against frame_check.h's contract: moments within 16 eps |J| of
 * bt_eigen_sym3, column 0 the MPA, A^T J A diagonal but for the MPA row. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "bt_test.h"
#include "boomtab.h"
#include "lib/frame_check.h"
#include "../../lib/bt_internal.h" /* bti_principal_from_mpa */

/* Deterministic uniform in [0, 1) (no libc rand: same sequence everywhere). */
static double uni(uint64_t *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(*s >> 11) * (1.0 / 9007199254740992.0);
}

/* A rotation taking z to within about 60 degrees of itself: from a unit
 * quaternion near the identity. */
static void rotation(uint64_t *s, double r[3][3]) {
  double q[4], n = 0;
  int i;
  q[0] = 2.0;
  for (i = 1; i < 4; i++) q[i] = 2.0 * uni(s) - 1.0;
  for (i = 0; i < 4; i++) n += q[i] * q[i];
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

/* J = R diag(d) R^T with d[2] on R's z column (the major axis), exactly
 * symmetric. */
static void compose(const double r[3][3], const double d[3], double a[3][3]) {
  int i, j, k;
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) {
      a[i][j] = 0;
      for (k = 0; k < 3; k++) a[i][j] += r[i][k] * d[k] * r[j][k];
    }
  for (i = 0; i < 3; i++)
    for (j = 0; j < i; j++) a[i][j] = a[j][i];
}

/* The tilt of R's major axis turned by beta about a random transverse
 * direction: t = (m_x, m_y) / m_z, and the unit m the library makes of it. */
static void tilted(uint64_t *s, const double r[3][3], double beta, double t[2], double m[3]) {
  const double phi = 6.283185307179586 * uni(s), c = cos(beta), sn = sin(beta);
  double v[3], n;
  int i;
  for (i = 0; i < 3; i++) v[i] = c * r[i][2] + sn * (cos(phi) * r[i][0] + sin(phi) * r[i][1]);
  t[0] = v[0] / v[2];
  t[1] = v[1] / v[2];
  n = 1.0 / sqrt(t[0] * t[0] + t[1] * t[1] + 1.0);
  m[0] = t[0] * n, m[1] = t[1] * n, m[2] = n;
}

/* bti_principal_from_mpa on J and the tilt t, through the quantities v. */
static int solve(const double J[3][3], const double t[2], const double m[3], double w[3],
                 double A[3][3]) {
  double v[BT_PQ_COUNT] = {0};
  v[BT_PQ_TX] = t[0], v[BT_PQ_TY] = t[1];
  v[BT_PQ_JXX] = J[0][0], v[BT_PQ_JYY] = J[1][1], v[BT_PQ_JZZ] = J[2][2];
  v[BT_PQ_JXY] = J[0][1], v[BT_PQ_JXZ] = J[0][2], v[BT_PQ_JYZ] = J[1][2];
  return bti_principal_from_mpa(v, J, m, w, A);
}

/* Moments d (d[2] the largest) as inertia: transverse pair d[0], d[1]. */
static void run(const double d[3], double beta, int cases, uint64_t *s, double *worst) {
  int c;
  for (c = 0; c < cases; c++) {
    double r[3][3], J[3][3], t[2], m[3], w[3], A[3][3], rr;
    rotation(s, r);
    compose(r, d, J);
    tilted(s, r, beta, t, m);
    assert_int_equal(solve((const double(*)[3])J, t, m, w, A), BT_OK);
    rr = fc_check_frame((const double(*)[3])J, m, w, (const double(*)[3])A);
    if (rr > *worst) *worst = rr;
  }
}

/* Inertia-like moments (the triangle inequalities), tilts on both paths. */
static void random_tensors(void **state) {
  static const double betas[] = {0.0, 1e-12, 1e-9, 1.4e-6, 1e-5, 5e-5, 1e-3, 0.03, 0.3};
  uint64_t s = 2026u;
  size_t b;
  (void)state;
  for (b = 0; b < sizeof betas / sizeof betas[0]; b++) {
    double worst = 0;
    int k;
    for (k = 0; k < 200; k++) {
      const double i1 = 500.0 + 4000.0 * uni(&s), i2 = 500.0 + 4000.0 * uni(&s);
      const double d[3] = {i1, i2, (i1 + i2) * (0.55 + 0.44 * uni(&s))};
      const double dd[3] = {d[0], d[1], d[2] > d[0] && d[2] > d[1] ? d[2] : d[0] + d[1]};
      run(dd, betas[b], 1, &s, &worst);
    }
    /* the residual grows with the tilt: it is what the test measures */
    assert_true(worst <= 2.0 * betas[b] + 1e-14);
  }
}

/* A spinner: two transverse moments nearly equal, equal, and all three
 * equal; both paths. */
static void near_degenerate(void **state) {
  static const double pairs[][3] = {{1300.0, 1300.0 + 1e-9, 1900.0},
                                    {1300.0, 1300.0 * (1 + 4 * DBL_EPSILON), 1900.0},
                                    {1300.0, 1300.0, 1900.0},
                                    {1300.0, 1300.0, 2600.0},
                                    {700.0, 1300.0, 1300.0 + 1e-6}};
  static const double betas[] = {0.0, 1e-9, 1e-6, 0.01};
  uint64_t s = 7u;
  size_t p, b;
  double worst = 0;
  (void)state;
  for (p = 0; p < sizeof pairs / sizeof pairs[0]; p++)
    for (b = 0; b < sizeof betas / sizeof betas[0]; b++) run(pairs[p], betas[b], 50, &s, &worst);
}

/* Fixed points: a diagonal J with the MPA on z (exact answers), a multiple
 * of I (every frame is principal), zero. */
static void exact_cases(void **state) {
  double J[3][3] = {{2, 0, 0}, {0, 5, 0}, {0, 0, 7}}, t[2] = {0, 0}, m[3] = {0, 0, 1}, w[3],
         A[3][3];
  int i;
  (void)state;
  assert_int_equal(solve((const double(*)[3])J, t, m, w, A), BT_OK);
  assert_near(w[0], 7, 0);
  assert_near(w[1], 5, 0);
  assert_near(w[2], 2, 0);
  assert_near(A[1][1], 1, 0); /* y, the axis of 5 */
  assert_near(A[0][2], 1, 0); /* x, the axis of 2 */
  memset(J, 0, sizeof J);
  for (i = 0; i < 3; i++) J[i][i] = 4.0;
  t[0] = 0.2, t[1] = -0.1;
  m[2] = 1.0 / sqrt(1.05), m[0] = 0.2 * m[2], m[1] = -0.1 * m[2];
  assert_int_equal(solve((const double(*)[3])J, t, m, w, A), BT_OK);
  for (i = 0; i < 3; i++) assert_near(w[i], 4, 8 * 4 * DBL_EPSILON);
  (void)fc_check_frame((const double(*)[3])J, m, w, (const double(*)[3])A);
  memset(J, 0, sizeof J);
  assert_int_equal(solve((const double(*)[3])J, t, m, w, A), BT_OK);
  for (i = 0; i < 3; i++) assert_near(w[i], 0, 0);
  /* the major moment an ulp above a transverse one, the MPA on it */
  J[0][0] = 5.0, J[1][1] = 5.0, J[2][2] = nextafter(5.0, 6.0);
  t[0] = t[1] = 0.0, m[0] = m[1] = 0.0, m[2] = 1.0;
  assert_int_equal(solve((const double(*)[3])J, t, m, w, A), BT_OK);
  (void)fc_check_frame((const double(*)[3])J, m, w, (const double(*)[3])A);
}

/* Refusals: a NaN entry, a tilt whose powers overflow; extreme scales of
 * J are solved at a power-of-two scale. */
static void refusals(void **state) {
  double J[3][3] = {{2, 0, 0}, {0, 5, 0}, {0, 0, 7}}, t[2] = {0, 0}, m[3] = {0, 0, 1}, w[3],
         A[3][3];
  (void)state;
  J[0][1] = J[1][0] = NAN;
  assert_int_equal(solve((const double(*)[3])J, t, m, w, A), BT_E_DEGENERATE);
  J[0][1] = J[1][0] = INFINITY; /* a fuel interpolation's overflow */
  assert_int_equal(solve((const double(*)[3])J, t, m, w, A), BT_E_DEGENERATE);
  J[0][1] = J[1][0] = 0;
  J[0][0] = 1e200, J[1][1] = 2e200, J[2][2] = 3e200;
  assert_int_equal(solve((const double(*)[3])J, t, m, w, A), BT_OK);
  assert_near(w[0], 3e200, 4 * 3e200 * DBL_EPSILON);
  assert_near(w[2], 1e200, 4 * 3e200 * DBL_EPSILON);
  J[0][0] = 1e-200, J[1][1] = 2e-200, J[2][2] = 3e-200, J[0][1] = J[1][0] = 1e-201;
  assert_int_equal(solve((const double(*)[3])J, t, m, w, A), BT_OK);
  (void)fc_check_frame((const double(*)[3])J, m, w, (const double(*)[3])A);
  J[0][0] = 2, J[1][1] = 5, J[2][2] = 7, J[0][1] = J[1][0] = 0;
  t[0] = 1e60, m[0] = 1.0, m[2] = 1e-60;
  assert_int_equal(solve((const double(*)[3])J, t, m, w, A), BT_E_DEGENERATE);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(random_tensors),
                                     cmocka_unit_test(near_degenerate),
                                     cmocka_unit_test(exact_cases), cmocka_unit_test(refusals)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
