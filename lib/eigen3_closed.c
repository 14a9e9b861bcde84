/* Closed-form symmetric 3x3 eigen-decomposition, bt_eval's solver (the
 * public bt_eigen_sym3 stays cyclic Jacobi, the reference it is tested
 * against).  A fixed sequence of operations, no loop, no libm call but
 * sqrt on the path tables take:
 *   1. B = (A - qI) / p with q = tr(A)/3, p^2 = tr((A - qI)^2)/6: the
 *      eigenvalues of B are 2 cos(theta + 2 pi k / 3), theta = acos(r)/3,
 *      r = det(B)/2 (Smith's closed form).  For r >= 0 the largest
 *      eigenvalue is the one set apart from the other two (its gap is
 *      >= sqrt(3), at least the other gap), for r < 0 the smallest; only
 *      that one, mu, is taken from the formula, and only approximately:
 *      cos(acos|r|/3) by a degree-5 fit, within 6.6e-7.
 *   2. Its vector: the adjugate of M = B - mu I is
 *      sum_k prod_{j != k} (mu_j - mu) v_k v_k^T, whose v_1 term outweighs
 *      the others by a factor >= sqrt(3) / |mu_1 - mu|, > 10^6.  The
 *      adjugate's largest column, multiplied by the adjugate twice more
 *      (two steps of inverse iteration, in closed form), leaves the other
 *      components below 1e-18 of v_1: it is v_1 to rounding.
 *   3. The other two live in the plane orthogonal to v_1: A restricted to
 *      an orthogonal basis (u, x) of the plane is 2x2, solved exactly as
 *      one Jacobi rotation would (the same smaller rotation angle, the
 *      same eigenvalues mean -+ sign(h) rho).  Two nearly equal moments (a
 *      spinning spacecraft's transverse pair) are split as accurately as
 *      by Jacobi, which the trigonometric formula alone would not do (its
 *      error there grows like sqrt(eps) p).  The first eigenvalue is the
 *      trace less these two.
 * Cost: 4 square roots and 3 divisions, against Jacobi's 4 per rotation
 * (docs/api.md: timings; tests/lib/test_eigen_closed.c: accuracy). */
#include <math.h>

#include "bt_internal.h"

/* Entries of a symmetric 3x3: xx yy zz xy xz yz. */
typedef struct sym3 {
  double xx, yy, zz, xy, xz, yz;
} sym3;

typedef struct vec3 {
  double x, y, z;
} vec3;

static inline double max2(double x, double y) {
  return x > y ? x : y;
}
static inline vec3 mul_sym(const sym3 *a, vec3 v) {
  vec3 r;
  r.x = a->xx * v.x + a->xy * v.y + a->xz * v.z;
  r.y = a->xy * v.x + a->yy * v.y + a->yz * v.z;
  r.z = a->xz * v.x + a->yz * v.y + a->zz * v.z;
  return r;
}
static inline double dot3(vec3 a, vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

/* cos(acos(r) / 3) for r in [0, 1], within 6.6e-7 (on 10^5 points): the
 * degree-5 interpolant at the Chebyshev nodes of [0, 1], in Estrin's
 * scheme (shorter dependency chain).  Step 2 needs |error| << 1e-3 only;
 * test_eigen_closed checks the end result. */
static inline double cos_third_acos_approx(double r) {
  const double r2 = r * r;
  const double a = 0.8660260610588332 + 0.16661885651503525 * r;
  const double b = -0.04752501393243387 + 0.021899627345142326 * r;
  const double c = -0.008966451200155465 + 0.0019473016104158958 * r;
  return a + r2 * (b + r2 * c);
}

/* The eigenvector of the eigenvalue set apart, unnormalised (|y| >= 1):
 * steps 1 and 2 on the shifted, scaled matrix b. */
static vec3 isolated_vector(const sym3 *b) {
  const double det = b->xx * (b->yy * b->zz - b->yz * b->yz) -
                     b->xy * (b->xy * b->zz - b->yz * b->xz) +
                     b->xz * (b->xy * b->yz - b->yy * b->xz);
  const double r = 0.5 * det, ar = fabs(r);
  /* |r| <= 1 in exact arithmetic; rounding may step just outside */
  const double c = cos_third_acos_approx(ar < 1.0 ? ar : 1.0);
  const double mu = r >= 0.0 ? 2.0 * c : -2.0 * c;
  const double mxx = b->xx - mu, myy = b->yy - mu, mzz = b->zz - mu;
  sym3 adj;
  vec3 y;
  adj.xx = myy * mzz - b->yz * b->yz;
  adj.yy = mxx * mzz - b->xz * b->xz;
  adj.zz = mxx * myy - b->xy * b->xy;
  adj.xy = b->xz * b->yz - b->xy * mzz;
  adj.xz = b->xy * b->yz - b->xz * myy;
  adj.yz = b->xy * b->xz - mxx * b->yz;
  /* The column of the largest diagonal entry, that of v_1's largest
   * component: its norm is >= 3 * 1/3 before the two steps, which only
   * grow it (the factor on v_1 is >= 3 each). */
  if (adj.xx >= adj.yy && adj.xx >= adj.zz)
    y.x = adj.xx, y.y = adj.xy, y.z = adj.xz;
  else if (adj.yy >= adj.zz)
    y.x = adj.xy, y.y = adj.yy, y.z = adj.yz;
  else
    y.x = adj.xz, y.y = adj.yz, y.z = adj.zz;
  return mul_sym(&adj, mul_sym(&adj, y));
}

/* Steps 2 and 3 from y, the unnormalised eigenvector of b's isolated
 * eigenvalue: the three unit vectors, and the eigenvalues of b in the
 * plane.  Nothing waits on |y|: u = y x e_k and x = y x u are orthogonal
 * to y and to each other, |x| = |y| |u|, and the 2x2 of b on (u/|u|,
 * x/|x|), times |y|^2 |u|^2, is [[|y|^2 u.bu, |y| x.bu], [., x.bx]]: its
 * rotation needs (x.bu)^2 |y|^2 and the sign of x.bu only.  All of it in
 * b's unit scale (|b| <= sqrt 6, |y| < 10^4): no square can overflow. */
static void eigen_vectors(const sym3 *b, vec3 y, double mu[2], vec3 v[3]) {
  const double y2 = dot3(y, y), sy = 1.0 / sqrt(y2);
  vec3 u, x, bu, bx;
  double pp, pq, qq, h, rho, g, u2, s, iyu;
  if (fabs(y.x) > fabs(y.y)) /* u = y x e_y or y x e_x: |u|^2 >= y2 / 2 */
    u.x = -y.z, u.y = 0.0, u.z = y.x;
  else
    u.x = 0.0, u.y = y.z, u.z = -y.y;
  x.x = y.y * u.z - y.z * u.y;
  x.y = y.z * u.x - y.x * u.z;
  x.z = y.x * u.y - y.y * u.x;
  u2 = dot3(u, u);
  bu = mul_sym(b, u);
  bx = mul_sym(b, x);
  pp = y2 * dot3(u, bu); /* the 2x2 times |y|^2 |u|^2, off-diagonal / |y| */
  pq = dot3(x, bu);
  qq = dot3(x, bx);
  h = 0.5 * (qq - pp);
  rho = sqrt(h * h + y2 * (pq * pq));
  /* Jacobi's rotation (tan of the smaller angle = +-|y| pq / g, + when
   * h >= 0); on (u, x) unnormalised the |y| cancels: v ~ g u -+ pq x */
  g = fabs(h) + rho;
  if (g == 0.0) g = 1.0; /* the 2x2 is a multiple of I: u and x as they are */
  if (h < 0.0) pq = -pq;
  s = 1.0 / sqrt(u2 * (g * g + y2 * (pq * pq)));
  iyu = 1.0 / (y2 * u2); /* one division for both */
  mu[0] = (0.5 * (pp + qq) - (h >= 0.0 ? rho : -rho)) * iyu;
  mu[1] = (0.5 * (pp + qq) + (h >= 0.0 ? rho : -rho)) * iyu;
  v[0].x = y.x * sy, v[0].y = y.y * sy, v[0].z = y.z * sy;
  v[1].x = (g * u.x - pq * x.x) * s, v[1].y = (g * u.y - pq * x.y) * s;
  v[1].z = (g * u.z - pq * x.z) * s;
  /* the other vector: |y| pq u + g x, over the same norm times |y| */
  v[2].x = (y2 * pq * u.x + g * x.x) * s * sy, v[2].y = (y2 * pq * u.y + g * x.y) * s * sy;
  v[2].z = (y2 * pq * u.z + g * x.z) * s * sy;
}

/* Column j of vec: v signed so its largest-magnitude component is positive
 * (the first of equal magnitudes), as bt_eigen_sym3. */
static void put_column(double vec[3][3], int j, vec3 v) {
  const double ax = fabs(v.x), ay = fabs(v.y), az = fabs(v.z);
  const double big = ay > ax ? (az > ay ? v.z : v.y) : (az > ax ? v.z : v.x);
  const double sg = big < 0.0 ? -1.0 : 1.0;
  vec[0][j] = sg * v.x;
  vec[1][j] = sg * v.y;
  vec[2][j] = sg * v.z;
}

/* Descending, by a three-element sorting network on indices. */
static void sorted_out(const double lam[3], const vec3 v[3], double w[3], double vec[3][3]) {
  int i0 = 0, i1 = 1, i2 = 2, tmp;
  if (lam[i0] < lam[i1]) tmp = i0, i0 = i1, i1 = tmp;
  if (lam[i1] < lam[i2]) tmp = i1, i1 = i2, i2 = tmp;
  if (lam[i0] < lam[i1]) tmp = i0, i0 = i1, i1 = tmp;
  w[0] = lam[i0], w[1] = lam[i1], w[2] = lam[i2];
  put_column(vec, 0, v[i0]);
  put_column(vec, 1, v[i1]);
  put_column(vec, 2, v[i2]);
}

/* The entries, checked and scaled: BT_OK with *e the power of two taken
 * out (0 unless the largest entry is outside (2^-300, 2^300)), or
 * BT_E_INPUT_NONFINITE. */
static int checked_scaled(const double m[3][3], sym3 *a, int *e) {
  double mx;
  a->xx = m[0][0], a->yy = m[1][1], a->zz = m[2][2], a->xy = m[0][1], a->xz = m[0][2],
  a->yz = m[1][2];
  *e = 0;
  if (!(isfinite(a->xx) && isfinite(a->yy) && isfinite(a->zz) && isfinite(a->xy) &&
        isfinite(a->xz) && isfinite(a->yz)))
    return BT_E_INPUT_NONFINITE;
  mx = max2(max2(max2(fabs(a->xx), fabs(a->yy)), max2(fabs(a->zz), fabs(a->xy))),
            max2(fabs(a->xz), fabs(a->yz)));
  /* Far from 1, scale by a power of two (exact): no square below can
   * overflow or sink into subnormals.  Inertia in kg m^2 never takes
   * this path. */
  if (mx != 0.0 && !(mx > 0x1p-300 && mx < 0x1p300)) {
    (void)frexp(mx, e);
    a->xx = ldexp(a->xx, -*e), a->yy = ldexp(a->yy, -*e), a->zz = ldexp(a->zz, -*e);
    a->xy = ldexp(a->xy, -*e), a->xz = ldexp(a->xz, -*e), a->yz = ldexp(a->yz, -*e);
  }
  return BT_OK;
}

/* q = tr(A)/3, B = A - qI on the diagonal, p2 = tr(B^2)/6. */
static double shifted(const sym3 *a, sym3 *b, double *q) {
  *q = (a->xx + a->yy + a->zz) * (1.0 / 3.0);
  b->xx = a->xx - *q, b->yy = a->yy - *q, b->zz = a->zz - *q;
  return (b->xx * b->xx + b->yy * b->yy + b->zz * b->zz +
          2.0 * (a->xy * a->xy + a->xz * a->xz + a->yz * a->yz)) *
         (1.0 / 6.0);
}

int bti_eigen_closed(const double m[3][3], double w[3], double vec[3][3]) {
  sym3 a, b;
  vec3 v[3];
  double lam[3], q, p2, fro;
  int e = 0;
  a.xx = m[0][0], a.yy = m[1][1], a.zz = m[2][2], a.xy = m[0][1], a.xz = m[0][2], a.yz = m[1][2];
  p2 = shifted(&a, &b, &q);
  /* 6 p2 + 3 q^2 is the sum of the squared entries: inside (2^-600,
   * 2^600) every entry is finite and below 2^300 and the matrix is not
   * zero, so the checks and the scaling have nothing to do.  Anything
   * else (NaN, inf, extreme scales, zero) takes them. */
  fro = 6.0 * p2 + 3.0 * (q * q);
  if (!(fro > 0x1p-600 && fro < 0x1p600)) {
    if (checked_scaled(m, &a, &e) != BT_OK) return BT_E_INPUT_NONFINITE;
    p2 = shifted(&a, &b, &q);
  }
  if (p2 == 0.0) { /* A = qI (or zero): every vector is a vector */
    v[0].x = 1.0, v[0].y = 0.0, v[0].z = 0.0;
    v[1].x = 0.0, v[1].y = 1.0, v[1].z = 0.0;
    v[2].x = 0.0, v[2].y = 0.0, v[2].z = 1.0;
    lam[0] = lam[1] = lam[2] = q;
  } else {
    const double ip = 1.0 / sqrt(p2);
    b.xx *= ip, b.yy *= ip, b.zz *= ip, b.xy = a.xy * ip, b.xz = a.xz * ip, b.yz = a.yz * ip;
    eigen_vectors(&b, isolated_vector(&b), lam + 1, v);
    lam[1] = q + lam[1] * (p2 * ip), lam[2] = q + lam[2] * (p2 * ip); /* p = p2 / sqrt(p2) */
    /* the trace: as accurate as a Rayleigh quotient (eps |A|), cheaper */
    lam[0] = (a.xx + a.yy + a.zz) - (lam[1] + lam[2]);
  }
  if (e != 0) lam[0] = ldexp(lam[0], e), lam[1] = ldexp(lam[1], e), lam[2] = ldexp(lam[2], e);
  sorted_out(lam, v, w, vec);
  return BT_OK;
}
