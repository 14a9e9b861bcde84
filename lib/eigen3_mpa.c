/* Principal moments and axes of the tabulated tensor J about the MPA from
 * the tabulated tilt: bt_eval's and bt_eval_fuel's solver.
 *
 * Why the tilt's axis and not the tensor's own eigenvector: the tilt and
 * the tensor are separate fits, and the MPA a user steers by is the
 * tilt's (its budget is the one the table is validated against).  The two
 * agree to 1.4e-6 rad on the shipped tables.  The returned frame takes the
 * tilt's axis m as column 0, so `mpa` and `principal_axes` never disagree,
 * and what that costs in consistency is stated exactly (docs/api.md; tests
 * in tests/lib/test_principal.c): in the frame A = [m, a1, a2], A^T J A is
 * diagonal but for the MPA's row, whose two entries have the root-sum-
 * square r = |J m - (m^T J m) m|, the tilt's residual as an eigenvector.
 *
 *   1. An orthogonal basis of the plane orthogonal to t = (tx, ty, 1) that
 *      needs no square root: f1 = (1, 0, -tx), f2 = t x f1 = (-tx ty,
 *      1 + tx^2, -ty), |f1|^2 = N1 = 1 + tx^2, |f2|^2 = N1 n2, n2 = |t|^2.
 *   2. J in the orthonormal basis (m, f1/|f1|, f2/|f2|): a = m.Jm, b (the
 *      MPA's row), the 2x2 block P.  The transverse axes a1, a2 are P's
 *      eigenvectors, by one exact 2x2 rotation (Jacobi's smaller angle).
 *   3. The moments are J's own eigenvalues.  J's transverse eigenvalues l
 *      are those of the Schur complement P - b b^T / (a - l); taking for l
 *      P's eigenvalue pi errs by (r/d)^2 |l - pi| <= (r/d)^4 d, d = a - pi.
 *      The largest moment is the trace less the other two.  Within r <=
 *      1e-4 d that is below 1e-16 d: as accurate as an eigen-solve (within
 *      a few eps |J| of bt_eigen_sym3, test_principal).  Beyond it (a tilt
 *      inconsistent with its tensor, as the test fixture's, 3.4e-2 rad) the
 *      moments come from bt_eigen_sym3.
 * Everything in steps 2 and 3 is carried multiplied by |f2|^2 = N1 n2 (the
 * P block), so no step waits on |m| or |f1|: 4 square roots and 2
 * divisions in all, no loop, where the eigen-solve it replaces took 4 and
 * 3 after the MPA's own (docs/api.md: timings). */
#include <math.h>

#include "bt_internal.h"

/* Beyond this tilt residual, relative to the gap, the Schur step is not
 * within an ulp: (1e-4)^4 = 1e-16. */
#define BTI_MPA_FAST_RESIDUAL 1e-4

/* J in the basis of step 1, unnormalised: T = t.Jt, B = (f1.Jt, f2.Jt),
 * F = (f1.Jf1, f2.Jf1, f2.Jf2). */
typedef struct frame_q {
  double tx, ty, n2, n1, T, b1, b2, f11, f12, f22, tr;
} frame_q;

/* ... of J, with its trace; tilt and
 * tensor read from the tabulated quantities v (pair-grid order), which
 * have long been written when the caller's copy of J has just been. */
static frame_q project(const double v[BT_PQ_COUNT]) {
  const double tx = v[BT_PQ_TX], ty = v[BT_PQ_TY];
  const double xx = v[BT_PQ_JXX], yy = v[BT_PQ_JYY], zz = v[BT_PQ_JZZ], xy = v[BT_PQ_JXY],
               xz = v[BT_PQ_JXZ], yz = v[BT_PQ_JYZ];
  const double n1 = 1.0 + tx * tx, f2x = -tx * ty, f2z = -ty; /* f2 = (f2x, n1, f2z) */
  const double ux = xx * tx + xy * ty + xz, uy = xy * tx + yy * ty + yz,
               uz = xz * tx + yz * ty + zz;
  const double g1x = xx - tx * xz, g1y = xy - tx * yz, g1z = xz - tx * zz; /* J f1 */
  const double g2x = xx * f2x + xy * n1 + xz * f2z, g2y = xy * f2x + yy * n1 + yz * f2z,
               g2z = xz * f2x + yz * n1 + zz * f2z; /* J f2 */
  frame_q q;
  q.tx = tx, q.ty = ty, q.n1 = n1, q.n2 = n1 + ty * ty, q.tr = xx + yy + zz;
  q.T = tx * ux + ty * uy + uz;
  q.b1 = ux - tx * uz;
  q.b2 = f2x * ux + n1 * uy + f2z * uz;
  q.f11 = g1x - tx * g1z;
  q.f12 = f2x * g1x + n1 * g1y + f2z * g1z;
  q.f22 = f2x * g2x + n1 * g2y + f2z * g2z;
  return q;
}

/* The larger (hi = 1) or smaller transverse moment, times N1 n2 dsc, from
 * the Schur complement at the gap dsc = (a - pi) N1 n2: its block, times
 * N1 n2 dsc, is [[n2 (f11 dsc - b1^2 n1), n (f12 dsc - b1 b2 n1)], [.,
 * f22 dsc - b2^2 n1]] (n = sqrt(n2) enters squared only).  Multiplied
 * rather than divided by dsc, so the division runs beside the root. */
static double schur_moment(const frame_q *q, double dsc, int hi) {
  const double s11 = q->n2 * (q->f11 * dsc - q->b1 * q->b1 * q->n1);
  const double s22 = q->f22 * dsc - q->b2 * q->b2 * q->n1;
  const double x = q->f12 * dsc - q->b1 * q->b2 * q->n1, h = 0.5 * (s22 - s11);
  const double rho = sqrt(h * h + q->n2 * (x * x)), mean = 0.5 * (s11 + s22);
  return hi ? mean + rho : mean - rho;
}

/* Column j of vec: v signed so its largest-magnitude component is positive
 * (the first of equal magnitudes), as bt_eigen_sym3. */
static void put_column(double vec[3][3], int j, double x, double y, double z) {
  const double ax = fabs(x), ay = fabs(y), az = fabs(z);
  const double big = ay > ax ? (az > ay ? z : y) : (az > ax ? z : x);
  const double sg = big < 0.0 ? -1.0 : 1.0;
  vec[0][j] = sg * x;
  vec[1][j] = sg * y;
  vec[2][j] = sg * z;
}

/* Step 2's rotation, times N1 n2: P's block is [[f11 n2, f12 n], [., f22]]
 * (n = |t| = n2 m_z); h, rho and g = |h| + rho as in a Jacobi rotation.
 * The axis of the larger eigenvalue is (f12 n, g) or (g, f12 n) in
 * (f1/|f1|, f2/|f2|), whichever has no cancellation, of squared norm g^2 +
 * f12^2 n2.  Writes columns 1 and 2, and P's eigenvalues times N1 n2;
 * returns the inverse of the norm times |f1|, finite and nonzero unless
 * the squares overflowed or vanished (then the components may be NaN or
 * infinite). */
static double transverse_axes(const frame_q *q, double mz, double vec[3][3], double pi[2]) {
  const double p11 = q->f11 * q->n2, h = 0.5 * (q->f22 - p11);
  const double rho = sqrt(h * h + q->n2 * (q->f12 * q->f12)), mean = 0.5 * (p11 + q->f22);
  const double txy = q->tx * q->ty;
  double g = fabs(h) + rho, p = q->f12 * (q->n2 * mz), in, x, y, y2, x2, nn;
  int j;
  if (g == 0.0) g = 1.0, p = 0.0; /* P is a multiple of I: f2, f1 as they are */
  /* one root for the norm and |f1|, 1/sqrt(nn) as sqrt(nn) / nn: the root
   * and the division run side by side */
  nn = q->n1 * (g * g + p * p);
  in = sqrt(nn) * (1.0 / nn);
  x = (h >= 0.0 ? p : g) * in, y = (h >= 0.0 ? g : p) * in; /* the larger, over |f1| */
  y2 = y * mz, x2 = x * mz;                                 /* over |f2| = |f1| n */
  /* column j from (a, b) = (x, y2), then (-y, x2): one copy in the code */
  for (j = 1; j < 3; j++) {
    const double a = j == 1 ? x : -y, b = j == 1 ? y2 : x2;
    put_column(vec, j, a - b * txy, b * q->n1, -a * q->tx - b * q->ty);
  }
  pi[0] = mean + rho;
  pi[1] = mean - rho;
  return in;
}

/* What principal() found: the moments (fast path), or only the frame. */
#define BTI_FRAME_ONLY 1

/* Steps 1 to 3 on v's J: the frame into vec always; the moments
 * into w and BT_OK on the fast path, else BTI_FRAME_ONLY with w untouched;
 * BT_E_DEGENERATE where squares over- or underflowed. */
static int principal(const double v[BT_PQ_COUNT], const double m[3], double w[3],
                     double vec[3][3]) {
  const frame_q q = project(v);
  double pi[2], d0, d1;
  int i, rc = BTI_FRAME_ONLY;
  const double norm = transverse_axes(&q, m[2], vec, pi);
  for (i = 0; i < 3; i++) vec[i][0] = m[i];
  /* NaN, overflow or underflow (|J| beyond about 1e150 or below 1e-150)
   * shows in the rotation's norm or in the moments; with that norm finite
   * and nonzero every axis component is at most 1 */
  if (!(bti_finite(norm) && norm != 0.0)) return BT_E_DEGENERATE;
  d0 = q.T * q.n1 - pi[0]; /* (a - pi) N1 n2 */
  d1 = q.T * q.n1 - pi[1];
  /* the gap well above the trace's rounding (so the largest moment, the
   * trace less the others, stays the largest), the residual within 1e-4
   * of it */
  if (d0 > 1e-8 * fabs(q.tr) * (q.n1 * q.n2) &&
      (q.b1 * q.b1 * q.n2 + q.b2 * q.b2) * q.n1 <=
          (BTI_MPA_FAST_RESIDUAL * BTI_MPA_FAST_RESIDUAL) * (d0 * d0)) {
    /* one division for 1 / (N1 n2 d0) and 1 / (N1 n2 d1) */
    const double r = 1.0 / (d0 * d1 * (q.n1 * q.n2));
    const double hi = schur_moment(&q, d0, 1) * (d1 * r);
    const double lo = schur_moment(&q, d1, 0) * (d0 * r);
    /* each within (r/d)^4 d of its eigenvalue: keep them ordered */
    w[1] = hi > lo ? hi : lo;
    w[2] = hi > lo ? lo : hi;
    w[0] = q.tr - (w[1] + w[2]);
    rc = bti_finite(w[0]) && bti_finite(w[1]) && bti_finite(w[2]) ? BT_OK : BT_E_DEGENERATE;
  }
  return rc;
}

int bti_principal_from_mpa(const double v[BT_PQ_COUNT], const double J[3][3], const double m[3],
                           double w[3], double vec[3][3]) {
  double vs[BT_PQ_COUNT];
  const double *vp = v; /* v, or its copy with J scaled */
  int e = 0, rc = principal(v, m, w, vec);
  if (rc == BT_E_DEGENERATE) {
    double mx = 0.0, sc;
    int i, j;
    /* Finite entries whose squares over- or underflow: once more with J
     * scaled by a power of two (exact), the moments scaled back.  Inertia
     * in kg m^2 never takes this path; a tilt whose powers overflow (an
     * MPA within about 1e-15 rad of the XY plane) stays degenerate. */
    for (i = 0; i < 3; i++)
      for (j = 0; j < 3; j++) mx = fabs(J[i][j]) > mx ? fabs(J[i][j]) : mx;
    if (!bti_finite(mx) || mx == 0.0) return BT_E_DEGENERATE;
    (void)frexp(mx, &e);
    sc = ldexp(1.0, -e);
    for (i = 0; i < BT_PQ_COUNT; i++) vs[i] = i >= BT_PQ_JXX ? v[i] * sc : v[i];
    vp = vs;
    rc = principal(vp, m, w, vec);
    if (rc == BT_OK)
      for (i = 0; i < 3; i++) w[i] = ldexp(w[i], e);
  }
  if (rc == BTI_FRAME_ONLY) {
    /* The tilt is not within 1e-4 of the gap of an eigenvector: the moments
     * from the eigen-solve (vec its scratch), from this frame (so the two
     * never share the stack), then the frame once more. */
    rc = bt_eigen_sym3(J, w, vec) == BT_OK && principal(vp, m, w, vec) == BTI_FRAME_ONLY
             ? BT_OK
             : BT_E_DEGENERATE;
  }
  return rc;
}
