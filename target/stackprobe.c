/* Cortex-M4 only: measured stack high-water mark of the API calls,
 * including what -fstack-usage cannot see (libm, libgcc's soft-double
 * helpers, memcpy).  The region below the caller's SP is painted, the call
 * made, and the lowest overwritten word found.  Prints one line per
 * function: the maximum over a set of inputs like those of vectors.c. */
#include <stdint.h>
#include <stdio.h>

#include "boomtab.h"

#ifndef BT_TABLE_SYM
#define BT_TABLE_SYM fixture_table
#endif
#define BT_CAT_(a, b) a##b
#define BT_CAT(a, b) BT_CAT_(a, b)
extern const unsigned char BT_TABLE_SYM[];
extern const unsigned long BT_CAT(BT_TABLE_SYM, _len);

#define PAINT_BYTES 8192u
#define PAINT 0xA5A5A5A5u

static bt_table tab;
static bt_state st;
static bt_eval_result er;
static bt_invert_result ir;
static int which, arg_boom, arg_mode;
static double arg_x, arg_y;

/* The calls, out of line so their frames start below the probe's. */
__attribute__((noinline)) static int call(void) {
  double phi;
  switch (which) {
    case 0:
      return bt_table_load(&tab, BT_TABLE_SYM, (size_t)BT_CAT(BT_TABLE_SYM, _len));
    case 1:
      return bt_eval(&tab, &st, &er);
    case 2:
      return bt_invert(&tab, (unsigned)arg_boom, arg_mode, arg_x, arg_y, &ir);
    case 3:
      return bt_phi_from_mpa(er.mpa, er.principal_axes[0], &phi);
    default: {
      double y, dy;
      return bt_curve_eval(&tab, (unsigned)arg_boom, arg_mode, BT_Q_PHI, arg_x, &y, &dy);
    }
  }
}

/* Bytes of stack used below this function's SP by call(). */
__attribute__((noinline)) static uint32_t probe(void) {
  uint32_t sp, i;
  volatile uint32_t *lo;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  lo = (volatile uint32_t *)(uintptr_t)(sp - PAINT_BYTES);
  for (i = 0; i < PAINT_BYTES / 4u - 4u; i++) lo[i] = PAINT; /* keep 16 B margin */
  (void)call();
  for (i = 0; i < PAINT_BYTES / 4u - 4u && lo[i] == PAINT; i++) {
  }
  return PAINT_BYTES - 4u * i;
}

int main(void) {
  static const double fr[] = {0.0, 0.05, 0.37, 0.5, 0.81, 0.999999};
  static const char *names[] = {"bt_table_load", "bt_eval", "bt_invert", "bt_phi_from_mpa",
                                "bt_curve_eval"};
  uint32_t best[5] = {0, 0, 0, 0, 0}, u;
  unsigned b, p;
  int m;
  size_t i;
  which = 0;
  best[0] = probe();
  if (tab.loaded != BT_TABLE_LOADED) {
    printf("stackprobe: table did not load\n");
    return 1;
  }
  which = 1;
  bt_state_init(&st, tab.boom_count);
  if ((u = probe()) > best[1]) best[1] = u;
  for (b = 0; b < tab.boom_count; b++)
    for (i = 0; i < sizeof fr / sizeof fr[0]; i++) {
      bt_state_init(&st, tab.boom_count);
      st.boom[b].fraction = fr[i];
      if ((u = probe()) > best[1]) best[1] = u;
    }
  for (p = 0; p < tab.pair_count; p++)
    for (i = 0; i + 1 < sizeof fr / sizeof fr[0]; i++) {
      bt_state_init(&st, tab.boom_count);
      st.boom[tab.pair[p].boom_i].fraction = fr[i];
      st.boom[tab.pair[p].boom_i].mode = (int)tab.pair[p].mode_i;
      st.boom[tab.pair[p].boom_j].fraction = fr[i + 1];
      st.boom[tab.pair[p].boom_j].mode = (int)tab.pair[p].mode_j;
      if ((u = probe()) > best[1]) best[1] = u;
      which = 3;
      if ((u = probe()) > best[3]) best[3] = u;
      which = 1;
    }
  for (b = 0; b < tab.boom_count; b++)
    for (m = 0; m < BT_MODE_COUNT; m++) {
      double phi0, d;
      (void)bt_curve_eval(&tab, b, m, BT_Q_PHI, 0.0, &phi0, &d);
      for (i = 0; i < sizeof fr / sizeof fr[0]; i++) {
        arg_boom = (int)b;
        arg_mode = m;
        arg_x = phi0 * fr[i];
        arg_y = 1e-4 * phi0 + 1e-12;
        which = 2;
        if ((u = probe()) > best[2]) best[2] = u;
        arg_x = fr[i] * tab.boom[b].length_m;
        which = 4;
        if ((u = probe()) > best[4]) best[4] = u;
      }
    }
  for (i = 0; i < 5; i++)
    printf("  %-16s measured %4lu B (whole call, libm and soft-double helpers included)\n",
           names[i], (unsigned long)best[i]);
  return 0;
}
