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

#define CHECK(c) do { if (!(c)) __builtin_trap(); } while (0)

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
  CHECK(r.principal_moments[0] >= r.principal_moments[1] && r.principal_moments[1] >= r.principal_moments[2]);
  CHECK(isfinite(r.phi1_deg) && isfinite(r.phi2_deg));
}

static void exercise(const bt_table *t, const uint8_t *d, size_t n) {
  bt_state s;
  uint32_t b, c;
  int m;
  bt_state_init(&s, t->boom_count);
  check_eval(t, &s);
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
    copy[size - 4] = (uint8_t)crc; copy[size - 3] = (uint8_t)(crc >> 8);
    copy[size - 2] = (uint8_t)(crc >> 16); copy[size - 1] = (uint8_t)(crc >> 24);
    if (bt_table_load(&t, copy, size) == BT_OK) exercise(&t, data, size);
    free(copy);
    return 0;
  }
  if (rc == BT_OK) exercise(&t, data, size);
  else CHECK(t.loaded == 0 && bt_strerror(rc)[0] != 0);
  return 0;
}
