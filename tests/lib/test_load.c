/* Loader: accepts the fixture, rejects every truncation and every flipped
 * byte, and gives each broken rule its own code (CRC recomputed so the
 * rule itself is what the loader sees). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "bt_test.h"
#include "lib/fixture.h"

static unsigned char buf[FX_CAP], work[FX_CAP];
static size_t len;

static int setup(void **state) {
  (void)state;
  len = fx_build(buf, sizeof buf, &fx_default);
  return len == 0;
}

/* Loads `work` after recomputing its CRC. */
static int load_fixed(size_t n) {
  bt_table t;
  fx_fix_crc(work, n);
  return bt_table_load(&t, work, n);
}

static void fresh(void) {
  memcpy(work, buf, len);
}

static void accepts_fixture(void **state) {
  static const fx_spec specs[] = {
      {4, 9, 3, 1}, {1, 2, 0, 0}, {2, 5, 1, 1}, {8, 3, 0, 1}, {3, 17, 2, 0}};
  size_t i;
  bt_table t;
  (void)state;
  for (i = 0; i < sizeof specs / sizeof specs[0]; i++) {
    size_t n = fx_build(work, sizeof work, &specs[i]);
    assert_true(n > 0);
    assert_int_equal(bt_table_load(&t, work, n), BT_OK);
    assert_int_equal(t.loaded, BT_TABLE_LOADED);
    assert_int_equal(t.boom_count, specs[i].n_booms);
    assert_int_equal(t.pair_count, fx_pair_count(&specs[i]));
    assert_int_equal(t.boom[0].n_knots, specs[i].n_knots);
    assert_string_equal(t.spacecraft_name, "fixture");
    assert_near(t.fuel_fraction, FX_FUEL, 0);
    assert_near(t.boom[0].length_m, FX_L, 0);
  }
  assert_int_equal(bt_table_load(&t, buf, len), BT_OK);
  assert_int_equal(t.version_major, 1);
  assert_int_equal(t.version_minor, 0);
  assert_true(t.spacecraft_hash == 0x0123456789ABCDEFull);
  assert_int_equal(t.budget.samples, 4096);
  assert_near(t.budget.pair_tilt_deg, 2e-4, 0);
}

static void null_arguments(void **state) {
  bt_table t;
  (void)state;
  assert_int_equal(bt_table_load(NULL, buf, len), BT_E_NULL);
  assert_int_equal(bt_table_load(&t, NULL, len), BT_E_NULL);
  assert_int_equal(t.loaded, 0);
}

static void every_truncation_fails(void **state) {
  size_t n;
  bt_table t;
  (void)state;
  for (n = 0; n < len; n++) {
    int rc = bt_table_load(&t, buf, n);
    if (n >= 8)
      assert_int_equal(rc, BT_E_TRUNCATED);
    else
      assert_int_not_equal(rc, BT_OK);
    assert_int_equal(t.loaded, 0);
  }
  memcpy(work, buf, len);
  work[len] = 0;
  assert_int_equal(bt_table_load(&t, work, len + 1), BT_E_SIZE_MISMATCH);
}

/* Without a CRC fix every single flipped byte is an error; with the CRC
 * recomputed the loader must still never crash (ASan/UBSan watch). */
static void every_flip_fails(void **state) {
  static const fx_spec small = {2, 4, 1, 1};
  size_t n = fx_build(buf, sizeof buf, &small), i;
  bt_table t;
  int bit;
  (void)state;
  assert_true(n > 0);
  for (i = 0; i < n; i++) {
    memcpy(work, buf, n);
    work[i] ^= 0xFF;
    assert_int_not_equal(bt_table_load(&t, work, n), BT_OK);
    (void)load_fixed(n);
  }
  for (i = 0; i < 64; i++) /* every bit of the first header words */
    for (bit = 0; bit < 8; bit++) {
      memcpy(work, buf, n);
      work[i] ^= (unsigned char)(1u << bit);
      assert_int_not_equal(bt_table_load(&t, work, n), BT_OK);
    }
  len = fx_build(buf, sizeof buf, &fx_default);
}

static void expect_u32(uint32_t off, uint32_t v, int code) {
  fresh();
  fx_u32(work + off, v);
  assert_int_equal(load_fixed(len), code);
}
static void expect_f64(uint32_t off, double v, int code) {
  fresh();
  fx_f64(work + off, v);
  assert_int_equal(load_fixed(len), code);
}
static void expect_f32(uint32_t off, double v, int code) {
  fresh();
  fx_f32(work + off, v);
  assert_int_equal(load_fixed(len), code);
}

static void header_fields(void **state) {
  bt_table t;
  (void)state;
  fresh();
  work[0] = 'X';
  assert_int_equal(bt_table_load(&t, work, len), BT_E_BAD_MAGIC);
  assert_int_equal(t.fail_offset, 0);
  fresh();
  work[7] = 0;
  assert_int_equal(load_fixed(len), BT_E_BAD_MAGIC);
  fresh();
  fx_u16(work + 8, 2);
  assert_int_equal(load_fixed(len), BT_E_VERSION);
  fresh();
  fx_u16(work + 8, 0);
  assert_int_equal(load_fixed(len), BT_E_VERSION);
  fresh();
  fx_u16(work + 10, 7); /* newer minor: readable by design */
  assert_int_equal(load_fixed(len), BT_OK);
  expect_u32(12, 319, BT_E_SIZE_MISMATCH);
  expect_u32(12, 324, BT_E_SIZE_MISMATCH);
  expect_u32(12, 328, BT_E_SIZE_MISMATCH);
  expect_u32(12, 8192, BT_E_SIZE_MISMATCH);
  fresh();
  fx_u32(work + 16, (uint32_t)len + 8);
  assert_int_equal(bt_table_load(&t, work, len), BT_E_TRUNCATED);
  fresh();
  fx_u32(work + 16, (uint32_t)len - 8);
  assert_int_equal(bt_table_load(&t, work, len), BT_E_SIZE_MISMATCH);
  fresh();
  fx_u32(work + 16, 100);
  assert_int_equal(bt_table_load(&t, work, len), BT_E_SIZE_MISMATCH);
  fresh();
  work[len - 1] ^= 1;
  assert_int_equal(bt_table_load(&t, work, len), BT_E_CRC);
  expect_u32(20, 0, BT_E_COUNT);
  expect_u32(20, 9, BT_E_COUNT);
  expect_u32(24, 33, BT_E_COUNT);
  expect_u32(28, 2, BT_E_RESERVED);
  expect_u32(28, 1, BT_E_SIZE_MISMATCH); /* 1.1 compact pairs need a 328-byte header */
  expect_u32(28, 0x8000u, BT_E_RESERVED);
  expect_u32(28, 0x10000u, BT_OK);    /* optional flag bits are ignored */
  expect_u32(32, 0xDEADBEEFu, BT_OK); /* hash: any value */
  expect_u32(92, 1, BT_E_RESERVED);
  expect_u32(184, 1, BT_E_RESERVED);
  expect_f64(40, 1.5, BT_E_RANGE);
  expect_f64(40, -0.1, BT_E_RANGE);
  expect_f64(40, NAN, BT_E_NONFINITE);
  expect_f64(48, 0.0, BT_E_RANGE);
  expect_f64(48, INFINITY, BT_E_NONFINITE);
  expect_f64(56, -1.0, BT_E_RANGE);
  expect_f64(80, -1e-9, BT_E_RANGE);
  expect_f64(104, NAN, BT_E_NONFINITE);
  expect_f64(160, -INFINITY, BT_E_NONFINITE);
  expect_f64(176, NAN, BT_E_NONFINITE);
  fresh();
  memset(work + 192, 'A', 64);
  assert_int_equal(load_fixed(len), BT_E_STRING);
  fresh();
  work[192 + 40] = 'x'; /* text after the terminator */
  assert_int_equal(load_fixed(len), BT_E_STRING);
  fresh();
  memset(work + 256, 'v', 64);
  assert_int_equal(load_fixed(len), BT_E_STRING);
  assert_int_equal(bt_table_load(&t, work, len), BT_E_STRING);
  assert_int_equal(t.fail_offset, 256);
}

static void directory(void **state) {
  uint32_t d0 = fx_rd_u32(buf + 12);
  (void)state;
  expect_u32(d0, fx_section(buf, 0) + 8, BT_E_SIZE_MISMATCH);
  expect_u32(d0 + 4, fx_rd_u32(buf + d0 + 4) + 8, BT_E_SIZE_MISMATCH);
  expect_u32(d0 + 4, 0xFFFFFFF0u, BT_E_SIZE_MISMATCH);
  expect_u32(d0 + 8 * 5 + 4, fx_rd_u32(buf + d0 + 8 * 5 + 4) - 16, BT_E_SIZE_MISMATCH);
  expect_u32(d0 + 4, 16, BT_E_SIZE_MISMATCH); /* shorter than a boom's fixed part */
}

static void boom_fields(void **state) {
  uint32_t b = fx_section(buf, 1), k1 = fx_knots_at(buf, 1);
  bt_table t;
  (void)state;
  expect_u32(b, 1, BT_E_COUNT);
  expect_u32(b, BT_MAX_KNOTS + 1, BT_E_COUNT);
  expect_u32(b, 10, BT_E_SIZE_MISMATCH);
  expect_u32(b + 4, BT_MAX_PARTS + 1, BT_E_COUNT);
  expect_u32(b + 4, 2, BT_E_SIZE_MISMATCH);
  expect_u32(b + 8, 1, BT_E_RESERVED);
  expect_u32(b + 12, 1, BT_E_RESERVED);
  expect_f64(b + 16, 0.0, BT_E_RANGE);
  expect_f64(b + 16, 2e6, BT_E_RANGE);
  expect_f64(b + 16, NAN, BT_E_NONFINITE);
  expect_f64(b + 40, INFINITY, BT_E_NONFINITE);
  fresh();
  fx_f64(work + b + 24, 0.0);
  fx_f64(work + b + 32, 0.0);
  assert_int_equal(load_fixed(len), BT_E_RANGE);
  fresh();
  work[b + 48 + BT_Q_CMX] = 2;
  assert_int_equal(load_fixed(len), BT_E_RANGE);
  fresh();
  work[b + 48 + BT_Q_PHI] = 0;
  assert_int_equal(load_fixed(len), BT_E_PHI_CURVE);
  fresh();
  work[b + 48 + BT_Q_COUNT + BT_Q_PHI] = 1;
  assert_int_equal(load_fixed(len), BT_E_PHI_CURVE);
  assert_int_equal(bt_table_load(&t, work, len), BT_E_PHI_CURVE);
  assert_int_equal(t.fail_section, BT_SECTION_BOOM);
  assert_int_equal(t.fail_index, 1);
  assert_int_equal(t.fail_mode, BT_MODE_UNDEPLOYED);
  assert_int_equal(t.fail_quantity, BT_Q_PHI);
  expect_f32(fx_coef_at(buf, 1, 0, BT_Q_PHI, 8), 1e-3, BT_E_PHI_CURVE);
  /* Part ends: ordered, inside (0, L]. */
  expect_f64(b + 72, FX_L * 0.99, BT_E_KNOTS);
  expect_f64(b + 72 + 16, FX_L + 1.0, BT_E_KNOTS);
  expect_f64(b + 72, 0.0, BT_E_KNOTS);
  /* Knots: strictly increasing from exactly 0 to exactly L. */
  expect_f64(k1 + 8 * 4, fx_knot(3, 9), BT_E_KNOTS);
  expect_f64(k1 + 8 * 4, fx_knot(2, 9), BT_E_KNOTS);
  expect_f64(k1, 0.5, BT_E_KNOTS);
  expect_f64(k1 + 8 * 8, FX_L - 1e-9, BT_E_KNOTS);
  expect_f64(k1 + 8 * 4, fx_knot(3, 9) + 0.5e-6, BT_E_KNOTS); /* step < 1 um */
  expect_f64(k1 + 8 * 4, fx_knot(3, 9) + 2e-6, BT_OK);
  expect_f64(k1 + 8 * 3, NAN, BT_E_NONFINITE);
  expect_f32(fx_coef_at(buf, 1, 1, BT_Q_JXY, 3), NAN, BT_E_NONFINITE);
  expect_f32(fx_coef_at(buf, 1, 0, BT_Q_CMZ, 2) + 4, INFINITY, BT_E_NONFINITE);
  expect_f32(fx_coef_at(buf, 3, 1, BT_Q_TAU2, 8) + 4, -INFINITY, BT_E_NONFINITE);
}

static void monotone_rules(void **state) {
  uint32_t c = fx_coef_at(buf, 2, 0, BT_Q_TAU1, 0);
  uint32_t cu = fx_coef_at(buf, 2, 1, BT_Q_PHI, 0);
  double y3, y4, y5, h = fx_knot(1, 9);
  bt_table t;
  (void)state;
  fresh();
  assert_int_equal(bt_table_load(&t, work, len), BT_OK);
  y3 = fx_value(2, 4, 0, BT_Q_TAU1, fx_knot(3, 9));
  y4 = fx_value(2, 4, 0, BT_Q_TAU1, fx_knot(4, 9));
  y5 = fx_value(2, 4, 0, BT_Q_TAU1, fx_knot(5, 9));
  /* value out of order (non-increasing curve goes up) */
  expect_f32(c + 8 * 4, y3 + 1e-6, BT_E_NOT_MONOTONE);
  /* derivative of the wrong sign */
  expect_f32(c + 8 * 4 + 4, 1e-9, BT_E_NOT_MONOTONE);
  /* derivative beyond 3x the right secant, then beyond 3x the left one */
  expect_f32(c + 8 * 4 + 4, -3.01 * (y4 - y5) / h, BT_E_NOT_MONOTONE);
  expect_f32(c + 8 * 4 + 4, -3.01 * (y3 - y4) / h, BT_E_NOT_MONOTONE);
  /* exactly at the bound is admissible (bound computed as the loader does) */
  fresh();
  {
    uint32_t u4 = fx_rd_u32(work + c + 32), u5 = fx_rd_u32(work + c + 40);
    float f4, f5, d;
    double bound;
    memcpy(&f4, &u4, 4);
    memcpy(&f5, &u5, 4);
    bound = 3.0 * fabs(((double)f5 - (double)f4) / h);
    d = (float)bound;
    if ((double)d > bound) d = nextafterf(d, 0.0f);
    fx_f32(work + c + 32 + 4, -(double)d);
    assert_int_equal(load_fixed(len), BT_OK);
    while ((double)d <= bound) d = nextafterf(d, 1.0f);
    fx_f32(work + c + 32 + 4, -(double)d);
    assert_int_equal(load_fixed(len), BT_E_NOT_MONOTONE);
  }
  /* flat interval: admissible only with zero derivatives at both ends */
  fresh();
  memcpy(work + c + 8 * 5, work + c + 8 * 4, 4);
  assert_int_equal(load_fixed(len), BT_E_NOT_MONOTONE);
  fx_f32(work + c + 8 * 4 + 4, 0.0);
  fx_f32(work + c + 8 * 5 + 4, 0.0);
  assert_int_equal(load_fixed(len), BT_OK);
  /* PHI of the undeployed mode is checked too */
  expect_f32(cu + 8 * 2 + 4, 1e-6, BT_E_NOT_MONOTONE);
  /* a free curve may do anything finite */
  expect_f32(fx_coef_at(buf, 2, 0, BT_Q_CMX, 4), 5.0, BT_OK);
}

static void pair_fields(void **state) {
  uint32_t p = fx_section(buf, 4), q = fx_section(buf, 5);
  (void)state;
  expect_u32(p, 1, BT_E_RANGE);     /* boom_i == boom_j */
  expect_u32(p + 4, 4, BT_E_RANGE); /* boom_j not in the table */
  expect_u32(p + 8, 2, BT_E_RANGE); /* mode */
  expect_u32(p + 16, 1, BT_E_COUNT);
  expect_u32(p + 20, BT_MAX_GRID + 1, BT_E_COUNT);
  expect_u32(p + 16, 6, BT_E_SIZE_MISMATCH);
  expect_f64(p + 24 + 8 * 2, fx_knot(1, 5), BT_E_KNOTS);
  expect_f64(p + 24 + 8 * 9, FX_L * 0.5, BT_E_KNOTS);
  expect_f64(p + 24 + 8 * 7, NAN, BT_E_NONFINITE);
  expect_f32(p + 24 + 80 + 16 * 7 + 12, NAN, BT_E_NONFINITE);
  expect_u32(q + 12, BT_MODE_SEVERED, BT_E_DUPLICATE_PAIR);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(accepts_fixture),
      cmocka_unit_test(null_arguments),
      cmocka_unit_test(every_truncation_fails),
      cmocka_unit_test(every_flip_fails),
      cmocka_unit_test(header_fields),
      cmocka_unit_test(directory),
      cmocka_unit_test(boom_fields),
      cmocka_unit_test(monotone_rules),
      cmocka_unit_test(pair_fields),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
