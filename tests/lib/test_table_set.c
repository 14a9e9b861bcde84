/* Table sets: one check for every multi-table function.  Each bad set is
 * refused with the same code (and bt_table_set_check names the same table)
 * whether it goes to bt_table_set_check, bt_fuel_select, bt_eval_fuel,
 * bt_locate or bt_locate_neg2ll; a fuel outside the set's range is refused
 * by all of them alike. */
#include "bt_test.h"
#include "boomtab.h"
#include "fixture.h"

#define NT 4
enum { T_HASH = NT, T_BOOMS, T_ATTACH, T_LENGTH, T_COPY, N_ALL };
static unsigned char buf[N_ALL][FX_CAP];
static bt_table tab[N_ALL];
static const double fuels[NT] = {0.1, 0.2, 0.35, 0.5};

static size_t build(int i, double fuel, const fx_spec *s) {
  const size_t n = fx_build(buf[i], FX_CAP, s);
  fx_f64(buf[i] + BT_HDR_FUEL_FRACTION, fuel);
  return n;
}

static void load(int i, size_t n) {
  fx_fix_crc(buf[i], n);
  assert_int_equal(bt_table_load(&tab[i], buf[i], n), BT_OK);
}

static int setup(void **state) {
  fx_spec three = fx_default;
  size_t n;
  uint32_t boom3;
  int i;
  (void)state;
  three.n_booms = 3;
  for (i = 0; i < NT; i++) load(i, build(i, fuels[i], &fx_default));
  n = build(T_HASH, 0.25, &fx_default); /* another spacecraft */
  fx_u64(buf[T_HASH] + BT_HDR_SPACECRAFT_HASH, 0x1111111111111111ull);
  load(T_HASH, n);
  load(T_BOOMS, build(T_BOOMS, 0.25, &three)); /* another boom count */
  n = build(T_ATTACH, 0.25, &fx_default);      /* boom 2 attached 1 um higher */
  fx_f64(buf[T_ATTACH] + fx_section(buf[T_ATTACH], 2) + BT_BOOM_ATTACHMENT + 16u, 1.051 + 1e-6);
  load(T_ATTACH, n);
  n = build(T_LENGTH, 0.25, &fx_default); /* boom 3 (no pair grid) 2 um longer */
  boom3 = fx_section(buf[T_LENGTH], 3);
  fx_f64(buf[T_LENGTH] + boom3 + BT_BOOM_LENGTH, FX_L + 2e-6);
  fx_f64(buf[T_LENGTH] + fx_knots_at(buf[T_LENGTH], 3) + 8u * (fx_default.n_knots - 1u),
         FX_L + 2e-6);
  load(T_LENGTH, n);
  load(T_COPY, build(T_COPY, fuels[1], &fx_default)); /* a second table at 0.2 */
  return 0;
}

/* What every multi-table function says about `set` at `fuel`; all must
 * agree.  Returns that code. */
static int every_entry_point(const bt_table *const set[], uint32_t n, double fuel) {
  const double before[3] = {0, 0, 1}, after[3] = {1e-4, 0, 1}, x = 1.0;
  uint32_t idx[BT_FUEL_MAX_NODES], n_used, bad;
  double w[BT_FUEL_MAX_NODES], f;
  bt_state s;
  bt_eval_result e;
  bt_locate_options o;
  bt_locate_result r;
  int rc_check, rc;
  bt_state_init(&s, 4);
  bt_locate_options_init(&o);
  o.fuel_fraction = fuel;
  rc_check = bt_table_set_check(set, n, &bad);
  rc = bt_fuel_select(set, n, fuel, idx, w, &n_used);
  if (rc_check != BT_OK) assert_int_equal(rc, rc_check);
  assert_int_equal(bt_eval_fuel(set, n, fuel, &s, &e), rc);
  rc = bt_locate(set, n, before, after, &o, &r);
  if (rc == BT_E_NO_FIT) rc = BT_OK; /* a result, not a refusal */
  assert_int_equal(rc, bt_eval_fuel(set, n, fuel, &s, &e));
  assert_int_equal(bt_locate_neg2ll(set, n, before, after, &o, 0, BT_MODE_SEVERED, 1, &x, &f), rc);
  return rc;
}

static void every_refusal_has_one_code(void **state) {
  const bt_table *ok[NT] = {&tab[2], &tab[0], &tab[3], &tab[1]}; /* any order */
  const bt_table *with_null[3] = {&tab[0], &tab[1], NULL};
  const bt_table *hash[3] = {&tab[0], &tab[T_HASH], &tab[1]};
  const bt_table *booms[2] = {&tab[0], &tab[T_BOOMS]};
  const bt_table *attach[3] = {&tab[0], &tab[1], &tab[T_ATTACH]};
  const bt_table *length[2] = {&tab[T_LENGTH], &tab[0]};
  const bt_table *dup[3] = {&tab[0], &tab[1], &tab[T_COPY]};
  const bt_table *same_twice[2] = {&tab[0], &tab[0]};
  const bt_table *many[BT_MAX_TABLES + 1];
  bt_table unloaded;
  const bt_table *not_loaded[2] = {&tab[0], &unloaded};
  uint32_t i, bad = 0;
  (void)state;
  memset(&unloaded, 0, sizeof unloaded);
  for (i = 0; i <= BT_MAX_TABLES; i++) many[i] = &tab[0];
  assert_int_equal(every_entry_point(ok, NT, 0.3), BT_OK);
  assert_int_equal(every_entry_point(ok, 0, 0.3), BT_E_SET_COUNT);
  assert_int_equal(every_entry_point(many, BT_MAX_TABLES + 1, 0.1), BT_E_SET_COUNT);
  assert_int_equal(every_entry_point(with_null, 3, 0.15), BT_E_NULL);
  assert_int_equal(every_entry_point(not_loaded, 2, 0.1), BT_E_NOT_LOADED);
  assert_int_equal(every_entry_point(hash, 3, 0.15), BT_E_SET_SPACECRAFT);
  assert_int_equal(every_entry_point(booms, 2, 0.15), BT_E_SET_GEOMETRY);
  assert_int_equal(every_entry_point(attach, 3, 0.15), BT_E_SET_GEOMETRY);
  assert_int_equal(every_entry_point(length, 2, 0.15), BT_E_SET_GEOMETRY);
  assert_int_equal(every_entry_point(dup, 3, 0.15), BT_E_SET_FUEL_DUPLICATE);
  assert_int_equal(every_entry_point(same_twice, 2, 0.1), BT_E_SET_FUEL_DUPLICATE);
  assert_int_equal(every_entry_point(NULL, 1, 0.1), BT_E_NULL);
  /* which table: the first that fails, none for a bad count */
  assert_int_equal(bt_table_set_check(with_null, 3, &bad), BT_E_NULL);
  assert_int_equal(bad, 2);
  assert_int_equal(bt_table_set_check(hash, 3, &bad), BT_E_SET_SPACECRAFT);
  assert_int_equal(bad, 1);
  assert_int_equal(bt_table_set_check(length, 2, &bad), BT_E_SET_GEOMETRY);
  assert_int_equal(bad, 1);
  assert_int_equal(bt_table_set_check(dup, 3, &bad), BT_E_SET_FUEL_DUPLICATE);
  assert_int_equal(bad, 2);
  assert_int_equal(bt_table_set_check(ok, 0, &bad), BT_E_SET_COUNT);
  assert_int_equal(bad, BT_NO_INDEX);
  assert_int_equal(bt_table_set_check(ok, NT, &bad), BT_OK);
  assert_int_equal(bad, BT_NO_INDEX);
  assert_int_equal(bt_table_set_check(ok, NT, NULL), BT_OK);
}

/* A fuel outside [0.1, 0.5] is refused alike; inside and on the ends it
 * is accepted; one table takes only its own fuel. */
static void fuel_range_is_one_rule(void **state) {
  const bt_table *ok[NT] = {&tab[3], &tab[1], &tab[0], &tab[2]};
  const bt_table *one[1] = {&tab[1]};
  (void)state;
  assert_int_equal(every_entry_point(ok, NT, 0.0999), BT_E_FUEL_RANGE);
  assert_int_equal(every_entry_point(ok, NT, 0.5001), BT_E_FUEL_RANGE);
  assert_int_equal(every_entry_point(ok, NT, 0.0), BT_E_FUEL_RANGE);
  assert_int_equal(every_entry_point(ok, NT, -1.0), BT_E_FUEL_RANGE);
  assert_int_equal(every_entry_point(ok, NT, 2.0), BT_E_FUEL_RANGE);
  assert_int_equal(every_entry_point(ok, NT, 0.1), BT_OK);
  assert_int_equal(every_entry_point(ok, NT, 0.5), BT_OK);
  assert_int_equal(every_entry_point(ok, NT, 0.27), BT_OK);
  assert_int_equal(every_entry_point(ok, NT, 0.12), BT_OK); /* stencil one-sided, upward */
  assert_int_equal(every_entry_point(one, 1, 0.2), BT_OK);
  assert_int_equal(every_entry_point(one, 1, 0.21), BT_E_FUEL_RANGE);
  assert_int_equal(every_entry_point(ok, NT, NAN), BT_E_INPUT_NONFINITE);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(every_refusal_has_one_code),
      cmocka_unit_test(fuel_range_is_one_rule),
  };
  return cmocka_run_group_tests(tests, setup, NULL);
}
