/* bt_locate_pair and bt_pair_posterior on the shipped tables' compact pair
 * grids: known answers (a shift built from the tables' own two-boom tilt
 * at a known (X_i, X_j) gives it back: an identifiable adjacent pair, and
 * the consistent curve of an opposite pair, which holds the truth), the
 * probabilities against single breaks and no break, and the input rules.
 * tests/gen/test_locate_pair_lib.cpp compares the calls with the
 * generator's full-model estimate. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <string.h>
#include <cmocka.h>

#include "boomtab.h"
#include "bt_test.h"
#include "lib/fixture.h"
#include "../../tables/mms-like-f0.20.c"
#include "../../tables/mms-like-f0.30.c"
#include "../../tables/mms-like-f0.40.c"

static bt_table tab[3];
static const bt_table *tp[3];
static bt_pair_candidate cand[24]; /* 6 pairs x 4 mode pairs */
static bt_locate_result single;

static int setup(void **state) {
  (void)state;
  if (bt_table_load(&tab[0], boomtab_table_mms_like_f0_20, boomtab_table_mms_like_f0_20_len) !=
          BT_OK ||
      bt_table_load(&tab[1], boomtab_table_mms_like_f0_30, boomtab_table_mms_like_f0_30_len) !=
          BT_OK ||
      bt_table_load(&tab[2], boomtab_table_mms_like_f0_40, boomtab_table_mms_like_f0_40_len) !=
          BT_OK)
    return 1;
  tp[0] = &tab[1];
  tp[1] = &tab[2];
  tp[2] = &tab[0]; /* any order */
  return 0;
}

/* Before (intact) and after MPAs of booms a, b broken at xa, xb (modes
 * ma, mb), from the 0.3 table's two-boom tilt. */
static void observe(uint32_t a, uint32_t ma, double xa, uint32_t b, uint32_t mb, double xb,
                    double before[3], double after[3]) {
  double t[2];
  assert_int_equal(bt_pair_tilt(&tab[1], a, ma, xa, b, mb, xb, t), BT_OK);
  before[0] = tab[1].intact_tilt[0];
  before[1] = tab[1].intact_tilt[1];
  before[2] = 1.0;
  after[0] = t[0];
  after[1] = t[1];
  after[2] = 1.0;
}

static void opts(bt_locate_options *o) {
  bt_locate_options_init(o);
  o->fuel_fraction = 0.3;
  o->fuel_sigma = 0.01;
  o->mpa_sigma_rad = 1.7453292519943295e-5;
}

static void adjacent_identifiable(void **state) {
  static const double xs[][2] = {{30.0, 40.0}, {20.0, 52.0}, {57.03, 20.0}};
  bt_locate_options o;
  size_t n;
  (void)state;
  opts(&o);
  for (n = 0; n < sizeof xs / sizeof xs[0]; n++) {
    double before[3], after[3];
    bt_pair_candidate *r = &cand[0];
    uint32_t a;
    observe(0, BT_MODE_SEVERED, xs[n][0], 2, BT_MODE_SEVERED, xs[n][1], before, after);
    /* booms given in either order: out holds them ascending */
    assert_int_equal(
        bt_locate_pair(tp, 3, before, after, &o, 2, BT_MODE_SEVERED, 0, BT_MODE_SEVERED, r), BT_OK);
    assert_int_equal(r->boom_i, 0);
    assert_int_equal(r->boom_j, 2);
    assert_true(r->identifiable);
    assert_int_equal(r->rank, 2);
    assert_true(r->condition >= 1.0 && isfinite(r->condition));
    assert_near(r->chi2_min, 0.0, 1e-6);
    assert_true(r->n_solutions >= 1 && r->solution[0].x_m[0] == r->x_m[0]);
    for (a = 0; a < 2; a++) {
      assert_near(r->x_m[a], xs[n][a], 1e-3);
      assert_true(r->interval_m[a][0] <= xs[n][a] && xs[n][a] <= r->interval_m[a][1]);
      assert_true(r->sigma_m[a] > 0.0 && r->sigma_m[a] < 5.0);
      assert_near(r->f_b[a], r->x_m[a] / tab[1].boom[a == 0 ? 0 : 2].length_m, 1e-15);
    }
    assert_true(r->weak_extent_m <= 0.1 * tab[1].boom[0].length_m);
    assert_true(isfinite(r->log_evidence));
    assert_true(r->evaluations > r->n_nodes[0] * r->n_nodes[1]);
  }
}

/* A fuel between two tables: the observation is the fuel-weighted blend of
 * the 0.3 and 0.4 tables' two-boom tilts (bt_locate's shift model between
 * tables), so the search must give the truth back at chi2 ~ 0; read at
 * the 0.3 table's own fuel the same observation gives another point. */
static void between_tables(void **state) {
  static const double xa = 30.0, xb = 40.0, w = 0.25; /* fuel 0.325 */
  bt_locate_options o;
  double t3[2], t4[2], before[3], after[3];
  bt_pair_candidate *r = &cand[0];
  uint32_t a;
  (void)state;
  opts(&o);
  o.fuel_fraction = 0.3 + w * 0.1;
  assert_int_equal(bt_pair_tilt(&tab[1], 0, BT_MODE_SEVERED, xa, 2, BT_MODE_SEVERED, xb, t3),
                   BT_OK);
  assert_int_equal(bt_pair_tilt(&tab[2], 0, BT_MODE_SEVERED, xa, 2, BT_MODE_SEVERED, xb, t4),
                   BT_OK);
  for (a = 0; a < 2; a++) {
    before[a] = (1.0 - w) * tab[1].intact_tilt[a] + w * tab[2].intact_tilt[a];
    after[a] = (1.0 - w) * t3[a] + w * t4[a];
  }
  before[2] = after[2] = 1.0;
  assert_int_equal(
      bt_locate_pair(tp, 3, before, after, &o, 0, BT_MODE_SEVERED, 2, BT_MODE_SEVERED, r), BT_OK);
  assert_true(r->identifiable);
  assert_near(r->chi2_min, 0.0, 1e-6);
  assert_near(r->x_m[0], xa, 1e-3);
  assert_near(r->x_m[1], xb, 1e-3);
  /* read at the 0.3 table's own fuel, the same observation gives another
   * point, 0.13 m from the truth here (two shift components, two unknowns:
   * it still fits) */
  o.fuel_fraction = 0.3;
  assert_int_equal(
      bt_locate_pair(tp, 3, before, after, &o, 0, BT_MODE_SEVERED, 2, BT_MODE_SEVERED, r), BT_OK);
  assert_true(hypot(r->x_m[0] - xa, r->x_m[1] - xb) > 0.01);
}

/* Opposite booms: the two tilts nearly cancel along a curve; the truth
 * lies on the consistent curve, every sample of it inside the set. */
static void opposite_curve(void **state) {
  bt_locate_options o;
  double before[3], after[3], best = HUGE_VAL, u_prev = -1.0;
  bt_pair_candidate *r = &cand[0];
  uint32_t k;
  (void)state;
  opts(&o);
  observe(0, BT_MODE_SEVERED, 30.0, 1, BT_MODE_SEVERED, 40.0, before, after);
  assert_int_equal(
      bt_locate_pair(tp, 3, before, after, &o, 0, BT_MODE_SEVERED, 1, BT_MODE_SEVERED, r), BT_OK);
  assert_false(r->identifiable);
  assert_true(r->n_curve >= 10);
  for (k = 0; k < r->n_curve; k++) {
    const bt_pair_point *p = &r->curve[k];
    const double u = p->x_m[r->curve_along_first ? 0 : 1];
    const double d = hypot(p->x_m[0] - 30.0, p->x_m[1] - 40.0);
    assert_true(p->neg2ll <= r->neg2ll_min + BT_PAIR_DCHI2);
    assert_true(u > u_prev);
    u_prev = u;
    if (d < best) best = d;
  }
  assert_true(best < 2.0); /* slices every 0.8 m along u: the truth is between two */
  assert_near(r->chi2_min, 0.0, 1e-3);
}

static void posterior_against_single(void **state) {
  bt_locate_options o;
  double before[3], after[3], two = -1.0, sum = 0.0;
  uint32_t a, b, ma, mb, k = 0, truth = 99;
  (void)state;
  opts(&o);
  observe(1, BT_MODE_UNDEPLOYED, 35.0, 3, BT_MODE_SEVERED, 50.0, before, after);
  assert_true(bt_locate(tp, 3, before, after, &o, &single) == BT_OK ||
              bt_locate(tp, 3, before, after, &o, &single) == BT_E_NO_FIT);
  for (a = 0; a < 4; a++)
    for (b = a + 1; b < 4; b++)
      for (ma = 0; ma < 2; ma++)
        for (mb = 0; mb < 2; mb++) {
          assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, a, ma, b, mb, &cand[k]), BT_OK);
          if (a == 1 && b == 3 && ma == BT_MODE_UNDEPLOYED && mb == BT_MODE_SEVERED) truth = k;
          k++;
        }
  assert_int_equal(bt_pair_posterior(&single, o.prior_no_break, 0.05, cand, 24, &two), BT_OK);
  for (k = 0; k < 24; k++) sum += cand[k].probability;
  assert_near(sum, 1.0, 1e-12);
  assert_true(cand[truth].probability > 0.2);
  assert_true(two > 0.999); /* no single break makes this shift */
  /* a single break: two booms are no more likely than their prior says */
  observe(0, BT_MODE_SEVERED, 25.0, 2, BT_MODE_SEVERED, tab[1].boom[2].length_m, before, after);
  assert_int_equal(bt_locate(tp, 3, before, after, &o, &single), BT_OK);
  for (k = 0; k < 24; k++) {
    const uint32_t i = k / 4, m = k % 4;
    static const uint32_t pi[6] = {0, 0, 0, 1, 1, 2}, pj[6] = {1, 2, 3, 2, 3, 3};
    assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, pi[i], m / 2, pj[i], m % 2, &cand[k]),
                     BT_OK);
  }
  assert_int_equal(bt_pair_posterior(&single, o.prior_no_break, 0.05, cand, 24, &two), BT_OK);
  assert_true(two < 0.05);
}

static void input_rules(void **state) {
  bt_locate_options o;
  double before[3], after[3], two;
  static unsigned char fx[FX_CAP];
  static bt_table f;
  const bt_table *fp[1] = {&f};
  size_t n;
  (void)state;
  opts(&o);
  observe(0, 0, 30.0, 2, 0, 40.0, before, after);
  assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, 0, 0, 2, 0, NULL), BT_E_NULL);
  assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, 1, 0, 1, 0, cand), BT_E_BOOM_INDEX);
  assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, 0, 0, 4, 0, cand), BT_E_BOOM_INDEX);
  assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, 0, 2, 1, 0, cand), BT_E_MODE);
  o.fuel_fraction = 0.5;
  assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, 0, 0, 1, 0, cand), BT_E_FUEL_RANGE);
  opts(&o);
  o.mpa_sigma_rad = 0.0;
  assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, 0, 0, 1, 0, cand), BT_E_SIGMA);
  opts(&o);
  after[2] = -1.0;
  assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, 0, 0, 1, 0, cand), BT_E_DIRECTION);
  after[2] = 1.0;
  /* a 1.0 table without pair sections for the booms */
  n = fx_build(fx, sizeof fx, &fx_default);
  assert_int_equal(bt_table_load(&f, fx, n), BT_OK);
  o.fuel_fraction = f.fuel_fraction;
  o.fuel_sigma = 0.0;
  assert_int_equal(bt_locate_pair(fp, 1, before, after, &o, 2, 0, 3, 0, cand), BT_E_NO_PAIR_GRID);
  { /* its full pair grid (0, 1, severed, severed): the search reads it,
     * not compact terms, and gives the truth back */
    double t[2];
    assert_int_equal(
        bt_pair_tilt(&f, 0, 0, 0.4 * f.boom[0].length_m, 1, 0, 0.7 * f.boom[1].length_m, t), BT_OK);
    before[0] = f.intact_tilt[0];
    before[1] = f.intact_tilt[1];
    after[0] = t[0];
    after[1] = t[1];
    assert_int_equal(bt_locate_pair(fp, 1, before, after, &o, 0, 0, 1, 0, cand), BT_OK);
    assert_true(cand[0].chi2_min < 1e-6);
    assert_true(isfinite(cand[0].log_evidence));
    opts(&o);
    observe(0, 0, 30.0, 2, 0, 40.0, before, after);
  }
  assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, 4, 0, 5, 0, cand), BT_E_BOOM_INDEX);
  assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, 4, 0, 0, 0, cand), BT_E_BOOM_INDEX);
  assert_int_equal(bt_locate_pair(tp, 3, before, after, &o, 0, 0, 1, 7, cand), BT_E_MODE);
  /* posterior rules */
  assert_int_equal(bt_pair_posterior(NULL, 0.5, 0.05, cand, 1, &two), BT_E_NULL);
  assert_int_equal(bt_pair_posterior(&single, 0.5, 0.05, NULL, 1, &two), BT_E_NULL);
  assert_int_equal(bt_pair_posterior(&single, 0.5, 0.05, cand, 0, &two), BT_E_PRIOR);
  assert_int_equal(bt_pair_posterior(&single, 1.0, 0.05, cand, 1, &two), BT_E_PRIOR);
  assert_int_equal(bt_pair_posterior(&single, 0.5, 0.0, cand, 1, &two), BT_E_PRIOR);
  assert_int_equal(bt_pair_posterior(&single, 0.0, 0.05, cand, 1, &two), BT_E_PRIOR);
  assert_int_equal(bt_pair_posterior(&single, NAN, 0.05, cand, 1, &two), BT_E_PRIOR);
  assert_int_equal(bt_pair_posterior(&single, 0.5, 1.0, cand, 1, &two), BT_E_PRIOR);
  assert_int_equal(bt_pair_posterior(&single, 0.5, NAN, cand, 1, &two), BT_E_PRIOR);
  /* without two_boom only the pairs' own probabilities: one pair has all */
  cand[0].log_evidence = -3.0;
  assert_int_equal(bt_pair_posterior(&single, 0.5, 0.05, cand, 1, NULL), BT_OK);
  assert_near(cand[0].probability, 1.0, 1e-15);
  cand[0].log_evidence = -HUGE_VAL;
  assert_int_equal(bt_pair_posterior(&single, 0.5, 0.05, cand, 1, &two), BT_E_DEGENERATE);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(adjacent_identifiable), cmocka_unit_test(opposite_curve),
      cmocka_unit_test(between_tables),        cmocka_unit_test(posterior_against_single),
      cmocka_unit_test(input_rules),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
