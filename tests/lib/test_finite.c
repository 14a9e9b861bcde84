/* bti_finite (lib/bt_internal.h), the library's isfinite by the exponent
 * bits, against the C library's isfinite: the special values by their bit
 * patterns (zeros, subnormals, the largest finite values, infinities,
 * quiet and signalling NaNs of either sign), every one of the 2048
 * exponents with both signs and several mantissas, and random bit
 * patterns.  The expected answer is always isfinite's. */
#include <float.h>
#include <string.h>

#include "bt_test.h"
#include "../../lib/bt_internal.h"

static double from_bits(uint64_t u) {
  double d;
  memcpy(&d, &u, sizeof d);
  return d;
}

/* The same answer as isfinite, and a message naming the pattern if not. */
static void check(uint64_t bits) {
  const double x = from_bits(bits);
  const int want = isfinite(x) != 0, got = bti_finite(x) != 0;
  if (want != got) {
    char msg[128];
    snprintf(msg, sizeof msg, "bits 0x%016llx: isfinite %d, bti_finite %d",
             (unsigned long long)bits, want, got);
    bt_fail_msg(msg, __FILE__, __LINE__);
  }
}

static void special_values(void **state) {
  static const uint64_t bits[] = {
      0x0000000000000000u, /* +0 */
      0x8000000000000000u, /* -0 */
      0x0000000000000001u, /* smallest subnormal */
      0x000fffffffffffffu, /* largest subnormal */
      0x0010000000000000u, /* DBL_MIN */
      0x3ff0000000000000u, /* 1 */
      0x7fefffffffffffffu, /* DBL_MAX */
      0xffefffffffffffffu, /* -DBL_MAX */
      0x7ff0000000000000u, /* +inf */
      0xfff0000000000000u, /* -inf */
      0x7ff8000000000000u, /* quiet NaN */
      0xfff8000000000000u, /* negative quiet NaN */
      0x7ff0000000000001u, /* signalling NaN */
      0xfff0000000000001u, /* negative signalling NaN */
      0x7fffffffffffffffu, /* NaN, every mantissa bit */
  };
  size_t k;
  (void)state;
  for (k = 0; k < sizeof bits / sizeof bits[0]; k++) check(bits[k]);
  /* the values as arithmetic makes them, not only as bit patterns */
  assert_true(bti_finite(DBL_MAX) && bti_finite(-DBL_MIN) && bti_finite(0.0));
  assert_false(bti_finite(HUGE_VAL) || bti_finite(-HUGE_VAL) || bti_finite(NAN));
  assert_false(bti_finite(DBL_MAX * 2.0));
}

static void every_exponent(void **state) {
  static const uint64_t mantissas[] = {0x0u, 0x1u, 0x8000000000000u, 0xfffffffffffffu};
  uint64_t e, s, m;
  (void)state;
  for (e = 0; e < 2048u; e++)
    for (s = 0; s < 2; s++)
      for (m = 0; m < sizeof mantissas / sizeof mantissas[0]; m++)
        check((s << 63) | (e << 52) | mantissas[m]);
}

static void random_patterns(void **state) {
  uint64_t x = 0x9e3779b97f4a7c15u;
  int i;
  (void)state;
  for (i = 0; i < 200000; i++) { /* xorshift64 */
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
    check(x);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(special_values),
      cmocka_unit_test(every_exponent),
      cmocka_unit_test(random_patterns),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
