/* Every argument rule of every entry point, one argument at a time: each
 * NULL pointer, each non-finite number and each out-of-range value gets its
 * own code, whichever argument it is in.  Plus the numerical corners of the
 * eigen-solver and of the loader's geometry checks. */
#include "bt_test.h"
#include "boomtab.h"
#include "fixture.h"

static unsigned char buf[FX_CAP];
static bt_table tab;

static int setup(void **state) {
  (void)state;
  return fx_load_default(&tab, buf, sizeof buf);
}

static void curve_and_eval_arguments(void **state) {
  double y, dy;
  bt_eval_result r;
  bt_table no_bytes = tab; /* marked loaded, but without its buffer */
  bt_state s;
  (void)state;
  no_bytes.bytes = NULL;
  bt_state_init(&s, 4);
  assert_int_equal(bt_curve_eval(&no_bytes, 0, 0, 0, 1.0, &y, &dy), BT_E_NOT_LOADED);
  assert_int_equal(bt_eval(&no_bytes, &s, &r), BT_E_NOT_LOADED);
  assert_int_equal(bt_curve_eval(NULL, 0, 0, 0, 1.0, &y, &dy), BT_E_NULL);
  assert_int_equal(bt_curve_eval(&tab, 0, 0, 0, 1.0, NULL, &dy), BT_E_NULL);
  assert_int_equal(bt_curve_eval(&tab, 0, 0, 0, 1.0, &y, NULL), BT_E_NULL);
  assert_int_equal(bt_curve_eval(&tab, 0, BT_MODE_COUNT, 0, 1.0, &y, &dy), BT_E_MODE);
  assert_int_equal(bt_curve_eval(&tab, 0, 0, 0, NAN, &y, &dy), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_eval(&tab, NULL, &r), BT_E_NULL);
  bt_state_init(NULL, 4); /* does nothing, does not crash */
  bt_locate_options_init(NULL);
}

static void eigen_arguments_and_corners(void **state) {
  double a[3][3] = {{2, 0, 0}, {0, 3, 0}, {0, 0, 1}}, w[3], v[3][3];
  /* a pair whose off-diagonal is tiny against their difference but not
   * negligible against the zero diagonal: the rotation's small-angle branch */
  double far[3][3] = {{0, 1e-20, 0}, {1e-20, 1e140, 1e123}, {0, 1e123, 1e140}};
  /* eigenvectors whose largest component comes out negative: sign fixed */
  double flip[3][3] = {{1, -2, 0}, {-2, 1, 0}, {0, 0, -5}};
  int i, k;
  (void)state;
  assert_int_equal(bt_eigen_sym3(NULL, w, v), BT_E_NULL);
  assert_int_equal(bt_eigen_sym3((const double(*)[3])a, NULL, v), BT_E_NULL);
  assert_int_equal(bt_eigen_sym3((const double(*)[3])a, w, NULL), BT_E_NULL);
  assert_int_equal(bt_eigen_sym3((const double(*)[3])far, w, v), BT_OK);
  assert_true(w[0] >= w[1] && w[1] >= w[2]);
  assert_int_equal(bt_eigen_sym3((const double(*)[3])flip, w, v), BT_OK);
  assert_near(w[0], 3.0, 1e-14);
  assert_near(w[1], -1.0, 1e-14);
  assert_near(w[2], -5.0, 1e-14);
  for (k = 0; k < 3; k++) { /* largest component positive, unit length */
    int big = 0;
    double n = 0;
    for (i = 0; i < 3; i++) {
      if (fabs(v[i][k]) > fabs(v[big][k])) big = i;
      n += v[i][k] * v[i][k];
    }
    assert_true(v[big][k] > 0.0);
    assert_near(n, 1.0, 1e-14);
  }
}

static void invert_and_phi_arguments(void **state) {
  const double m[3] = {0, 0, 1};
  double phi;
  bt_invert_result r;
  (void)state;
  assert_int_equal(bt_invert(&tab, 0, 0, NAN, 1e-5, &r), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_invert(&tab, 0, 0, 1e-4, INFINITY, &r), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_invert(&tab, 0, 0, 1e-4, 1e308, &r), BT_E_SIGMA); /* 3 sigma overflows */
  assert_int_equal(bt_phi_from_mpa(NULL, m, &phi), BT_E_NULL);
  assert_int_equal(bt_phi_from_mpa(m, NULL, &phi), BT_E_NULL);
  assert_int_equal(bt_phi_from_mpa(m, m, NULL), BT_E_NULL);
  assert_near(bt_phi_sigma_from_mpa_sigma(1e-5), 2e-5, 0.0);
}

/* Each option and each vector component on its own. */
static void locate_arguments(void **state) {
  const bt_table *set[1] = {&tab};
  double before[3] = {FX_TX0, FX_TY0, 1.0}, after[3] = {FX_TX0 + 1e-4, FX_TY0, 1.0}, x = 1.0, f;
  bt_locate_options o;
  bt_locate_result r;
  double *fields[5];
  int i;
  (void)state;
  bt_locate_options_init(&o);
  o.fuel_fraction = FX_FUEL;
  fields[0] = &o.mpa_sigma_rad;
  fields[1] = &o.fuel_fraction;
  fields[2] = &o.fuel_sigma;
  fields[3] = &o.prior_no_break;
  fields[4] = &o.model_sigma_rad;
  for (i = 0; i < 5; i++) {
    const double keep = *fields[i];
    *fields[i] = NAN;
    assert_int_equal(bt_locate(set, 1, before, after, &o, &r), BT_E_INPUT_NONFINITE);
    *fields[i] = keep;
  }
  o.prior_no_break = 0.0;
  assert_int_equal(bt_locate(set, 1, before, after, &o, &r), BT_E_PRIOR);
  o.prior_no_break = 0.5;
  for (i = 0; i < 3; i++) { /* a non-finite component anywhere, before or after */
    const double keep = after[i];
    after[i] = INFINITY;
    assert_int_equal(bt_locate(set, 1, before, after, &o, &r), BT_E_INPUT_NONFINITE);
    after[i] = keep;
  }
  assert_int_equal(bt_locate(set, 1, NULL, after, &o, &r), BT_E_NULL);
  assert_int_equal(bt_locate(set, 1, before, NULL, &o, &r), BT_E_NULL);
  assert_int_equal(bt_locate_neg2ll(set, 1, before, after, &o, 0, 0, 1, &x, NULL), BT_E_NULL);
  assert_int_equal(bt_locate_neg2ll(set, 1, before, after, NULL, 0, 0, 1, &x, &f), BT_E_NULL);
  x = -1e-9;
  assert_int_equal(bt_locate_neg2ll(set, 1, before, after, &o, 0, 0, 1, &x, &f), BT_E_LOCATION);
  x = 0.0;
  assert_int_equal(bt_locate_neg2ll(set, 1, before, after, &o, 0, 0, 1, &x, &f), BT_OK);
  assert_int_equal(bt_locate_neg2ll(set, 1, before, after, &o, 0, 0, 0, &x, &f), BT_OK);
}

/* A table set whose fuel slope overflows (a second table with an intact
 * tilt of 1e200): no finite likelihood, a status instead of NaN. */
static void locate_degenerate(void **state) {
  static unsigned char b2[FX_CAP];
  const size_t n = fx_build(b2, sizeof b2, &fx_default);
  const double before[3] = {FX_TX0, FX_TY0, 1.0}, after[3] = {FX_TX0 + 1e-4, FX_TY0, 1.0};
  double x = 1.0, f;
  bt_table t2;
  const bt_table *set[2];
  bt_locate_options o;
  bt_locate_result r;
  (void)state;
  fx_f64(b2 + BT_HDR_FUEL_FRACTION, 0.4);
  fx_f64(b2 + BT_HDR_INTACT_TILT, 1e200);
  fx_fix_crc(b2, n);
  assert_int_equal(bt_table_load(&t2, b2, n), BT_OK);
  set[0] = &tab;
  set[1] = &t2;
  bt_locate_options_init(&o);
  o.fuel_fraction = 0.35;
  o.fuel_sigma = 0.01;
  assert_int_equal(bt_locate(set, 2, before, after, &o, &r), BT_E_DEGENERATE);
  assert_int_equal(bt_locate_neg2ll(set, 2, before, after, &o, 0, 0, 1, &x, &f), BT_OK);
  assert_true(f == HUGE_VAL); /* cannot be evaluated: impossible */
}

/* Finite table values whose combination is not: an intact tilt whose
 * square overflows, and an inertia whose interpolation across fuels does
 * (partial sums of 1.7e308 with weights 0.70 + 0.39). */
static void eval_degenerate(void **state) {
  static unsigned char b[4][FX_CAP];
  static const double fuels[4] = {0.1, 0.2, 0.35, 0.5};
  bt_table t[4];
  const bt_table *set[4];
  bt_state s;
  bt_eval_result r;
  size_t n;
  int i;
  (void)state;
  n = fx_build(b[0], FX_CAP, &fx_default);
  fx_f64(b[0] + BT_HDR_INTACT_TILT, 1e200);
  fx_fix_crc(b[0], n);
  assert_int_equal(bt_table_load(&t[0], b[0], n), BT_OK);
  bt_state_init(&s, 4);
  assert_int_equal(bt_eval(&t[0], &s, &r), BT_E_DEGENERATE);
  for (i = 0; i < 4; i++) {
    n = fx_build(b[i], FX_CAP, &fx_default);
    fx_f64(b[i] + BT_HDR_FUEL_FRACTION, fuels[i]);
    fx_f64(b[i] + BT_HDR_INTACT_INERTIA, 1.7e308);
    fx_fix_crc(b[i], n);
    assert_int_equal(bt_table_load(&t[i], b[i], n), BT_OK);
    set[i] = &t[i];
    assert_int_equal(bt_eval(&t[i], &s, &r), BT_OK); /* each table alone is fine */
  }
  assert_int_equal(bt_eval_fuel(set, 4, 0.12, &s, &r), BT_E_DEGENERATE);
}

/* More interval segments than room: boom 0's tau1 zig-zags between two
 * values over 21 knots (10 peaks) with tau2 constant, and the shift sits on
 * the peak value, so the likelihood-ratio set has one segment per peak. */
static void many_segments(void **state) {
  static unsigned char b[FX_CAP];
  const fx_spec spec = {4, 21, 0, 0};
  const size_t n = fx_build(b, sizeof b, &spec);
  const uint32_t sec = fx_section(b, 0);
  const double base = fx_intact(0, 4, BT_Q_TAU1), tau2 = fx_intact(0, 4, BT_Q_TAU2);
  double u[3], v[3], before[3] = {FX_TX0, FX_TY0, 1.0}, after[3];
  bt_table t;
  const bt_table *set[1] = {&t};
  bt_locate_options o;
  bt_locate_result r;
  uint32_t k;
  int found = 0;
  (void)state;
  b[sec + BT_BOOM_MONOTONE + BT_Q_TAU1] = 0; /* mode 0: free curves */
  b[sec + BT_BOOM_MONOTONE + BT_Q_TAU2] = 0;
  for (k = 0; k < spec.n_knots; k++) {
    fx_f32(b + fx_coef_at(b, 0, 0, BT_Q_TAU1, k), base + (k % 2u ? 1e-3 : 0.0));
    fx_f32(b + fx_coef_at(b, 0, 0, BT_Q_TAU1, k) + 4, 0.0);
    fx_f32(b + fx_coef_at(b, 0, 0, BT_Q_TAU2, k), tau2);
    fx_f32(b + fx_coef_at(b, 0, 0, BT_Q_TAU2, k) + 4, 0.0);
  }
  fx_fix_crc(b, n);
  assert_int_equal(bt_table_load(&t, b, n), BT_OK);
  fx_frame(0, 4, u, v);
  after[0] = (double)(float)(base + 1e-3) * u[0] + (double)(float)tau2 * v[0];
  after[1] = (double)(float)(base + 1e-3) * u[1] + (double)(float)tau2 * v[1];
  after[2] = 1.0;
  bt_locate_options_init(&o);
  o.fuel_fraction = FX_FUEL;
  o.mpa_sigma_rad = 1e-5;
  assert_int_equal(bt_locate(set, 1, before, after, &o, &r), BT_OK);
  for (k = 0; k < r.n_candidates; k++) {
    const bt_locate_candidate *c = &r.candidate[k];
    if (c->boom != 0 || c->mode != BT_MODE_SEVERED) continue;
    found = 1;
    assert_int_equal(c->n_segments, BT_LOCATE_MAX_SEGMENTS);
    assert_int_equal(c->merged, 1);
    assert_true(c->segment_m[0][0] < fx_knot(1, 21) && c->segment_m[0][1] > fx_knot(1, 21));
    /* the last segment runs on to the last peak */
    assert_true(c->segment_m[BT_LOCATE_MAX_SEGMENTS - 1][1] > fx_knot(19, 21));
  }
  assert_true(found);
}

/* Loader corners: an attachment so far out that its distance from the axis
 * overflows, flags above +1, a pair section too short for its fixed part,
 * a directory running past the body, sections that leave a gap. */
static void loader_corners(void **state) {
  static unsigned char b[FX_CAP];
  const fx_spec one = {1, 2, 0, 0};
  size_t n;
  bt_table t;
  uint32_t boom0;
  (void)state;
  n = fx_build(b, sizeof b, &fx_default);
  boom0 = fx_section(b, 0);
  fx_f64(b + boom0 + BT_BOOM_ATTACHMENT, 1.7e308);
  fx_f64(b + boom0 + BT_BOOM_ATTACHMENT + 8, 1.7e308);
  fx_fix_crc(b, n);
  assert_int_equal(bt_table_load(&t, b, n), BT_E_RANGE);
  assert_int_equal(t.fail_offset, boom0 + BT_BOOM_ATTACHMENT);

  n = fx_build(b, sizeof b, &fx_default);
  b[boom0 + BT_BOOM_MONOTONE + 5] = 2; /* mode 0, quantity 5 */
  fx_fix_crc(b, n);
  assert_int_equal(bt_table_load(&t, b, n), BT_E_RANGE);
  assert_int_equal(t.fail_mode, 0);
  assert_int_equal(t.fail_quantity, 5);

  /* the last section (pair 1) cut to 16 bytes; the CRC follows at once */
  n = fx_build(b, sizeof b, &fx_default);
  {
    const uint32_t last = fx_default.n_booms + 1u, entry = FX_HDR + BT_DIR_ENTRY_BYTES * last;
    const uint32_t off = fx_section(b, last);
    fx_u32(b + entry + BT_DIR_SIZE, 16u);
    fx_u32(b + BT_HDR_TOTAL_BYTES, off + 16u + BT_CRC_BYTES);
    n = off + 16u + BT_CRC_BYTES;
    fx_fix_crc(b, n);
    assert_int_equal(bt_table_load(&t, b, n), BT_E_SIZE_MISMATCH);
    assert_int_equal(t.fail_section, BT_SECTION_PAIR);
    assert_int_equal(t.fail_index, 1);
  }

  /* a header so long that the directory after it runs into the CRC */
  n = fx_build(b, sizeof b, &one);
  fx_u32(b + BT_HDR_HEADER_BYTES, (uint32_t)(n - BT_CRC_BYTES));
  fx_fix_crc(b, n);
  assert_int_equal(bt_table_load(&t, b, n), BT_E_SIZE_MISMATCH);
  assert_int_equal(t.fail_offset, n - BT_CRC_BYTES);
  assert_int_equal(t.fail_section, BT_SECTION_HEADER);

  /* a gap between the last section and the CRC */
  n = fx_build(b, sizeof b, &one);
  {
    static unsigned char g[FX_CAP];
    memcpy(g, b, n - BT_CRC_BYTES);
    memset(g + n - BT_CRC_BYTES, 0, 8);
    fx_u32(g + BT_HDR_TOTAL_BYTES, (uint32_t)(n + 8));
    fx_fix_crc(g, n + 8);
    assert_int_equal(bt_table_load(&t, g, n + 8), BT_E_SIZE_MISMATCH);
    assert_int_equal(t.fail_offset, n - BT_CRC_BYTES);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(curve_and_eval_arguments),
      cmocka_unit_test(eigen_arguments_and_corners),
      cmocka_unit_test(invert_and_phi_arguments),
      cmocka_unit_test(locate_arguments),
      cmocka_unit_test(locate_degenerate),
      cmocka_unit_test(eval_degenerate),
      cmocka_unit_test(many_segments),
      cmocka_unit_test(loader_corners),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
