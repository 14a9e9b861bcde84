/* CRC-32 must be zlib's: the standard check value and known strings. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "boomtab.h"

static void check_value(void **state) {
  (void)state;
  assert_int_equal(bt_crc32(0, "123456789", 9), 0xCBF43926u);
  assert_int_equal(bt_crc32(0, "The quick brown fox jumps over the lazy dog", 43), 0x414FA339u);
}

static void empty_and_null(void **state) {
  (void)state;
  assert_int_equal(bt_crc32(0, "", 0), 0u);
  assert_int_equal(bt_crc32(0x1234u, NULL, 5), 0x1234u);
}

static void incremental_equals_whole(void **state) {
  const char *s = "123456789";
  size_t cut;
  (void)state;
  for (cut = 0; cut <= 9; cut++)
    assert_int_equal(bt_crc32(bt_crc32(0, s, cut), s + cut, 9 - cut), 0xCBF43926u);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(check_value),
      cmocka_unit_test(empty_and_null),
      cmocka_unit_test(incremental_equals_whole),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
