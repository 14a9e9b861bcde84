/* bti_find_seg, the segment search of every curve and pair-grid look-up,
 * against a plain scan over knot counts on both sides of its switch from
 * counting to halving (40 knots) up to BT_MAX_KNOTS.  The shipped tables
 * have 19 to 27 knots a boom, so without this test the halving path would
 * be reached only by tables made for the purpose. */
#include <stdlib.h>
#include <string.h>

#include "bt_test.h"
#include "knot_bytes.h"
#include "boomtab.h"
#include "../../lib/bt_internal.h" /* bti_find_seg, bti_rd_f64 */

/* Uneven but increasing knots: x[k] = k + a random part in [0, 0.9). */
static void knots(unsigned char *buf, uint32_t n, uint64_t *s) {
  uint32_t k;
  for (k = 0; k < n; k++)
    put_f64(buf + 8u * k, (double)k + 0.9 * (double)(lcg(s) % 1000u) / 1000.0);
}

/* The reference: the last segment whose left knot is <= x, x clamped. */
static uint32_t scan(const unsigned char *buf, uint32_t n, double x) {
  uint32_t k = 0;
  while (k + 2u < n && bti_rd_f64(buf + 8u * (k + 1u)) <= x) k++;
  return k;
}

static void check_at(const unsigned char *buf, uint32_t n, double x) {
  const bti_seg s = bti_find_seg(buf, n, x);
  const double x0 = bti_rd_f64(buf), xn = bti_rd_f64(buf + 8u * (n - 1u));
  const double xc = x < x0 ? x0 : (x > xn ? xn : x);
  const double lo = bti_rd_f64(buf + 8u * s.k), hi = bti_rd_f64(buf + 8u * (s.k + 1u));
  assert_int_equal(s.k, scan(buf, n, xc));
  assert_near(s.h, hi - lo, 0.0);
  assert_true(s.t >= 0.0 && s.t <= 1.0);
  assert_near(lo + s.t * s.h, xc, 1e-12 * (1.0 + fabs(xc)));
}

static void every_count(void **state) {
  static unsigned char buf[8u * BT_MAX_KNOTS];
  static const uint32_t counts[] = {2,  3,  4,  5,  6,  7,  8,  9,  10, 11,  12,  13,
                                    19, 27, 39, 40, 41, 42, 63, 64, 65, 100, 513, BT_MAX_KNOTS};
  uint64_t s = 12345u;
  size_t c;
  (void)state;
  for (c = 0; c < sizeof counts / sizeof counts[0]; c++) {
    const uint32_t n = counts[c];
    uint32_t k;
    int i;
    knots(buf, n, &s);
    for (k = 0; k < n; k++) { /* on every knot, and just either side */
      const double x = bti_rd_f64(buf + 8u * k);
      check_at(buf, n, x);
      check_at(buf, n, nextafter(x, -1e300));
      check_at(buf, n, nextafter(x, 1e300));
    }
    for (i = 0; i < 200; i++)
      check_at(buf, n, -2.0 + (double)(lcg(&s) % 100000u) * (n + 4.0) / 1e5);
    check_at(buf, n, -1e300); /* clamped to the ends */
    check_at(buf, n, 1e300);
    assert_int_equal(bti_find_seg(buf, n, NAN).k, 0); /* NaN maps to the first knot */
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(every_count)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
