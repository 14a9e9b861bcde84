/* Every status code has its own non-empty text; unknown codes get one too. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <cmocka.h>

#include "boomtab.h"

static const int codes[] = {BT_OK,
                            BT_E_TRUNCATED,
                            BT_E_BAD_MAGIC,
                            BT_E_VERSION,
                            BT_E_SIZE_MISMATCH,
                            BT_E_CRC,
                            BT_E_COUNT,
                            BT_E_RESERVED,
                            BT_E_STRING,
                            BT_E_NONFINITE,
                            BT_E_RANGE,
                            BT_E_KNOTS,
                            BT_E_NOT_MONOTONE,
                            BT_E_PHI_CURVE,
                            BT_E_DUPLICATE_PAIR,
                            BT_E_NULL,
                            BT_E_NOT_LOADED,
                            BT_E_INPUT_NONFINITE,
                            BT_E_FRACTION,
                            BT_E_BOOM_INDEX,
                            BT_E_BOOM_COUNT,
                            BT_E_MODE,
                            BT_E_SIGMA,
                            BT_E_UNSUPPORTED,
                            BT_E_NO_PAIR_GRID,
                            BT_E_NO_SOLUTION,
                            BT_E_ZERO_VECTOR,
                            BT_E_NO_CONVERGENCE,
                            BT_E_DEGENERATE};
#define N_CODES (sizeof codes / sizeof codes[0])

static void texts_nonempty_and_distinct(void **state) {
  const char *unknown = bt_strerror(-12345);
  size_t i, j;
  (void)state;
  assert_non_null(unknown);
  assert_true(strlen(unknown) > 0);
  for (i = 0; i < N_CODES; i++) {
    const char *s = bt_strerror(codes[i]);
    assert_non_null(s);
    assert_true(strlen(s) > 0);
    assert_string_not_equal(s, unknown);
    for (j = 0; j < i; j++) {
      assert_int_not_equal(codes[i], codes[j]);
      assert_string_not_equal(s, bt_strerror(codes[j]));
    }
  }
}

static void ranges_are_kept(void **state) {
  size_t i;
  (void)state;
  for (i = 1; i < N_CODES; i++) {
    int c = codes[i];
    assert_true((c >= 10 && c < 40) || (c >= 40 && c < 80) || (c >= 80 && c < 100));
  }
  assert_string_equal(bt_strerror(99), bt_strerror(-1));
  assert_string_equal(bt_strerror(1000000), bt_strerror(-1));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(texts_nonempty_and_distinct),
      cmocka_unit_test(ranges_are_kept),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
