/* bt_locate: known answers from the real tables (a shift built from a
 * table's own curves at a known X gives that X, the right boom, and an
 * interval holding it), the fuel slope, mode ambiguity, no-break, scale
 * invariance, and the input rules. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <cmocka.h>

#include "boomtab.h"
#include "bt_test.h"
#include "../../tables/mms-like-f0.20.c"
#include "../../tables/mms-like-f0.30.c"
#include "../../tables/mms-like-f0.40.c"

static bt_table tab[3];
static const bt_table *tp[3];

static int setup(void **state) {
  (void)state;
  if (bt_table_load(&tab[0], boomtab_table_mms_like_f0_20, boomtab_table_mms_like_f0_20_len) !=
      BT_OK)
    return 1;
  if (bt_table_load(&tab[1], boomtab_table_mms_like_f0_30, boomtab_table_mms_like_f0_30_len) !=
      BT_OK)
    return 1;
  if (bt_table_load(&tab[2], boomtab_table_mms_like_f0_40, boomtab_table_mms_like_f0_40_len) !=
      BT_OK)
    return 1;
  tp[0] = &tab[2];
  tp[1] = &tab[0];
  tp[2] = &tab[1]; /* any order */
  return 0;
}

/* MPA after a break of boom k at x (mode m) from the 0.3 table's curves. */
static void after_mpa(unsigned k, int m, double x, double a[3]) {
  double t1, t2, dy;
  const bt_boom_view *b = &tab[1].boom[k];
  assert_int_equal(bt_curve_eval(&tab[1], k, m, BT_Q_TAU1, x, &t1, &dy), BT_OK);
  assert_int_equal(bt_curve_eval(&tab[1], k, m, BT_Q_TAU2, x, &t2, &dy), BT_OK);
  a[0] = t1 * b->u[0] + t2 * b->v[0];
  a[1] = t1 * b->u[1] + t2 * b->v[1];
  a[2] = 1.0;
}

static void opts(bt_locate_options *o) {
  bt_locate_options_init(o);
  o->fuel_fraction = 0.3;
  o->fuel_sigma = 0.01;
}

static const bt_locate_candidate *find(const bt_locate_result *r, uint32_t k, uint32_t m) {
  uint32_t i;
  for (i = 0; i < r->n_candidates; i++)
    if (r->candidate[i].boom == k && r->candidate[i].mode == m) return &r->candidate[i];
  return NULL;
}

static void known_answers(void **state) {
  static const double xs[] = {5.0, 20.0, 45.0, 56.9, 57.03, 58.0, 58.85};
  unsigned k;
  size_t i;
  int m;
  (void)state;
  for (k = 0; k < 4; k++)
    for (m = 0; m < BT_MODE_COUNT; m++)
      for (i = 0; i < sizeof xs / sizeof xs[0]; i++) {
        double before[3] = {tab[1].intact_tilt[0], tab[1].intact_tilt[1], 1.0}, after[3], pk = 0;
        bt_locate_options o;
        bt_locate_result r;
        const bt_locate_candidate *c;
        uint32_t s, j;
        int inside = 0;
        opts(&o);
        after_mpa(k, m, xs[i], after);
        assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_OK);
        assert_true(r.no_break_probability < 1e-6);
        for (j = 0; j < r.n_candidates; j++)
          if (r.candidate[j].boom == k) pk += r.candidate[j].probability;
        assert_true(pk > 0.999); /* the right boom */
        c = find(&r, k, m);
        assert_non_null(c);
        assert_near(c->x_m, xs[i], xs[i] > 57.0 && xs[i] < 58.8 ? 0.5 : 0.05);
        assert_true(c->chi2_min < 1e-3);
        for (s = 0; s < c->n_segments; s++) {
          assert_true(c->segment_m[s][0] <= c->segment_m[s][1]);
          assert_true(c->segment_m[s][0] >= 0.0 && c->segment_m[s][1] <= tab[1].boom[k].length_m);
          if (xs[i] >= c->segment_m[s][0] && xs[i] <= c->segment_m[s][1]) inside = 1;
        }
        assert_true(inside);
        for (j = 1; j < r.n_candidates; j++)
          assert_true(r.candidate[j - 1].probability >= r.candidate[j].probability);
      }
}

/* Where both modes reach the same shift (mid-wire), neither wins. */
static void mode_ambiguity(void **state) {
  double before[3] = {tab[1].intact_tilt[0], tab[1].intact_tilt[1], 1.0}, after[3];
  bt_locate_options o;
  bt_locate_result r;
  (void)state;
  opts(&o);
  after_mpa(1, BT_MODE_SEVERED, 30.0, after);
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_OK);
  assert_true(find(&r, 1, 0)->probability > 0.3 && find(&r, 1, 1)->probability > 0.3);
}

static void no_break_and_scale(void **state) {
  double before[3] = {0.001, -0.002, 1.0}, after[3] = {0.001, -0.002, 1.0}, big[3];
  bt_locate_options o;
  bt_locate_result r, r2;
  (void)state;
  opts(&o);
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_OK);
  assert_true(r.no_break_probability > 0.99);
  /* non-unit vectors: the same answer for any positive scale */
  after_mpa(2, BT_MODE_SEVERED, 12.0, after);
  after[0] += before[0] - tab[1].intact_tilt[0];
  after[1] += before[1] - tab[1].intact_tilt[1];
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_OK);
  big[0] = 1e3 * after[0];
  big[1] = 1e3 * after[1];
  big[2] = 1e3 * after[2];
  before[0] *= 1e-3;
  before[1] *= 1e-3;
  before[2] *= 1e-3;
  assert_int_equal(bt_locate(tp, 3, before, big, &o, &r2), BT_OK);
  assert_near(r2.candidate[0].x_m, r.candidate[0].x_m, 1e-6);
  assert_near(r2.candidate[0].probability, r.candidate[0].probability, 1e-9);
  assert_near(r.candidate[0].x_m, 12.0, 0.05);
  /* one table: fuel sigma ignored, still works */
  assert_int_equal(bt_locate(tp + 2, 1, before, big, &o, &r2), BT_OK);
  assert_near(r2.candidate[0].x_m, 12.0, 0.05);
}

static void input_rules(void **state) {
  double before[3] = {0, 0, 1}, after[3] = {0.5, 0.5, 1}, zero[3] = {0, 0, 0}, down[3] = {0, 0, -1};
  double nanv[3] = {NAN, 0, 1};
  bt_locate_options o;
  bt_locate_result r;
  bt_table bad;
  const bt_table *bp[1] = {&bad};
  const bt_table *dup[2] = {&tab[1], &tab[1]};
  (void)state;
  opts(&o);
  /* a shift far outside every curve */
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_NO_FIT);
  assert_int_equal(bt_locate(NULL, 3, before, after, &o, &r), BT_E_NULL);
  assert_int_equal(bt_locate(tp, 3, NULL, after, &o, &r), BT_E_NULL);
  assert_int_equal(bt_locate(tp, 3, before, after, NULL, &r), BT_E_NULL);
  assert_int_equal(bt_locate(tp, 3, before, after, &o, NULL), BT_E_NULL);
  /* the table-set refusals are those of every multi-table function
   * (test_table_set.c); here the real tables */
  assert_int_equal(bt_locate(tp, 0, before, after, &o, &r), BT_E_SET_COUNT);
  assert_int_equal(bt_locate(tp, BT_MAX_TABLES + 1u, before, after, &o, &r), BT_E_SET_COUNT);
  memset(&bad, 0, sizeof bad);
  assert_int_equal(bt_locate(bp, 1, before, after, &o, &r), BT_E_NOT_LOADED);
  assert_int_equal(bt_locate(dup, 2, before, after, &o, &r), BT_E_SET_FUEL_DUPLICATE);
  assert_int_equal(bt_locate(tp, 3, zero, after, &o, &r), BT_E_ZERO_VECTOR);
  assert_int_equal(bt_locate(tp, 3, before, down, &o, &r), BT_E_DIRECTION);
  assert_int_equal(bt_locate(tp, 3, nanv, after, &o, &r), BT_E_INPUT_NONFINITE);
  o.mpa_sigma_rad = 0.0;
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_SIGMA);
  o.mpa_sigma_rad = -1e-5;
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_SIGMA);
  opts(&o);
  o.fuel_sigma = -0.1;
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_SIGMA);
  opts(&o);
  o.model_sigma_rad = -1e-9;
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_SIGMA);
  opts(&o);
  o.model_sigma_rad = 1e200; /* its square overflows */
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_SIGMA);
  opts(&o);
  o.fuel_fraction = 1.5;
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_FUEL_RANGE);
  opts(&o);
  o.fuel_fraction = 0.0; /* inside [0, 1] but below the tables: never extrapolated */
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_FUEL_RANGE);
  o.fuel_fraction = 0.45;
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_FUEL_RANGE);
  bt_locate_options_init(&o); /* no default fuel */
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_INPUT_NONFINITE);
  opts(&o);
  o.prior_no_break = 1.0;
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_PRIOR);
  opts(&o);
  o.model_sigma_rad = NAN;
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_E_INPUT_NONFINITE);
}

/* bt_locate_neg2ll is the likelihood bt_locate scans: on a dense grid its
 * minimum sits at the candidate's ML X (within a grid step), and the
 * interval ends it reported are where it crosses min + 9. */
static void likelihood_profile(void **state) {
  double before[3] = {0, 0, 1}, after[3], x[2001], f[2001], fml, fend[2];
  const double xt = 44.0;
  bt_locate_options o;
  bt_locate_result r;
  const bt_locate_candidate *c;
  const double L = tab[1].boom[2].length_m;
  uint32_t i, ibest = 0;
  (void)state;
  opts(&o);
  after_mpa(2, BT_MODE_SEVERED, xt, after);
  before[0] = tab[1].intact_tilt[0];
  before[1] = tab[1].intact_tilt[1];
  after[0] += 1e-5; /* a little off the curve, so chi2_min > 0 */
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &r), BT_OK);
  c = find(&r, 2, BT_MODE_SEVERED);
  assert_non_null(c);
  for (i = 0; i <= 2000; i++) x[i] = L * i / 2000.0;
  assert_int_equal(bt_locate_neg2ll(tp, 3, before, after, &o, 2, BT_MODE_SEVERED, 2001, x, f),
                   BT_OK);
  for (i = 1; i <= 2000; i++)
    if (f[i] < f[ibest]) ibest = i;
  assert_near(x[ibest], c->x_m, L / 2000.0);
  assert_int_equal(bt_locate_neg2ll(tp, 3, before, after, &o, 2, BT_MODE_SEVERED, 1, &c->x_m, &fml),
                   BT_OK);
  assert_true(fml <= f[ibest] + 1e-9);
  assert_true(c->n_segments == 1u && c->segment_m[0][0] > 0.0 && c->segment_m[0][1] < L);
  assert_int_equal(
      bt_locate_neg2ll(tp, 3, before, after, &o, 2, BT_MODE_SEVERED, 2, c->segment_m[0], fend),
      BT_OK);
  assert_near(fend[0] - fml, BT_LOCATE_DCHI2, 1e-3);
  assert_near(fend[1] - fml, BT_LOCATE_DCHI2, 1e-3);
  /* errors */
  assert_int_equal(bt_locate_neg2ll(tp, 3, before, after, &o, 4, 0, 1, x, f), BT_E_BOOM_INDEX);
  assert_int_equal(bt_locate_neg2ll(tp, 3, before, after, &o, 0, 7, 1, x, f), BT_E_MODE);
  x[0] = L + 1e-6;
  assert_int_equal(bt_locate_neg2ll(tp, 3, before, after, &o, 0, 0, 1, x, f), BT_E_LOCATION);
  x[0] = NAN;
  assert_int_equal(bt_locate_neg2ll(tp, 3, before, after, &o, 0, 0, 1, x, f), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_locate_neg2ll(tp, 3, before, after, &o, 0, 0, 1, NULL, f), BT_E_NULL);
  o.mpa_sigma_rad = 0.0;
  assert_int_equal(bt_locate_neg2ll(tp, 3, before, after, &o, 0, 0, 1, &c->x_m, f), BT_E_SIGMA);
}

/* An MPA sigma so small that the shift's chi2 overflows (2 sigma^2
 * underflows to 0 below about 1e-154 rad; one table, so no fuel sigma
 * widens the covariance): every hypothesis and "no
 * break" have zero likelihood, so the answer is undefined.  The library
 * says so (BT_E_DEGENERATE) instead of returning NaN probabilities; at
 * 1e-100 rad the chi2 is finite and the answer defined. */
static void overflowing_chi2(void **state) {
  double before[3] = {0.001, -0.002, 1.0}, after[3] = {0.002, -0.002, 1.0};
  bt_locate_options o;
  bt_locate_result r;
  int rc;
  (void)state;
  opts(&o);
  o.mpa_sigma_rad = 1e-100;
  rc = bt_locate(tp + 2, 1, before, after, &o, &r);
  assert_true(rc == BT_OK || rc == BT_E_NO_FIT);
  assert_finite(r.chi2_no_break);
  assert_finite(r.no_break_probability);
  o.mpa_sigma_rad = 1e-160;
  assert_int_equal(bt_locate(tp + 2, 1, before, after, &o, &r), BT_E_DEGENERATE);
  o.mpa_sigma_rad = 1e-300;
  assert_int_equal(bt_locate(tp + 2, 1, before, after, &o, &r), BT_E_DEGENERATE);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(overflowing_chi2),   cmocka_unit_test(likelihood_profile),
      cmocka_unit_test(known_answers),      cmocka_unit_test(mode_ambiguity),
      cmocka_unit_test(no_break_and_scale), cmocka_unit_test(input_rules),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
