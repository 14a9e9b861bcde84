/* Symmetric 3x3 eigen-solve by cyclic Jacobi rotations.  Chosen over the
 * closed-form cubic because it stays accurate for nearly equal moments (a
 * spinning spacecraft has two close transverse moments) and its cost is
 * bounded: at most BT_JACOBI_MAX_SWEEPS sweeps of three rotations. */
#include <math.h>

#include "bt_internal.h"

static void rotate(double a[3][3], double v[3][3], int p, int q) {
  double apq = a[p][q], theta, t, c, s, tau, h;
  int r;
  theta = (a[q][q] - a[p][p]) / (2.0 * apq);
  /* t = tan of the rotation angle, the smaller root; large theta would
   * overflow theta^2, and there t ~ 1/(2 theta). */
  if (fabs(theta) > 1e150)
    t = 0.5 / theta;
  else
    t = (theta >= 0.0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
  c = 1.0 / sqrt(t * t + 1.0);
  s = t * c;
  tau = s / (1.0 + c);
  h = t * apq;
  a[p][p] -= h;
  a[q][q] += h;
  a[p][q] = a[q][p] = 0.0;
  /* rows 0-2: v's columns p, q; rows 3-5: a's, then mirrored (one copy of
   * the rotation in the code) */
  for (r = 0; r < 6; r++) {
    double(*m)[3] = r < 3 ? v : a;
    const int i = r % 3;
    double g, hh;
    if (r >= 3 && (i == p || i == q)) continue;
    g = m[i][p];
    hh = m[i][q];
    m[i][p] = g - s * (hh + g * tau);
    m[i][q] = hh + s * (g - hh * tau);
    if (r >= 3) {
      a[p][i] = a[i][p];
      a[q][i] = a[i][q];
    }
  }
}

/* One cyclic sweep over the three off-diagonal elements. */
static void sweep_once(double a[3][3], double v[3][3]) {
  static const int pp[3] = {0, 0, 1}, qq[3] = {1, 2, 2};
  int i;
  for (i = 0; i < 3; i++) {
    const int p = pp[i], q = qq[i];
    const double g = 100.0 * fabs(a[p][q]);
    /* Negligible against both diagonal entries: drop it, as rotating
     * would change nothing representable. */
    if (fabs(a[p][p]) + g == fabs(a[p][p]) && fabs(a[q][q]) + g == fabs(a[q][q]))
      a[p][q] = a[q][p] = 0.0;
    else if (a[p][q] != 0.0)
      rotate(a, v, p, q);
  }
}

/* Eigenvalues (the diagonal of a) in descending order, with their vectors
 * (columns of v) signed so that the largest-magnitude component is
 * positive. */
static void sorted_output(const double a[3][3], const double v[3][3], double w[3],
                          double vec[3][3]) {
  int order[3] = {0, 1, 2}, i, j;
  for (i = 0; i < 2; i++)
    for (j = 0; j < 2 - i; j++)
      if (a[order[j]][order[j]] < a[order[j + 1]][order[j + 1]]) {
        const int tmp = order[j];
        order[j] = order[j + 1];
        order[j + 1] = tmp;
      }
  for (j = 0; j < 3; j++) {
    const int c = order[j];
    int big = 0;
    double sg;
    w[j] = a[c][c];
    for (i = 1; i < 3; i++)
      if (fabs(v[i][c]) > fabs(v[big][c])) big = i;
    sg = v[big][c] < 0.0 ? -1.0 : 1.0;
    for (i = 0; i < 3; i++) vec[i][j] = sg * v[i][c];
  }
}

int bt_eigen_sym3(const double m[3][3], double w[3], double vec[3][3]) {
  double a[3][3], v[3][3];
  int i, j, sweep;
  if (m == NULL || w == NULL || vec == NULL) return BT_E_NULL;
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) {
      a[i][j] = i <= j ? m[i][j] : m[j][i];
      if (!bti_finite(a[i][j])) return BT_E_INPUT_NONFINITE;
      v[i][j] = i == j ? 1.0 : 0.0;
    }
  /* Cyclic Jacobi converges quadratically: a 3x3 takes a handful of sweeps,
   * so the bound and BT_E_NO_CONVERGENCE below are a stated limit that no
   * input met (tests, fuzzing).  tests/lib/test_eigen_bound.c compiles this
   * file with a bound of one sweep to drive the failure path. */
  for (sweep = 0; sweep < BT_JACOBI_MAX_SWEEPS; sweep++) {
    const double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
    const double diag = fabs(a[0][0]) + fabs(a[1][1]) + fabs(a[2][2]);
    if (off == 0.0 || off <= BTI_JACOBI_EPS * 1e-3 * diag) {
      sorted_output((const double(*)[3])a, (const double(*)[3])v, w, vec);
      return BT_OK;
    }
    sweep_once(a, v);
  }
  return BT_E_NO_CONVERGENCE;
}
