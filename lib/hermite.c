/* Cubic Hermite kernels over knot vectors stored in a table: segment
 * search, evaluation, and the monotone rules the loader enforces. */
#include <math.h>

#include "bt_internal.h"

bti_seg bti_find_seg(const unsigned char *knots, uint32_t n, double x) {
  bti_seg s;
  uint32_t lo = 0, hi = n - 1u; /* invariant: x[lo] <= x < x[hi] or clamp */
  int it;
  double x0 = bti_rd_f64(knots), xn = bti_rd_f64(knots + 8u * (n - 1u));
  if (!(x > x0)) x = x0; /* also maps NaN to the first knot */
  if (x > xn) x = xn;
  /* 32 halvings cover any uint32 count; BT_MAX_KNOTS needs 10, so the
   * count is a stated bound that never ends the loop (coverage: never
   * taken). */
  for (it = 0; it < 32 && hi - lo > 1u; it++) {
    uint32_t mid = lo + (hi - lo) / 2u;
    if (bti_rd_f64(knots + 8u * mid) <= x)
      lo = mid;
    else
      hi = mid;
  }
  s.k = lo;
  x0 = bti_rd_f64(knots + 8u * lo);
  s.h = bti_rd_f64(knots + 8u * (lo + 1u)) - x0;
  /* x[lo] <= x <= x[lo + 1] (the search ends with hi = lo + 1), and
   * rounded subtraction is monotone, so 0 <= x - x0 <= h and t is in
   * [0, 1] exactly: no clamp is needed. */
  s.t = (x - x0) / s.h;
  return s;
}

void bti_hermite(const bti_seg *s, double y0, double d0, double y1, double d1, double *y,
                 double *dy) {
  double t = s->t, h = s->h, t2 = t * t, t3 = t2 * t;
  double h00 = 2.0 * t3 - 3.0 * t2 + 1.0, h10 = t3 - 2.0 * t2 + t;
  double h01 = -2.0 * t3 + 3.0 * t2, h11 = t3 - t2;
  *y = h00 * y0 + h10 * h * d0 + h01 * y1 + h11 * h * d1;
  *dy = (6.0 * t2 - 6.0 * t) * (y0 - y1) / h + (3.0 * t2 - 4.0 * t + 1.0) * d0 +
        (3.0 * t2 - 2.0 * t) * d1;
}

void bti_curve_on_seg(const bt_table *t, const bt_boom_view *b, uint32_t mode, uint32_t q,
                      const bti_seg *s, double *y, double *dy) {
  const unsigned char *c = t->bytes + bti_coef_at(b, mode, q, s->k);
  bti_hermite(s, bti_rd_f32(c), bti_rd_f32(c + 4), bti_rd_f32(c + 8), bti_rd_f32(c + 12), y, dy);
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
