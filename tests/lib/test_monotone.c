/* The loader's monotone check (bti_check_monotone, lib/hermite.c) decides
 * most knots by a product instead of the rule's division; it must give the
 * rule's answer on every curve, above all on curves built to sit exactly on
 * the bound |dy| = 3 |secant| and one float32 step either side of it. */
#include <float.h>
#include <string.h>

#include "bt_test.h"
#include "knot_bytes.h"
#include "boomtab.h"
#include "../../lib/bt_internal.h" /* bti_check_monotone */

#define NK 24

static uint64_t g_s = 2024;
static double uni(void) {
  g_s = g_s * 6364136223846793005ull + 1442695040888963407ull;
  return (double)(g_s >> 11) * (1.0 / 9007199254740992.0);
}

static void put_f32(unsigned char *p, float f) {
  uint32_t u;
  memcpy(&u, &f, 4);
  p[0] = (unsigned char)u, p[1] = (unsigned char)(u >> 8), p[2] = (unsigned char)(u >> 16);
  p[3] = (unsigned char)(u >> 24);
}

/* FORMAT.md sec. 5 as written: the first failing knot, or BT_NO_INDEX. */
static uint32_t rule(const double *x, const float *y, const float *d, uint32_t n, int sign) {
  uint32_t k;
  double prev_bound = HUGE_VAL;
  for (k = 0; k < n; k++) {
    double bound = HUGE_VAL;
    if (k + 1 < n) {
      const double sec = ((double)y[k + 1] - (double)y[k]) / (x[k + 1] - x[k]);
      if (sign * ((double)y[k + 1] - (double)y[k]) < 0) return k;
      bound = 3.0 * fabs(sec);
    }
    if (sign * (double)d[k] < 0) return k;
    if (fabs((double)d[k]) > bound || fabs((double)d[k]) > prev_bound) return k;
    prev_bound = bound;
  }
  return BT_NO_INDEX;
}

/* Random monotone curves whose slopes are drawn at, just inside and just
 * outside the bound (float32 neighbours of 3 |secant|), on knots of mixed
 * spacing down to BT_MIN_SPACING_M; also flat intervals and sign errors. */
static void product_form_is_the_rule(void **state) {
  unsigned char kb[8 * NK], cb[8 * NK];
  double x[NK];
  float y[NK], d[NK];
  long n_fail = 0, n_pass = 0;
  int trial;
  uint32_t k;
  (void)state;
  for (trial = 0; trial < 200000; trial++) {
    const int sign = trial % 3 == 0 ? -1 : 1;
    const uint32_t n = 2 + (uint32_t)(uni() * (NK - 2));
    x[0] = 0;
    y[0] = (float)(uni() * 100 - 50);
    for (k = 1; k < n; k++) {
      const double step = uni() < 0.1 ? BT_MIN_SPACING_M * (1 + uni()) : uni() * 3;
      x[k] = x[k - 1] + (step < BT_MIN_SPACING_M ? BT_MIN_SPACING_M : step);
      y[k] = uni() < 0.15 ? y[k - 1] : (float)(y[k - 1] + sign * pow(10, -6 + 8 * uni()));
      if (uni() < 0.003) y[k] = (float)(y[k - 1] - sign * 1e-3); /* a value out of order */
    }
    for (k = 0; k < n; k++) {
      /* the tighter of the two neighbouring bounds, in float32 */
      double b = HUGE_VAL, c;
      float f;
      if (k + 1 < n) b = 3.0 * fabs(((double)y[k + 1] - (double)y[k]) / (x[k + 1] - x[k]));
      if (k > 0) {
        c = 3.0 * fabs(((double)y[k] - (double)y[k - 1]) / (x[k] - x[k - 1]));
        if (c < b) b = c;
      }
      if (b > FLT_MAX) b = FLT_MAX;
      f = (float)(b * uni());
      switch ((int)(uni() * (3 + 2 * n))) {
        case 0:
          f = (float)b;
          break; /* on the bound (rounded) */
        case 1:
          f = nextafterf((float)b, INFINITY);
          break; /* one step above */
        case 2:
          f = nextafterf((float)b, 0.0f);
          break; /* one step below */
        case 3:
          if (uni() < 0.05) f = -f;
          break; /* wrong sign, sometimes */
        default:
          break;
      }
      d[k] = (float)sign * f;
    }
    for (k = 0; k < n; k++) {
      put_f64(kb + 8 * k, x[k]);
      put_f32(cb + 8 * k, y[k]);
      put_f32(cb + 8 * k + 4, d[k]);
    }
    {
      const uint32_t want = rule(x, y, d, n, sign), got = bti_check_monotone(kb, cb, n, sign);
      if (got != want) fail_msg("trial %d: rule says %u, check says %u", trial, want, got);
      if (want == BT_NO_INDEX)
        n_pass++;
      else
        n_fail++;
    }
  }
  print_message("%ld curves pass, %ld fail\n", n_pass, n_fail);
  /* both outcomes well represented, or the test proves little */
  assert_true(n_pass > 20000 && n_fail > 20000);
}

/* Curves built so that 3 |secant| equals a float32 slope to within a few
 * binary64 roundings: h = 3 y1 / d on knots {0, h}.  Only here do the
 * product and the division forms round apart, so the check must fall
 * back to the division exactly as the rule does. */
static void on_the_bound_to_rounding(void **state) {
  unsigned char kb[16], cb[16];
  double x[2];
  float y[2], d[2];
  long n_pass = 0, n_fail = 0;
  int trial, k;
  (void)state;
  for (trial = 0; trial < 200000; trial++) {
    const float y1 = (float)(pow(10, -3 + 6 * uni())), slope = (float)(pow(10, -3 + 6 * uni()));
    x[0] = 0, x[1] = 3.0 * (double)y1 / (double)slope;
    if (x[1] < BT_MIN_SPACING_M) continue;
    y[0] = 0, y[1] = y1;
    d[0] = trial % 3 == 0   ? slope
           : trial % 3 == 1 ? nextafterf(slope, 0)
                            : nextafterf(slope, 1e30f);
    d[1] = 0;
    for (k = 0; k < 2; k++) {
      put_f64(kb + 8 * k, x[k]);
      put_f32(cb + 8 * k, y[k]);
      put_f32(cb + 8 * k + 4, d[k]);
    }
    {
      const uint32_t want = rule(x, y, d, 2, 1), got = bti_check_monotone(kb, cb, 2, 1);
      if (got != want) fail_msg("trial %d: rule says %u, check says %u", trial, want, got);
      if (want == BT_NO_INDEX)
        n_pass++;
      else
        n_fail++;
    }
  }
  print_message("%ld curves pass, %ld fail\n", n_pass, n_fail);
  assert_true(n_pass > 50000 && n_fail > 50000);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(product_form_is_the_rule),
      cmocka_unit_test(on_the_bound_to_rounding),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
