/* Target programs' table set (target/vectors.c, target/stackprobe.c):
 * bt_fuel_select, bt_eval_fuel, bt_table_set_check, bt_locate and
 * bt_locate_neg2ll need tables at several fuels of one spacecraft.  These
 * are copies of the linked table in RAM at other fuel fractions, each
 * changed as a fuel change would change it, within the format's rules: the
 * intact CM, inertia and tilt of the header moved, every curve without a
 * monotone flag scaled (its float32 values rounded again; no rule to
 * break), the monotone ones (tilt, PHI) kept, so the loader accepts every
 * copy.  The intact tilt moving makes the predicted shift depend on the
 * fuel, so bt_locate's fuel slope is not zero.  Every copy is built from
 * the same bytes with IEEE arithmetic on every target, so host and targets
 * hold the same tables.  Include after BT_TABLE_SYM / BT_TABLE_LEN and
 * `tab` (the loaded linked table) are defined.  Also the MPAs of a break
 * from the linked table's curves, which both programs feed to bt_locate. */
#ifndef BT_TARGET_TABLE_SET_H
#define BT_TARGET_TABLE_SET_H

#include <stdint.h>
#include <string.h>

#include "boomtab.h"

#define SET_N 5u
#define SET_CAP 65536u
static unsigned char set_buf[SET_N - 1u][SET_CAP];
static bt_table set_tab[SET_N - 1u];
static const bt_table *set[SET_N]; /* any order: the functions sort by fuel */
static const double set_fuel[SET_N - 1u] = {0.05, 0.15, 0.6, 0.85};

static void wr_u32(unsigned char *p, uint32_t v) {
  p[0] = (unsigned char)v, p[1] = (unsigned char)(v >> 8), p[2] = (unsigned char)(v >> 16);
  p[3] = (unsigned char)(v >> 24);
}
static uint32_t rd_u32(const unsigned char *p) {
  return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}
static void wr_f64(unsigned char *p, double d) {
  uint64_t u;
  memcpy(&u, &d, 8);
  wr_u32(p, (uint32_t)u);
  wr_u32(p + 4, (uint32_t)(u >> 32));
}
static double rd_f64(const unsigned char *p) {
  uint64_t u = (uint64_t)rd_u32(p) | (uint64_t)rd_u32(p + 4) << 32;
  double d;
  memcpy(&d, &u, 8);
  return d;
}
static void scale_f32(unsigned char *p, double s) {
  uint32_t u = rd_u32(p);
  float f;
  memcpy(&f, &u, 4);
  f = (float)((double)f * s);
  memcpy(&u, &f, 4);
  wr_u32(p, u);
}

/* Copy k of the linked table at fuel set_fuel[k] (nudged off the linked
 * table's own fuel), loaded into set_tab[k]; the load status.  Offsets:
 * tables/FORMAT.md sec. 2 (fuel 40, intact CM 96, inertia 120, tilt 168). */
static int make_copy(unsigned k) {
  unsigned char *b = set_buf[k];
  const double df = set_fuel[k] - tab.fuel_fraction;
  double fuel = set_fuel[k];
  unsigned i, m, q, kn;
  memcpy(b, BT_TABLE_SYM, (size_t)BT_TABLE_LEN);
  if (fuel == tab.fuel_fraction) fuel += 0.01;
  wr_f64(b + 40, fuel);
  for (i = 0; i < 3; i++) wr_f64(b + 96 + 8 * i, rd_f64(b + 96 + 8 * i) + 0.01 * df);
  for (i = 0; i < 6; i++) wr_f64(b + 120 + 8 * i, rd_f64(b + 120 + 8 * i) * (1.0 + 0.05 * df));
  wr_f64(b + 168, rd_f64(b + 168) + 2e-4 * df);
  wr_f64(b + 176, rd_f64(b + 176) - 1e-4 * df);
  for (i = 0; i < tab.boom_count; i++) {
    const bt_boom_view *v = &tab.boom[i];
    for (m = 0; m < BT_MODE_COUNT; m++)
      for (q = 0; q < BT_Q_COUNT; q++) {
        const uint32_t at = v->coef_offset + 8u * ((m * BT_Q_COUNT + q) * v->n_knots);
        if (v->monotone[m][q] != 0) continue;
        for (kn = 0; kn < 2u * v->n_knots; kn++) scale_f32(b + at + 4u * kn, 1.0 + 0.1 * df);
      }
  }
  wr_u32(b + BT_TABLE_LEN - 4u, bt_crc32(0, b, (size_t)BT_TABLE_LEN - 4u));
  return bt_table_load(&set_tab[k], b, (size_t)BT_TABLE_LEN);
}

/* The set (the linked table first, then its copies): BT_OK, a copy's load
 * status, or -1 when the table does not fit SET_CAP. */
static int build_set(void) {
  unsigned k;
  int rc;
  if (BT_TABLE_LEN > SET_CAP) return -1;
  set[0] = &tab;
  for (k = 0; k + 1u < SET_N; k++) {
    if ((rc = make_copy(k)) != BT_OK) return rc;
    set[k + 1u] = &set_tab[k];
  }
  return BT_OK;
}

/* The MPA after a break of boom b at X (mode m), from the linked table's
 * tilt curves, and the intact one before it. */
static void break_mpas(unsigned b, int m, double x, double before[3], double after[3]) {
  const bt_boom_view *v = &tab.boom[b];
  double t1 = 0.0, t2 = 0.0, d = 0.0;
  (void)bt_curve_eval(&tab, b, (uint32_t)m, BT_Q_TAU1, x, &t1, &d);
  (void)bt_curve_eval(&tab, b, (uint32_t)m, BT_Q_TAU2, x, &t2, &d);
  before[0] = tab.intact_tilt[0], before[1] = tab.intact_tilt[1], before[2] = 1.0;
  after[0] = t1 * v->u[0] + t2 * v->v[0];
  after[1] = t1 * v->u[1] + t2 * v->v[1];
  after[2] = 1.0;
}

#endif
