/* The principal frame's contract (docs/api.md, bt_eval), checked in long
 * double on any result: moments descending and J's own eigenvalues (to
 * 16 eps |J| of bt_eigen_sym3), column 0 the MPA, columns orthonormal
 * with the sign rule, and A^T J A diagonal but for the MPA's row, whose
 * two entries have the root-sum-square r = |J m - (m^T J m) m|.  Returns
 * r / |J| (how far the tilt is from an eigenvector of the tensor). */
#ifndef BT_FRAME_CHECK_H
#define BT_FRAME_CHECK_H

#include <float.h>
#include <math.h>

#include "bt_test.h"
#include "boomtab.h"

static inline double fc_check_frame(const double J[3][3], const double mpa[3], const double w[3],
                                    const double A[3][3]) {
  long double nj = 0, AJA[3][3], Jm[3], a = 0, r2 = 0;
  double jc[3][3], wj[3], vj[3][3];
  int i, j, k, l;
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) {
      jc[i][j] = J[i][j];
      if (fabsl((long double)J[i][j]) > nj) nj = fabsl((long double)J[i][j]);
    }
  assert_int_equal(bt_eigen_sym3((const double(*)[3])jc, wj, vj), BT_OK);
  assert_true(w[0] >= w[1] && w[1] >= w[2]);
  for (i = 0; i < 3; i++) assert_near(w[i], wj[i], 16 * DBL_EPSILON * (double)nj);
  for (i = 0; i < 3; i++) assert_near(A[i][0], mpa[i], 0.0);
  for (j = 0; j < 3; j++) {
    /* orthonormal columns; columns 1, 2 with their largest component > 0 */
    int big = 0;
    for (k = 0; k < 3; k++) {
      long double d = 0;
      for (i = 0; i < 3; i++) d += (long double)A[i][j] * A[i][k];
      assert_near((double)d, j == k ? 1.0 : 0.0, 8 * DBL_EPSILON);
    }
    for (i = 1; i < 3; i++)
      if (fabs(A[i][j]) > fabs(A[big][j])) big = i;
    if (j > 0) assert_true(A[big][j] > 0.0);
  }
  for (j = 0; j < 3; j++)
    for (k = 0; k < 3; k++) {
      long double s = 0;
      for (i = 0; i < 3; i++)
        for (l = 0; l < 3; l++) s += (long double)A[i][j] * J[i][l] * A[l][k];
      AJA[j][k] = s;
    }
  for (i = 0; i < 3; i++) {
    Jm[i] = 0;
    for (l = 0; l < 3; l++) Jm[i] += (long double)J[i][l] * mpa[l];
    a += Jm[i] * mpa[i];
  }
  for (i = 0; i < 3; i++) r2 += (Jm[i] - a * mpa[i]) * (Jm[i] - a * mpa[i]);
  /* the transverse block is diagonal; the MPA row carries r */
  assert_near((double)AJA[1][2], 0.0, 16 * DBL_EPSILON * (double)nj);
  assert_near((double)sqrtl(AJA[0][1] * AJA[0][1] + AJA[0][2] * AJA[0][2]), (double)sqrtl(r2),
              1e-9 * (double)sqrtl(r2) + 16 * DBL_EPSILON * (double)nj);
  assert_true(AJA[1][1] >= AJA[2][2] - 16 * DBL_EPSILON * nj);
  return nj > 0 ? (double)(sqrtl(r2) / nj) : 0.0;
}

/* The same on a bt_eval result. */
static inline double fc_check_result(const bt_eval_result *r) {
  return fc_check_frame((const double(*)[3])r->inertia, r->mpa, r->principal_moments,
                        (const double(*)[3])r->principal_axes);
}

#endif
