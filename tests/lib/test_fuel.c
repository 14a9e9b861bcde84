/* bt_eval_fuel / bt_fuel_select on fixture tables: the stencil reproduces a
 * cubic in fuel exactly; the refusals of their own (the table-set ones are
 * in test_table_set.c). */
#include "bt_test.h"
#include "boomtab.h"
#include "fixture.h"
#include "frame_check.h"

#define NT 5
static unsigned char buf[NT + 2][FX_CAP];
static size_t len[NT + 2];
static bt_table tab[NT + 2];
static const double fuels[NT] = {0.1, 0.2, 0.3, 0.45, 0.6}; /* uneven on purpose */

/* Intact CM x made a cubic in fuel, so the 4-table stencil must return it
 * exactly (to rounding). */
static double cubic(double f) {
  return 0.01 + 0.02 * f - 0.03 * f * f + 0.05 * f * f * f;
}

static void make(int i, double fuel, const fx_spec *s, uint64_t hash) {
  len[i] = fx_build(buf[i], FX_CAP, s);
  fx_f64(buf[i] + 40, fuel);
  fx_u64(buf[i] + 32, hash);
  fx_f64(buf[i] + 96, cubic(fuel));
  fx_fix_crc(buf[i], len[i]);
  assert_int_equal(bt_table_load(&tab[i], buf[i], len[i]), BT_OK);
}

static int setup(void **state) {
  int i;
  fx_spec three = fx_default;
  (void)state;
  three.n_booms = 3;
  for (i = 0; i < NT; i++) make(i, fuels[i], &fx_default, 0x0123456789ABCDEFull);
  make(NT, 0.25, &fx_default, 0x1111111111111111ull); /* other spacecraft */
  make(NT + 1, 0.25, &three, 0x0123456789ABCDEFull);  /* other boom count */
  return 0;
}

static void cubic_reproduced_any_order(void **state) {
  const bt_table *t[NT] = {&tab[3], &tab[0], &tab[4], &tab[2], &tab[1]};
  bt_state s;
  bt_eval_result r;
  uint32_t idx[BT_FUEL_MAX_NODES], n = 0, i;
  double w[BT_FUEL_MAX_NODES], sum = 0;
  (void)state;
  bt_state_init(&s, 4);
  assert_int_equal(bt_fuel_select(t, NT, 0.25, idx, w, &n), BT_OK);
  assert_int_equal(n, 4);
  for (i = 0; i < n; i++) sum += w[i];
  assert_near(sum, 1.0, 1e-14);
  for (i = 1; i < n; i++) assert_true(t[idx[i - 1]]->fuel_fraction < t[idx[i]]->fuel_fraction);
  assert_int_equal(bt_eval_fuel(t, NT, 0.25, &s, &r), BT_OK);
  assert_near(r.cm_m[0], cubic(0.25), 1e-15);
  assert_int_equal(bt_eval_fuel(t, NT, 0.55, &s, &r), BT_OK); /* one-sided */
  assert_near(r.cm_m[0], cubic(0.55), 1e-15);
  assert_int_equal(bt_eval_fuel(t, NT, 0.3, &s, &r), BT_OK); /* on a table */
  assert_near(r.cm_m[0], cubic(0.3), 0.0);
  /* Two tables: linear. */
  assert_int_equal(bt_fuel_select(t + 3, 2, 0.25, idx, w, &n), BT_OK);
  assert_int_equal(n, 2);
  assert_near(w[0], 0.5, 1e-15);
  /* A shortened boom goes through bt_eval of each table. */
  s.boom[2].fraction = 0.5;
  assert_int_equal(bt_eval_fuel(t, NT, 0.25, &s, &r), BT_OK);
  assert_int_equal(r.n_shortened, 1);
  assert_finite(r.phi1_deg);
}

/* Every field of two results equal (0 tolerance: bit for bit up to the
 * sign of zero). */
static void same_result(const bt_eval_result *a, const bt_eval_result *b) {
  int i, j;
  for (i = 0; i < 3; i++) {
    assert_near(a->cm_m[i], b->cm_m[i], 0.0);
    assert_near(a->principal_moments[i], b->principal_moments[i], 0.0);
    assert_near(a->mpa[i], b->mpa[i], 0.0);
    for (j = 0; j < 3; j++) {
      assert_near(a->inertia[i][j], b->inertia[i][j], 0.0);
      assert_near(a->principal_axes[i][j], b->principal_axes[i][j], 0.0);
    }
  }
  assert_near(a->phi1_deg, b->phi1_deg, 0.0);
  assert_near(a->phi2_deg, b->phi2_deg, 0.0);
  assert_int_equal(a->n_shortened, b->n_shortened);
}

/* On a table's fuel, bt_eval_fuel is that table's bt_eval in every field
 * (intact, one boom in each mode, a pair); between tables it is the
 * result of the interpolated quantities: its principal frame holds
 * (frame_check.h) and its MPA is unit. */
static void on_table_is_bt_eval(void **state) {
  const bt_table *t[NT] = {&tab[3], &tab[0], &tab[4], &tab[2], &tab[1]};
  bt_state s;
  bt_eval_result rf, re;
  int k, m;
  (void)state;
  for (k = -1; k < 4; k++)
    for (m = 0; m < BT_MODE_COUNT; m++) {
      bt_state_init(&s, 4);
      s.ref_boom = 1;
      if (k >= 0) {
        s.boom[k].fraction = 0.3 + 0.1 * k;
        s.boom[k].mode = (uint32_t)m;
      }
      assert_int_equal(bt_eval_fuel(t, NT, 0.45, &s, &rf), BT_OK);
      assert_int_equal(bt_eval(&tab[3], &s, &re), BT_OK);
      same_result(&rf, &re);
      assert_int_equal(bt_eval_fuel(t, NT, 0.4, &s, &rf), BT_OK);
      assert_near(rf.mpa[0] * rf.mpa[0] + rf.mpa[1] * rf.mpa[1] + rf.mpa[2] * rf.mpa[2], 1.0,
                  4e-16);
      (void)fc_check_result(&rf); /* the frame about the MPA */
    }
  /* a pair of the fixture's grids */
  bt_state_init(&s, 4);
  s.boom[0].fraction = 0.25;
  s.boom[1].fraction = 0.6;
  assert_int_equal(bt_eval_fuel(t, NT, 0.1, &s, &rf), BT_OK);
  assert_int_equal(bt_eval(&tab[0], &s, &re), BT_OK);
  same_result(&rf, &re);
  assert_int_equal(rf.n_shortened, 2);
}

static void refusals(void **state) {
  const bt_table *ok[NT] = {&tab[0], &tab[1], &tab[2], &tab[3], &tab[4]};
  const bt_table *hash[3] = {&tab[0], &tab[NT], &tab[1]};
  bt_state s;
  bt_eval_result r;
  uint32_t idx[BT_FUEL_MAX_NODES], n;
  double w[BT_FUEL_MAX_NODES];
  (void)state;
  bt_state_init(&s, 4);
  assert_int_equal(bt_eval_fuel(NULL, 1, 0.2, &s, &r), BT_E_NULL);
  assert_int_equal(bt_eval_fuel(ok, NT, 0.2, NULL, &r), BT_E_NULL);
  assert_int_equal(bt_eval_fuel(ok, NT, 0.2, &s, NULL), BT_E_NULL);
  assert_int_equal(bt_fuel_select(ok, NT, 0.2, NULL, w, &n), BT_E_NULL);
  assert_int_equal(bt_fuel_select(ok, NT, 0.2, idx, NULL, &n), BT_E_NULL);
  assert_int_equal(bt_fuel_select(ok, NT, 0.2, idx, w, NULL), BT_E_NULL);
  assert_int_equal(bt_eval_fuel(hash, 3, 0.2, &s, &r), BT_E_SET_SPACECRAFT);
  assert_int_equal(bt_eval_fuel(ok, NT, 0.0999, &s, &r), BT_E_FUEL_RANGE);
  assert_int_equal(bt_eval_fuel(ok, NT, 0.61, &s, &r), BT_E_FUEL_RANGE);
  assert_int_equal(bt_eval_fuel(ok, NT, NAN, &s, &r), BT_E_INPUT_NONFINITE);
  assert_int_equal(bt_eval_fuel(ok, 1, 0.15, &s, &r), BT_E_FUEL_RANGE);
  assert_int_equal(bt_eval_fuel(ok, 1, 0.1, &s, &r), BT_OK); /* one table, its fuel */
  s.n_booms = 3;                                             /* bt_eval's own checks pass through */
  assert_int_equal(bt_eval_fuel(ok, NT, 0.2, &s, &r), BT_E_BOOM_COUNT);
  assert_int_equal(bt_eval_fuel(ok, NT, 0.25, &s, &r), BT_E_BOOM_COUNT);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(cubic_reproduced_any_order),
      cmocka_unit_test(on_table_is_bt_eval),
      cmocka_unit_test(refusals),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
