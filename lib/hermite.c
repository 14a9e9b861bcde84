/* Cubic Hermite kernels over knot vectors stored in a table: segment
 * search, evaluation, and the monotone rules the loader enforces. */
#include <math.h>

#include "bt_internal.h"

bti_seg bti_find_seg(const unsigned char *knots, uint32_t n, double x) {
  bti_seg s;
  uint32_t base = 0, len = n; /* x[base] <= x; the answer is in [base, base + len) */
  int it;
  double x0 = bti_rd_f64(knots), xn = bti_rd_f64(knots + 8u * (n - 1u));
  if (!(x > x0)) x = x0; /* also maps NaN to the first knot */
  if (x > xn) x = xn;
  /* The last knot <= x, by halving without a data-dependent branch (the
   * step is a conditional move): the count of halvings depends on n alone,
   * ceil(log2 n) <= 10 for BT_MAX_KNOTS, so the branch predictor learns
   * it.  32 halvings cover any uint32 count; the bound never ends the loop
   * (coverage: never taken). */
  for (it = 0; it < 32 && len > 1u; it++) {
    const uint32_t half = len / 2u;
    base = bti_rd_f64(knots + 8u * (base + half)) <= x ? base + half : base;
    len -= half;
  }
  /* x = x[n-1] lands on the last knot: its segment is the one before */
  s.k = base < n - 1u ? base : n - 2u;
  x0 = bti_rd_f64(knots + 8u * s.k);
  s.h = bti_rd_f64(knots + 8u * (s.k + 1u)) - x0;
  /* x[k] <= x <= x[k + 1], and rounded subtraction is monotone, so
   * 0 <= x - x0 <= h and t is in [0, 1] exactly: no clamp is needed. */
  s.t = (x - x0) / s.h;
  return s;
}

/* The rules, exactly as the writer enforces them (FORMAT.md sec. 5): values
 * ordered by `sign`, derivatives of that sign, |dy| <= 3 |secant| of each
 * neighbouring interval (so dy = 0 next to a flat interval).  The secant is
 * (double(y1) - double(y0)) / (x1 - x0) in binary64 on both sides. */
uint32_t bti_check_monotone(const unsigned char *knots, const unsigned char *coef, uint32_t n,
                            int sign) {
  uint32_t k;
  double sg = (double)sign, prev_bound = HUGE_VAL;
  for (k = 0; k < n; k++) {
    double y = bti_rd_f32(coef + 8u * k), d = bti_rd_f32(coef + 8u * k + 4u);
    double bound = HUGE_VAL;
    if (k + 1u < n) {
      double y1 = bti_rd_f32(coef + 8u * (k + 1u));
      double sec = (y1 - y) / (bti_rd_f64(knots + 8u * (k + 1u)) - bti_rd_f64(knots + 8u * k));
      if (sg * (y1 - y) < 0.0) return k;
      bound = 3.0 * fabs(sec);
    }
    if (sg * d < 0.0) return k;
    if (fabs(d) > bound || fabs(d) > prev_bound) return k;
    prev_bound = bound;
  }
  return BT_NO_INDEX;
}
