/* libFuzzer harness: any bytes -> load; a table that loads -> every kind of
 * evaluation and inversion, with the results' invariants checked (a broken
 * invariant traps, so the fuzzer reports it like a crash).  Inputs that
 * fail only on the CRC are retried with the CRC recomputed, so mutations
 * reach the validators behind it. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "boomtab.h"

#define CHECK(c)                \
  do {                          \
    if (!(c)) __builtin_trap(); \
  } while (0)

static double pick(const uint8_t *d, size_t n, size_t i) {
  return n ? (double)d[i % n] / 255.0 : 0.5;
}

static void check_eval(const bt_table *t, const bt_state *s) {
  bt_eval_result r;
  int i, j;
  if (bt_eval(t, s, &r) != BT_OK) return;
  for (i = 0; i < 3; i++) {
    CHECK(isfinite(r.cm_m[i]) && isfinite(r.mpa[i]) && isfinite(r.principal_moments[i]));
    for (j = 0; j < 3; j++) CHECK(isfinite(r.inertia[i][j]) && isfinite(r.principal_axes[i][j]));
  }
  CHECK(r.mpa[2] > 0.0);
  CHECK(fabs(r.mpa[0] * r.mpa[0] + r.mpa[1] * r.mpa[1] + r.mpa[2] * r.mpa[2] - 1.0) < 1e-9);
  CHECK(r.principal_moments[0] >= r.principal_moments[1] &&
        r.principal_moments[1] >= r.principal_moments[2]);
  CHECK(isfinite(r.phi1_deg) && isfinite(r.phi2_deg));
}

/* Break location on any valid table: probabilities in [0, 1] summing to 1,
 * ML X and every segment inside [0, L], the likelihood finite there. */
static void check_locate(const bt_table *t, const uint8_t *d, size_t n) {
  const bt_table *tp[1];
  double before[3], after[3], f;
  bt_locate_options o;
  bt_locate_result r;
  uint32_t i, k;
  double sum;
  int rc;
  tp[0] = t;
  before[0] = t->intact_tilt[0];
  before[1] = t->intact_tilt[1];
  before[2] = 1.0;
  after[0] = before[0] + (pick(d, n, 3) - 0.5) * 2e-3;
  after[1] = before[1] + (pick(d, n, 5) - 0.5) * 2e-3;
  after[2] = 1.0;
  bt_locate_options_init(&o);
  o.fuel_fraction = t->fuel_fraction;
  o.sigma_rad = 1e-6 + pick(d, n, 11) * 1e-4;
  rc = bt_locate(tp, 1, before, after, &o, &r);
  if (rc != BT_OK && rc != BT_E_LOCATE_NO_FIT) return;
  CHECK(r.no_break_probability >= 0.0 && r.no_break_probability <= 1.0);
  sum = r.no_break_probability;
  for (i = 0; i < r.n_candidates; i++) {
    const bt_locate_candidate *c = &r.candidate[i];
    const double L = t->boom[c->boom].length_m;
    CHECK(c->probability >= 0.0 && c->probability <= 1.0);
    CHECK(c->x_m >= 0.0 && c->x_m <= L);
    CHECK(c->n_segments >= 1u && c->n_segments <= BT_LOCATE_MAX_SEGMENTS);
    for (k = 0; k < c->n_segments; k++)
      CHECK(c->segment_m[k][0] >= 0.0 && c->segment_m[k][0] <= c->segment_m[k][1] &&
            c->segment_m[k][1] <= L);
    sum += c->probability;
    CHECK(bt_locate_neg2ll(tp, 1, before, after, &o, c->boom, c->mode, 1, &c->x_m, &f) == BT_OK);
    CHECK(!isnan(f));
  }
  CHECK(fabs(sum - 1.0) < 1e-9);
}

static void exercise(const bt_table *t, const uint8_t *d, size_t n) {
  bt_state s;
  uint32_t b, c;
  int m;
  bt_state_init(&s, t->boom_count);
  check_eval(t, &s);
  /* ~1 ms each: a quarter of the tables, chosen by the CRC's last byte */
  if (n > 0 && d[n - 1] < 64u) check_locate(t, d, n);
  for (b = 0; b < t->boom_count; b++)
    for (m = 0; m < BT_MODE_COUNT; m++) {
      bt_invert_result r;
      double y, dy, f = pick(d, n, b * 2u + (uint32_t)m), L = t->boom[b].length_m;
      bt_state_init(&s, t->boom_count);
      s.ref_boom = b;
      s.boom[b].fraction = f;
      s.boom[b].mode = m;
      check_eval(t, &s);
      for (c = b + 1; c < t->boom_count; c++) { /* pairs, and a third boom */
        s.boom[c].fraction = pick(d, n, c + 7u);
        s.boom[c].mode = n ? (int)(d[c % n] & 1u) : BT_MODE_SEVERED;
        check_eval(t, &s);
        s.boom[c].fraction = 1.0;
      }
      CHECK(bt_curve_eval(t, b, m, BT_Q_PHI, 0.0, &y, &dy) == BT_OK);
      if (bt_invert(t, b, m, y * f * 1.2, 1e-6 + pick(d, n, b) * 1e-3, &r) == BT_OK) {
        CHECK(r.x_m >= 0.0 && r.x_m <= L);
        CHECK(r.interval_m[0] >= 0.0 && r.interval_m[1] <= L);
        CHECK(r.interval_m[0] <= r.x_m + 1e-9 * L && r.x_m <= r.interval_m[1] + 1e-9 * L);
        CHECK(r.dx_3sigma_m >= 0.0 && r.dx_3sigma_m <= L);
      }
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  bt_table t;
  int rc = bt_table_load(&t, data, size);
  if (rc == BT_E_CRC) {
    uint8_t *copy = (uint8_t *)malloc(size);
    uint32_t crc;
    if (copy == NULL) return 0;
    memcpy(copy, data, size);
    crc = bt_crc32(0, copy, size - 4);
    copy[size - 4] = (uint8_t)crc;
    copy[size - 3] = (uint8_t)(crc >> 8);
    copy[size - 2] = (uint8_t)(crc >> 16);
    copy[size - 1] = (uint8_t)(crc >> 24);
    if (bt_table_load(&t, copy, size) == BT_OK) exercise(&t, data, size);
    free(copy);
    return 0;
  }
  if (rc == BT_OK)
    exercise(&t, data, size);
  else
    CHECK(t.loaded == 0 && bt_strerror(rc)[0] != 0);
  return 0;
}
