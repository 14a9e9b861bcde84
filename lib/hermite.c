/* Cubic Hermite kernels over knot vectors stored in a table: segment
 * search, evaluation, and the monotone rules the loader enforces. */
#include <math.h>

#include "bt_internal.h"

/* Up to this many knots the segment search counts instead of halving. */
#define BTI_LINEAR_KNOTS 40u

bti_seg bti_find_seg(const unsigned char *knots, uint32_t n, double x) {
  uint32_t base = 0, len = n; /* x[base] <= x; the answer is in [base, base + len) */
  const double x0 = bti_rd_f64(knots), xn = bti_rd_f64(knots + 8u * (n - 1u));
  if (!(x > x0)) x = x0; /* also maps NaN to the first knot */
  if (x > xn) x = xn;
  if (n <= BTI_LINEAR_KNOTS) {
    /* Few knots (the shipped tables have 19 to 27 a boom): count the knots
     * <= x among the candidates 1 .. n-2, first every fourth (which block
     * of four), then the three inside that block: n/4 + 3 compares, each
     * independent of the others within its pass, where a binary search
     * chains a load and a compare per step. */
    const uint32_t last = n - 1u;
    uint32_t k, b;
    for (k = 4; k < last; k += 4u) base += bti_rd_f64(knots + 8u * k) <= x ? 4u : 0u;
    /* b <= n - 2; an index past n - 2 reads the last knot instead, which
     * counts only for x = x[n-1], whose segment is the last either way */
    b = base;
    base += bti_rd_f64(knots + 8u * (b + 1u)) <= x;
    base += bti_rd_f64(knots + 8u * (b + 2u < last ? b + 2u : last)) <= x;
    base += bti_rd_f64(knots + 8u * (b + 3u < last ? b + 3u : last)) <= x;
  } else {
    /* The last knot <= x, by halving without a data-dependent branch (the
     * step is a conditional move): the count of halvings depends on n
     * alone, ceil(log2 n) <= 10 for BT_MAX_KNOTS.  32 halvings cover any
     * uint32 count; the bound never ends the loop (coverage: never taken). */
    int it;
    for (it = 0; it < 32 && len > 1u; it++) {
      const uint32_t half = len / 2u;
      base = bti_rd_f64(knots + 8u * (base + half)) <= x ? base + half : base;
      len -= half;
    }
  }
  /* x = x[n-1] lands on the last knot: its segment is the one before.
   * x[k] <= x <= x[k + 1], and rounded subtraction is monotone, so
   * 0 <= x - x[k] <= h: t stays in [0, 1] exactly. */
  return bti_seg_of(knots, base < n - 1u ? base : n - 2u, x);
}

#ifndef BT_NO_SEG_INDEX
/* One pass over the knots in cell order: knot j's cell never decreases
 * with j, so the knots of cell c follow those of every earlier cell and
 * the inner loop, bounded by n, consumes each knot once over all cells. */
void bti_seg_index(bt_table *t, uint32_t i) {
  const bt_boom_view *b = &t->boom[i];
  const unsigned char *knots = t->bytes + b->knots_offset;
  bt_seg_index *ix = &t->seg[i];
  const uint32_t n = b->n_knots;
  uint32_t c, j = 1;
  ix->scale = (double)BT_SEG_CELLS / b->length_m;
  for (c = 0; c < BT_SEG_CELLS; c++) {
    const uint32_t before = j - 1u; /* knots 1 .. j-1: earlier cells */
    while (j < n && bti_seg_cell(ix, bti_rd_f64(knots + 8u * j)) == c) j++;
    ix->cell[c] = (uint16_t)(before | (j - 1u - before >= 2u ? BT_SEG_CROWDED : 0u));
  }
}
#endif

/* |d| > 3 |dy / h|, evaluated as the rule states it, 3.0 * (|dy| / h) in
 * binary64, but without the division where the product |d| h against 3
 * |dy| decides with a margin of 2^-40 (far beyond the 4 roundings the two
 * forms differ by; no product can overflow or go subnormal: |d|, |dy| are
 * float32 values or their differences, h >= BT_MIN_SPACING_M).  The loader
 * checks every knot of every curve, and a division costs as much as the
 * rest of the check. */
static int exceeds(double ad, double ady, double h) {
  const double m = ad * h, r = 3.0 * ady;
  if (m <= r * (1.0 - 0x1p-40)) return 0;
  if (m >= r * (1.0 + 0x1p-40)) return 1;
  return ad > 3.0 * (ady / h);
}

/* The rules, exactly as the writer enforces them (FORMAT.md sec. 5): values
 * ordered by `sign`, derivatives of that sign, |dy| <= 3 |secant| of each
 * neighbouring interval (so dy = 0 next to a flat interval).  The secant is
 * (double(y1) - double(y0)) / (x1 - x0) in binary64 on both sides. */
uint32_t bti_check_monotone(const unsigned char *knots, const unsigned char *coef, uint32_t n,
                            int sign) {
  uint32_t k;
  const double sg = (double)sign;
  double prev_dy = 0.0, prev_h = 1.0;
  for (k = 0; k < n; k++) {
    const double y = bti_rd_f32(coef + 8u * k), d = bti_rd_f32(coef + 8u * k + 4u);
    const double ad = fabs(d);
    if (sg * d < 0.0) return k;
    if (k > 0 && exceeds(ad, prev_dy, prev_h)) return k;
    if (k + 1u < n) {
      const double dy = bti_rd_f32(coef + 8u * (k + 1u)) - y;
      const double h = bti_rd_f64(knots + 8u * (k + 1u)) - bti_rd_f64(knots + 8u * k);
      if (sg * dy < 0.0) return k;
      prev_dy = fabs(dy);
      prev_h = h;
      if (exceeds(ad, prev_dy, h)) return k;
    }
  }
  return BT_NO_INDEX;
}
