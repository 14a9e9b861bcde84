/* The knot index of a boom (bt_table.seg, bti_boom_seg): for
 * every X the segment of a plain binary search over the knots, and t, h,
 * 1/h bit for bit those of bti_find_seg (the search it replaces on the
 * evaluation paths).  X: every knot and the doubles either side of it,
 * every cell boundary and its neighbours, random X, the ends, beyond them,
 * signed zeros and NaN.  Knot vectors: the shipped table's (loaded, so the
 * loader's index is the one checked), and hostile ones built here:
 * BT_MAX_KNOTS knots evenly and in clusters at the minimum spacing,
 * geometric spacing over 12 decades, knots on the cells' own boundaries,
 * the fewest knots, the longest and a very short boom. */
#include <stdlib.h>
#include <string.h>

#include "bt_test.h"
#include "knot_bytes.h"
#include "boomtab.h"
#include "../../lib/bt_internal.h" /* bti_boom_seg, bti_seg_index, bti_find_seg */
#include "../../tables/mms-like-f0.30.c"

static unsigned char kbuf[8u * BT_MAX_KNOTS];
static double kx[BT_MAX_KNOTS];

static double unit(uint64_t *s) {
  return (double)lcg(s) * (1.0 / 9007199254740992.0);
}

/* The reference: the last knot <= x by bisection (x[lo] <= x < x[hi]),
 * x clamped to the knots, the last knot's segment being the one before. */
static uint32_t bisect(const double *x, uint32_t n, double v) {
  uint32_t lo = 0, hi = n - 1u;
  if (!(v > x[0])) return 0;
  if (v >= x[n - 1u]) return n - 2u;
  while (hi - lo > 1u) {
    const uint32_t mid = lo + (hi - lo) / 2u;
    if (x[mid] <= v)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

/* Bitwise equality of two doubles (a difference of one ulp fails). */
static void assert_same_bits(double a, double b) {
  assert_memory_equal(&a, &b, sizeof a);
}

typedef struct probe {
  const bt_table *t;
  uint32_t boom;
  const bt_boom_view *b;
  const bt_seg_index *ix;
  const double *x; /* the boom's knots as doubles */
  long checked, fast;
} probe;

static void check_at(probe *p, double v) {
  const unsigned char *kn = p->t->bytes + p->b->knots_offset;
  const uint32_t n = p->b->n_knots;
  const bti_seg s = bti_boom_seg(p->t, p->boom, v);
  const bti_seg r = bti_find_seg(kn, n, v);
  double c = v;
  if (!(c > p->x[0])) c = p->x[0];
  if (c > p->x[n - 1u]) c = p->x[n - 1u];
  assert_int_equal(s.k, bisect(p->x, n, v));
  assert_int_equal(s.k, r.k);
  assert_same_bits(s.t, r.t);
  assert_same_bits(s.h, r.h);
  assert_same_bits(s.ih, r.ih);
  assert_true(s.t >= 0.0 && s.t <= 1.0);
  p->checked++;
  if (!(p->ix->cell[bti_seg_cell(p->ix, c)] & BT_SEG_CROWDED)) p->fast++;
}

/* Every knot and its neighbouring doubles, every cell boundary (as the
 * cell function sees it: X = c / scale) and its neighbours, random X
 * over [-L/10, 1.1 L], and the special values. */
static void check_boom(probe *p, uint64_t *seed) {
  const uint32_t n = p->b->n_knots;
  const double L = p->b->length_m;
  uint32_t k, c;
  int i;
  for (k = 0; k < n; k++) {
    double v = p->x[k];
    check_at(p, v);
    for (i = 0; i < 3; i++) v = nextafter(v, -HUGE_VAL), check_at(p, v);
    v = p->x[k];
    for (i = 0; i < 3; i++) v = nextafter(v, HUGE_VAL), check_at(p, v);
  }
  for (c = 0; c <= BT_SEG_CELLS; c++) {
    const double v = (double)c / p->ix->scale;
    check_at(p, v);
    check_at(p, nextafter(v, -HUGE_VAL));
    check_at(p, nextafter(v, HUGE_VAL));
  }
  for (i = 0; i < 20000; i++) check_at(p, L * (1.2 * unit(seed) - 0.1));
  check_at(p, 0.0);
  check_at(p, -0.0);
  check_at(p, -1e300);
  check_at(p, 1e300);
  check_at(p, -HUGE_VAL);
  check_at(p, HUGE_VAL);
  check_at(p, L);
  check_at(p, NAN);
  assert_int_equal(bti_boom_seg(p->t, p->boom, NAN).k, 0); /* NaN maps to the first knot */
}

/* A one-boom view of kx[0 .. n-1] (kx[0] = 0, kx[n-1] = L), its index
 * built as bt_table_load builds it; then every check.  Returns how many
 * of the look-ups took a cell's one-compare path. */
static double check_vector(uint32_t n, uint64_t *seed) {
  static bt_table t;
  probe p;
  uint32_t k;
  memset(&t, 0, sizeof t);
  for (k = 0; k < n; k++) put_f64(kbuf + 8u * k, kx[k]);
  for (k = 1; k < n; k++) assert_true(kx[k] > kx[k - 1u]);
  assert_true(kx[0] == 0.0);
  t.bytes = kbuf;
  t.boom[0].n_knots = n;
  t.boom[0].knots_offset = 0;
  t.boom[0].length_m = kx[n - 1u];
  bti_seg_index(&t, 0);
  p.t = &t;
  p.boom = 0;
  p.b = &t.boom[0];
  p.ix = &t.seg[0];
  p.x = kx;
  p.checked = p.fast = 0;
  check_boom(&p, seed);
  return (double)p.fast / (double)p.checked;
}

/* The loaded shipped table: every boom, and the index does its job there
 * (most X take the one-compare path; its knots crowd only near the tip). */
static void shipped_table(void **state) {
  static bt_table t;
  uint64_t seed = 7u;
  uint32_t i, k, crowded;
  (void)state;
  assert_int_equal(
      bt_table_load(&t, boomtab_table_mms_like_f0_30, (size_t)boomtab_table_mms_like_f0_30_len),
      BT_OK);
  for (i = 0; i < t.boom_count; i++) {
    probe p;
    p.t = &t;
    p.boom = i;
    p.b = &t.boom[i];
    p.ix = &t.seg[i];
    p.x = kx;
    p.checked = p.fast = 0;
    for (k = 0; k < p.b->n_knots; k++) kx[k] = bti_knot(&t, p.b, k);
    check_boom(&p, &seed);
    /* 19 knots: 7 even ones over the inner 97 % and 11 crowded into the
     * last 3 % (three cells of 64 at L/64 each) */
    for (k = 0, crowded = 0; k < BT_SEG_CELLS; k++) crowded += !!(p.ix->cell[k] & BT_SEG_CROWDED);
    assert_in_range(crowded, 1, 4);
    assert_true(p.fast > p.checked / 2);
  }
}

/* Evenly spaced knots, n from 2 (one segment) to BT_MAX_KNOTS (every cell
 * crowded: 16 knots a cell). */
static void even(void **state) {
  static const uint32_t counts[] = {2, 3, 4, 5, 19, 27, 63, 64, 65, 66, 129, 500, BT_MAX_KNOTS};
  uint64_t seed = 11u;
  size_t c;
  (void)state;
  for (c = 0; c < sizeof counts / sizeof counts[0]; c++) {
    const uint32_t n = counts[c];
    uint32_t k;
    for (k = 0; k < n; k++) kx[k] = 58.901 * (double)k / (double)(n - 1u);
    kx[n - 1u] = 58.901;
    check_vector(n, &seed);
  }
  /* 2 knots: one segment, no cell crowded */
  assert_true(check_vector(2, &seed) == 1.0);
  { /* a first knot of -0.0, which the loader's x[0] == 0 rule lets pass */
    uint32_t k;
    for (k = 0; k < 19u; k++) kx[k] = 58.901 * (double)k / 18.0;
    kx[0] = -0.0;
    kx[18] = 58.901;
    check_vector(19u, &seed);
  }
}

static int cmp_d(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* BT_MAX_KNOTS knots: 1000 at the minimum spacing in one cluster (just
 * after 0, inside a cell, across the boundary of cells 31 and 32, just
 * below L) and 24 spread evenly over the boom. */
static void clustered(void **state) {
  static const double L = 100.0;
  static const double first[] = {1e-6, 37.01, 50.0 - 500e-6, 100.0 - 1001e-6};
  uint64_t seed = 13u;
  size_t w;
  (void)state;
  for (w = 0; w < sizeof first / sizeof first[0]; w++) {
    const uint32_t m = 1000u, even = BT_MAX_KNOTS - m;
    uint32_t k;
    for (k = 0; k < even; k++) kx[k] = L * (double)k / (double)(even - 1u);
    kx[even - 1u] = L;
    for (k = 0; k < m; k++) kx[even + k] = first[w] + 1e-6 * (double)k;
    qsort(kx, BT_MAX_KNOTS, sizeof kx[0], cmp_d);
    check_vector(BT_MAX_KNOTS, &seed);
  }
}

/* Geometric spacing: steps growing by a constant factor from 1e-6 m to
 * a sixth of a 1e6 m boom (12 decades), and the mirror image. */
static void geometric(void **state) {
  uint64_t seed = 17u;
  const uint32_t n = 200u;
  const double L = 1.0e6, r = pow(L / 1e-6, 1.0 / (n - 2.0));
  double step = 1e-6;
  uint32_t k;
  (void)state;
  kx[0] = 0.0;
  for (k = 1; k < n; k++, step *= r) kx[k] = kx[k - 1u] + step;
  for (k = 1; k < n; k++) kx[k] *= L / kx[n - 1u];
  kx[n - 1u] = L;
  check_vector(n, &seed);
  {
    static double m[BT_MAX_KNOTS];
    for (k = 0; k < n; k++) m[k] = L - kx[n - 1u - k];
    memcpy(kx, m, sizeof(double) * n);
    kx[0] = 0.0;
    check_vector(n, &seed);
  }
}

/* Knots exactly on the cells' boundaries (c L / 64 and the doubles either
 * side of it), a very short boom, and random uneven knots. */
static void on_boundaries(void **state) {
  static const double lengths[] = {58.901, 1.0, 3e-3, 1.0e6, 0.1 + 0.2};
  uint64_t seed = 19u;
  size_t li;
  (void)state;
  for (li = 0; li < sizeof lengths / sizeof lengths[0]; li++) {
    const double L = lengths[li];
    int shift;
    for (shift = -1; shift <= 1; shift++) {
      uint32_t n = 0, c;
      kx[n++] = 0.0;
      for (c = 1; c < BT_SEG_CELLS; c++) {
        double v = L * (double)c / BT_SEG_CELLS;
        if (shift < 0) v = nextafter(v, 0.0);
        if (shift > 0) v = nextafter(v, L);
        kx[n++] = v;
      }
      kx[n++] = L;
      check_vector(n, &seed);
    }
    { /* random uneven: steps from 1e-6 to about 10 % of L */
      const uint32_t n = 300u;
      uint32_t k;
      kx[0] = 0.0;
      for (k = 1; k < n; k++) kx[k] = kx[k - 1u] + pow(10.0, -6.0 + 5.0 * unit(&seed));
      for (k = 1; k < n; k++) kx[k] *= L / kx[n - 1u];
      kx[n - 1u] = L;
      check_vector(n, &seed);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(shipped_table), cmocka_unit_test(even),          cmocka_unit_test(clustered),
      cmocka_unit_test(geometric),     cmocka_unit_test(on_boundaries),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
