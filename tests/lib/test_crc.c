/* CRC-32 must be zlib's: the standard check value and known strings.  Built twice
 * (Makefile): on the library (slice-by-8) and as test_crc_small on
 * lib/crc32.c with -DBT_CRC_SMALL (byte-wise), so both paths are checked. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include <stdint.h>
#include <stdlib.h>

#include "boomtab.h"

/* The definition, one bit at a time: the reference for the sliced loop. */
static uint32_t crc_bitwise(uint32_t crc, const unsigned char *p, size_t n) {
  size_t i;
  int k;
  crc = ~crc;
  for (i = 0; i < n; i++) {
    crc ^= p[i];
    for (k = 0; k < 8; k++) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

static unsigned char rnd[1 << 20];

/* Every entry of the eight tables is used hundreds of times by 1 MiB of
 * random bytes; every length and alignment up to 64 takes each tail path,
 * lengths around 2048 both sides of the two-stream split. */
static void sliced_equals_bitwise(void **state) {
  uint64_t s = 12345;
  size_t i, off, n;
  (void)state;
  for (i = 0; i < sizeof rnd; i++) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    rnd[i] = (unsigned char)(s >> 56);
  }
  assert_int_equal(bt_crc32(0, rnd, sizeof rnd), crc_bitwise(0, rnd, sizeof rnd));
  /* around the two-stream threshold (2048), at every alignment and start */
  for (off = 0; off < 8; off++)
    for (n = 2000; n <= 2100; n++) {
      assert_int_equal(bt_crc32(0, rnd + off, n), crc_bitwise(0, rnd + off, n));
      assert_int_equal(bt_crc32(0x9E3779B9u, rnd + off, n), crc_bitwise(0x9E3779B9u, rnd + off, n));
    }
  for (n = 16000; n < 16400; n += 7)
    assert_int_equal(bt_crc32(bt_crc32(0, rnd, 5000), rnd + 5000, n),
                     crc_bitwise(0, rnd, 5000 + n));
  for (off = 0; off < 8; off++)
    for (n = 0; n <= 64; n++) {
      assert_int_equal(bt_crc32(0, rnd + off, n), crc_bitwise(0, rnd + off, n));
      assert_int_equal(bt_crc32(0xDEADBEEFu, rnd + off, n), crc_bitwise(0xDEADBEEFu, rnd + off, n));
    }
}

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
      cmocka_unit_test(sliced_equals_bitwise),
      cmocka_unit_test(check_value),
      cmocka_unit_test(empty_and_null),
      cmocka_unit_test(incremental_equals_whole),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
