/* Compact pair sections (FORMAT.md sec. 4b, format 1.1): bt_pair_tilt
 * against known polynomial terms, and every refusal of the loader's new
 * checks, each with its own code and the section it names.
 *
 * The table is the default fixture (1.0) re-framed as 1.1: header 328
 * bytes with the compact count, flag bit 0, and two compact sections for
 * booms (0, 1) and (1, 3) appended after the fixture's sections.  Their
 * terms are polynomials of degree <= 1 per axis, which cubic Hermite data
 * reproduce exactly:
 *   (0, 1, severed, severed), rank 2:  D_tx = Xi + Xj,   D_ty = Xi Xj / 2
 *   (1, 3, undeployed, severed), rank 1: D_tx = 3,       D_ty = -Xj       */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <cmocka.h>

#include "bt_test.h"
#include "lib/fixture.h"

static unsigned char buf[FX_CAP], work[FX_CAP];
static size_t len;
static uint32_t first_compact; /* offset of the first compact section */

/* One term: u (a + b X) on boom i's knots, then v (c + d X) on boom j's. */
static void put_term(unsigned char *p, uint32_t n, double a, double b, double c, double d) {
  uint32_t k;
  for (k = 0; k < n; k++) {
    fx_f32(p + 8u * k, a + b * fx_knot(k, n));
    fx_f32(p + 8u * k + 4u, b);
    fx_f32(p + 8u * (n + k), c + d * fx_knot(k, n));
    fx_f32(p + 8u * (n + k) + 4u, d);
  }
}

static uint32_t put_compact(unsigned char *p, uint32_t bi, uint32_t bj, uint32_t mi, uint32_t mj,
                            uint32_t rank, const double terms[][4]) {
  const uint32_t n = fx_default.n_knots;
  uint32_t q, k;
  fx_u32(p + BT_CPAIR_BOOM_I, bi);
  fx_u32(p + BT_CPAIR_BOOM_J, bj);
  fx_u32(p + BT_CPAIR_MODE_I, mi);
  fx_u32(p + BT_CPAIR_MODE_J, mj);
  fx_u32(p + BT_CPAIR_RANK, rank);
  fx_u32(p + BT_CPAIR_RESERVED, 0);
  for (q = 0; q < 2; q++)
    for (k = 0; k < rank; k++) {
      const double *t = terms[q * rank + k];
      put_term(p + bt_fmt_compact_term(q, k, rank, n, n), n, t[0], t[1], t[2], t[3]);
    }
  return (uint32_t)bt_fmt_compact_bytes(rank, n, n);
}

/* The fixture as format 1.1 with the two compact sections; returns its size. */
static size_t build(unsigned char *out) {
  static unsigned char base[FX_CAP];
  static const double t01[4][4] = {{0, 1, 1, 0}, {1, 0, 0, 1}, {0, 1, 0, 0.5}, {0, 0, 0, 0}};
  static const double t13[2][4] = {{3, 0, 1, 0}, {1, 0, 0, -1}};
  const size_t n = fx_build(base, sizeof base, &fx_default);
  const uint32_t ns = fx_default.n_booms + fx_pair_count(&fx_default), nc = 2;
  const uint32_t body0 = FX_HDR + BT_DIR_ENTRY_BYTES * ns;
  const uint32_t body1 = BT_HDR_BYTES_V11 + BT_DIR_ENTRY_BYTES * (ns + nc);
  const uint32_t shift = body1 - body0, body_len = (uint32_t)n - BT_CRC_BYTES - body0;
  uint32_t i, at, size;
  memset(out, 0, FX_CAP);
  memcpy(out, base, FX_HDR);
  for (i = 0; i < ns; i++) {
    const uint32_t e = FX_HDR + BT_DIR_ENTRY_BYTES * i;
    fx_u32(out + BT_HDR_BYTES_V11 + BT_DIR_ENTRY_BYTES * i + BT_DIR_OFFSET,
           fx_rd_u32(base + e + BT_DIR_OFFSET) + shift);
    fx_u32(out + BT_HDR_BYTES_V11 + BT_DIR_ENTRY_BYTES * i + BT_DIR_SIZE,
           fx_rd_u32(base + e + BT_DIR_SIZE));
  }
  memcpy(out + body1, base + body0, body_len);
  at = first_compact = body1 + body_len;
  size = put_compact(out + at, 0, 1, BT_MODE_SEVERED, BT_MODE_SEVERED, 2, t01);
  fx_u32(out + BT_HDR_BYTES_V11 + BT_DIR_ENTRY_BYTES * ns + BT_DIR_OFFSET, at);
  fx_u32(out + BT_HDR_BYTES_V11 + BT_DIR_ENTRY_BYTES * ns + BT_DIR_SIZE, size);
  at += size;
  size = put_compact(out + at, 1, 3, BT_MODE_UNDEPLOYED, BT_MODE_SEVERED, 1, t13);
  fx_u32(out + BT_HDR_BYTES_V11 + BT_DIR_ENTRY_BYTES * (ns + 1) + BT_DIR_OFFSET, at);
  fx_u32(out + BT_HDR_BYTES_V11 + BT_DIR_ENTRY_BYTES * (ns + 1) + BT_DIR_SIZE, size);
  at += size;
  fx_u16(out + BT_HDR_VERSION_MINOR, 1);
  fx_u32(out + BT_HDR_HEADER_BYTES, BT_HDR_BYTES_V11);
  fx_u32(out + BT_HDR_TOTAL_BYTES, at + BT_CRC_BYTES);
  fx_u32(out + BT_HDR_FLAGS, BT_FLAG_COMPACT_PAIRS);
  fx_u32(out + BT_HDR_COMPACT_COUNT, nc);
  fx_fix_crc(out, at + BT_CRC_BYTES);
  return at + BT_CRC_BYTES;
}

static int setup(void **state) {
  (void)state;
  len = build(buf);
  return len == 0;
}

static void fresh(void) {
  memcpy(work, buf, len);
}

/* Loads `work` (CRC recomputed) and checks the code and where it failed. */
static void refused(size_t n, int code, uint32_t section, uint32_t index, uint32_t offset) {
  bt_table t;
  fx_fix_crc(work, n);
  assert_int_equal(bt_table_load(&t, work, n), code);
  assert_int_equal(t.loaded, 0);
  assert_int_equal(t.fail_section, section);
  assert_int_equal(t.fail_index, index);
  assert_int_equal(t.fail_offset, offset);
}

static void loads_and_views(void **state) {
  bt_table t;
  (void)state;
  assert_int_equal(bt_table_load(&t, buf, len), BT_OK);
  assert_int_equal(t.version_minor, 1);
  assert_int_equal(t.compact_count, 2);
  assert_int_equal(t.compact[0].boom_i, 0);
  assert_int_equal(t.compact[0].boom_j, 1);
  assert_int_equal(t.compact[0].rank, 2);
  assert_int_equal(t.compact[1].boom_i, 1);
  assert_int_equal(t.compact[1].boom_j, 3);
  assert_int_equal(t.compact[1].mode_i, BT_MODE_UNDEPLOYED);
  assert_int_equal(t.compact[1].rank, 1);
  assert_int_equal(t.compact[0].section_offset, first_compact);
}

/* Single-break OCS tilt of boom b from the library's own curves. */
static void single(const bt_table *t, uint32_t b, uint32_t m, double x, double out[2]) {
  double t1, t2, d;
  assert_int_equal(bt_curve_eval(t, b, m, BT_Q_TAU1, x, &t1, &d), BT_OK);
  assert_int_equal(bt_curve_eval(t, b, m, BT_Q_TAU2, x, &t2, &d), BT_OK);
  out[0] = t1 * t->boom[b].u[0] + t2 * t->boom[b].v[0];
  out[1] = t1 * t->boom[b].u[1] + t2 * t->boom[b].v[1];
}

static void pair_tilt_known_terms(void **state) {
  bt_table t;
  int n;
  (void)state;
  assert_int_equal(bt_table_load(&t, buf, len), BT_OK);
  for (n = 0; n < 40; n++) {
    const double xi = FX_L * (n % 7) / 6.0, xj = FX_L * ((n * 3) % 11) / 10.0;
    double a[2], b[2], got[2], swapped[2];
    single(&t, 0, BT_MODE_SEVERED, xi, a);
    single(&t, 1, BT_MODE_SEVERED, xj, b);
    assert_int_equal(bt_pair_tilt(&t, 0, BT_MODE_SEVERED, xi, 1, BT_MODE_SEVERED, xj, got), BT_OK);
    assert_near(got[0], a[0] + b[0] - FX_TX0 + (xi + xj), 1e-12);
    assert_near(got[1], a[1] + b[1] - FX_TY0 + 0.5 * xi * xj, 1e-12);
    /* booms in either order: the same state */
    assert_int_equal(bt_pair_tilt(&t, 1, BT_MODE_SEVERED, xj, 0, BT_MODE_SEVERED, xi, swapped),
                     BT_OK);
    assert_true(swapped[0] == got[0] && swapped[1] == got[1]);
    /* (1 undeployed, 3 severed): rank 1 */
    single(&t, 1, BT_MODE_UNDEPLOYED, xi, a);
    single(&t, 3, BT_MODE_SEVERED, xj, b);
    assert_int_equal(bt_pair_tilt(&t, 3, BT_MODE_SEVERED, xj, 1, BT_MODE_UNDEPLOYED, xi, got),
                     BT_OK);
    assert_near(got[0], a[0] + b[0] - FX_TX0 + 3.0, 1e-12);
    assert_near(got[1], a[1] + b[1] - FX_TY0 - xj, 1e-12);
  }
}

static void pair_tilt_arguments(void **state) {
  bt_table t, none;
  double out[2];
  (void)state;
  assert_int_equal(bt_table_load(&t, buf, len), BT_OK);
  memset(&none, 0, sizeof none);
  assert_int_equal(bt_pair_tilt(NULL, 0, 0, 1, 1, 0, 1, out), BT_E_NULL);
  assert_int_equal(bt_pair_tilt(&t, 0, 0, 1, 1, 0, 1, NULL), BT_E_NULL);
  assert_int_equal(bt_pair_tilt(&none, 0, 0, 1, 1, 0, 1, out), BT_E_NOT_LOADED);
  assert_int_equal(bt_pair_tilt(&t, 0, 0, 1, 4, 0, 1, out), BT_E_BOOM_INDEX);
  assert_int_equal(bt_pair_tilt(&t, 2, 0, 1, 2, 0, 1, out), BT_E_BOOM_INDEX);
  assert_int_equal(bt_pair_tilt(&t, 0, 2, 1, 1, 0, 1, out), BT_E_MODE);
  assert_int_equal(bt_pair_tilt(&t, 0, 0, NAN, 1, 0, 1, out), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_pair_tilt(&t, 0, 0, -1e-9, 1, 0, 1, out), BT_E_LOCATION);
  assert_int_equal(bt_pair_tilt(&t, 0, 0, 1, 1, 0, FX_L * (1 + 1e-12), out), BT_E_LOCATION);
  /* each rule on the other argument too */
  assert_int_equal(bt_pair_tilt(&t, 4, 0, 1, 0, 0, 1, out), BT_E_BOOM_INDEX);
  assert_int_equal(bt_pair_tilt(&t, 0, 0, 1, 1, 2, 1, out), BT_E_MODE);
  assert_int_equal(bt_pair_tilt(&t, 0, 0, 1, 1, 0, INFINITY, out), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_pair_tilt(&t, 0, 0, FX_L * (1 + 1e-12), 1, 0, 1, out), BT_E_LOCATION);
  assert_int_equal(bt_pair_tilt(&t, 0, 0, 1, 1, 0, -1e-9, out), BT_E_LOCATION);
  /* no compact section for (2, 3); the fixture's full grids are (0, 1) only */
  assert_int_equal(bt_pair_tilt(&t, 2, 0, 1, 3, 0, 1, out), BT_E_NO_PAIR_GRID);
  /* (0, 1, severed, undeployed): the fixture's full grid answers */
  assert_int_equal(bt_pair_tilt(&t, 0, 0, 1, 1, 1, 1, out), BT_OK);
}

/* Without a compact section the full grid answers: the tilt bt_eval's MPA
 * has for the same two-boom state (its unit MPA is (tx, ty, 1) normalised). */
static void pair_tilt_full_grid_is_bt_eval(void **state) {
  bt_table t;
  int n;
  (void)state;
  assert_int_equal(bt_table_load(&t, buf, len), BT_OK);
  for (n = 0; n < 12; n++) {
    const double fi = (n % 4) / 4.0 + 0.1, fj = ((n * 5) % 7) / 7.0 + 0.05;
    bt_state s;
    bt_eval_result r;
    double got[2];
    bt_state_init(&s, t.boom_count);
    s.boom[0].fraction = fi;
    s.boom[0].mode = BT_MODE_SEVERED;
    s.boom[1].fraction = fj;
    s.boom[1].mode = BT_MODE_UNDEPLOYED;
    assert_int_equal(bt_eval(&t, &s, &r), BT_OK);
    assert_int_equal(bt_pair_tilt(&t, 1, BT_MODE_UNDEPLOYED, fj * t.boom[1].length_m, 0,
                                  BT_MODE_SEVERED, fi * t.boom[0].length_m, got),
                     BT_OK);
    assert_near(got[0], r.mpa[0] / r.mpa[2], 1e-14);
    assert_near(got[1], r.mpa[1] / r.mpa[2], 1e-14);
  }
}

static void refuses_header_rules(void **state) {
  const uint32_t hdr = BT_SECTION_HEADER, none = BT_NO_INDEX;
  (void)state;
  fresh(); /* an unknown must-understand flag: what a 1.0 reader sees of bit 0 */
  fx_u32(work + BT_HDR_FLAGS, BT_FLAG_COMPACT_PAIRS | 2u);
  refused(len, BT_E_RESERVED, hdr, none, BT_HDR_FLAGS);
  fresh(); /* optional flag bits are ignored */
  fx_u32(work + BT_HDR_FLAGS, BT_FLAG_COMPACT_PAIRS | 0x10000u);
  fx_fix_crc(work, len);
  {
    bt_table t;
    assert_int_equal(bt_table_load(&t, work, len), BT_OK);
  }
  fresh(); /* count without the flag: no compact sections, so the directory is shorter */
  fx_u32(work + BT_HDR_FLAGS, 0);
  refused(len, BT_E_SIZE_MISMATCH, BT_SECTION_BOOM, 0, BT_HDR_BYTES_V11);
  fresh(); /* flag with a zero count */
  fx_u32(work + BT_HDR_COMPACT_COUNT, 0);
  refused(len, BT_E_COUNT, hdr, none, BT_HDR_COMPACT_COUNT);
  fresh(); /* count above the limit */
  fx_u32(work + BT_HDR_COMPACT_COUNT, BT_MAX_COMPACT + 1u);
  refused(len, BT_E_COUNT, hdr, none, BT_HDR_COMPACT_COUNT);
  fresh(); /* count larger than the directory holds: the sections no longer tile */
  fx_u32(work + BT_HDR_COMPACT_COUNT, 3);
  refused(len, BT_E_SIZE_MISMATCH, BT_SECTION_BOOM, 0, BT_HDR_BYTES_V11 + BT_DIR_ENTRY_BYTES * 0u);
  fresh(); /* the reserved word after the count */
  fx_u32(work + BT_HDR_RESERVED_V11, 1);
  refused(len, BT_E_RESERVED, hdr, none, BT_HDR_RESERVED_V11);
  fresh(); /* the flag in a 320-byte header: no room for the count */
  fx_u32(work + BT_HDR_HEADER_BYTES, BT_HDR_BYTES_V1);
  refused(len, BT_E_SIZE_MISMATCH, hdr, none, BT_HDR_HEADER_BYTES);
}

static void refuses_section_rules(void **state) {
  const uint32_t cs = BT_SECTION_COMPACT, o = first_compact, n = fx_default.n_knots;
  const uint32_t second = o + (uint32_t)bt_fmt_compact_bytes(2, n, n);
  (void)state;
  fresh();
  fx_u32(work + o + BT_CPAIR_BOOM_I, 1); /* boom_i = boom_j */
  refused(len, BT_E_RANGE, cs, 0, o + BT_CPAIR_BOOM_I);
  fresh();
  fx_u32(work + second + BT_CPAIR_BOOM_J, 4); /* boom_j >= B */
  refused(len, BT_E_RANGE, cs, 1, second + BT_CPAIR_BOOM_I);
  fresh();
  fx_u32(work + o + BT_CPAIR_MODE_J, 2);
  refused(len, BT_E_RANGE, cs, 0, o + BT_CPAIR_MODE_I);
  fresh();
  fx_u32(work + o + BT_CPAIR_RANK, BT_MAX_RANK + 1u);
  refused(len, BT_E_COUNT, cs, 0, o + BT_CPAIR_RANK);
  fresh(); /* a rank the section's size does not hold */
  fx_u32(work + o + BT_CPAIR_RANK, 1);
  refused(len, BT_E_SIZE_MISMATCH, cs, 0, o);
  fresh();
  fx_u32(work + o + BT_CPAIR_RESERVED, 7);
  refused(len, BT_E_RESERVED, cs, 0, o + BT_CPAIR_RESERVED);
  fresh(); /* a NaN term value, and an infinite slope */
  fx_f32(work + second + bt_fmt_compact_term(1, 0, 1, n, n) + 8u * (n + 2u), NAN);
  refused(len, BT_E_NONFINITE, cs, 1, second + bt_fmt_compact_term(1, 0, 1, n, n) + 8u * (n + 2u));
  fresh();
  fx_f32(work + o + bt_fmt_compact_term(0, 1, 2, n, n) + 4u, INFINITY);
  refused(len, BT_E_NONFINITE, cs, 0, o + bt_fmt_compact_term(0, 1, 2, n, n) + 4u);
  fresh(); /* the second section made a duplicate of the first (same rank-1 size kept) */
  fx_u32(work + second + BT_CPAIR_BOOM_J, 1);
  fx_u32(work + second + BT_CPAIR_BOOM_I, 0);
  fx_u32(work + second + BT_CPAIR_MODE_I, BT_MODE_SEVERED);
  refused(len, BT_E_DUPLICATE_PAIR, cs, 1, second);
  fresh(); /* a directory entry that disagrees */
  fx_u32(work + BT_HDR_BYTES_V11 + BT_DIR_ENTRY_BYTES * 6u + BT_DIR_SIZE, 24);
  refused(len, BT_E_SIZE_MISMATCH, cs, 0, o);
}

static void refuses_bytes(void **state) {
  bt_table t;
  size_t k;
  (void)state;
  /* CRC: a flipped byte in a compact term, CRC not recomputed */
  fresh();
  work[first_compact + 40u] ^= 0x10u;
  assert_int_equal(bt_table_load(&t, work, len), BT_E_CRC);
  /* every truncation of the compact part */
  for (k = first_compact; k < len; k += 7) assert_true(bt_table_load(&t, buf, k) != BT_OK);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(loads_and_views),      cmocka_unit_test(pair_tilt_known_terms),
      cmocka_unit_test(pair_tilt_arguments),  cmocka_unit_test(pair_tilt_full_grid_is_bt_eval),
      cmocka_unit_test(refuses_header_rules), cmocka_unit_test(refuses_section_rules),
      cmocka_unit_test(refuses_bytes),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
