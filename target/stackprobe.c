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
static bt_locate_result lr;
static bt_locate_options lo;
static bt_pair_candidate pcand; /* 11 KB: static */
static int which, arg_boom, arg_mode, arg_m2;
static unsigned arg_b2;
static double arg_x, arg_y, before[3], after[3], nll_x[4], nll_f[4];

#define BT_TABLE_LEN BT_CAT(BT_TABLE_SYM, _len)
#include "table_set.h"

enum {
  F_LOAD,
  F_EVAL,
  F_INVERT,
  F_PHI,
  F_CURVE,
  F_EVAL_FUEL,
  F_FUEL_SELECT,
  F_SET_CHECK,
  F_LOCATE,
  F_NEG2LL,
  F_EIGEN,
  F_CRC,
  F_STRERROR,
  F_STATE_INIT,
  F_OPTIONS_INIT,
  F_PHI_SIGMA,
  F_PAIR_TILT,
  F_LOCATE_PAIR,
  F_PAIR_POSTERIOR,
  F_COUNT
};
static const char *names[F_COUNT] = {"bt_table_load",
                                     "bt_eval",
                                     "bt_invert",
                                     "bt_phi_from_mpa",
                                     "bt_curve_eval",
                                     "bt_eval_fuel",
                                     "bt_fuel_select",
                                     "bt_table_set_check",
                                     "bt_locate",
                                     "bt_locate_neg2ll",
                                     "bt_eigen_sym3",
                                     "bt_crc32",
                                     "bt_strerror",
                                     "bt_state_init",
                                     "bt_locate_options_init",
                                     "bt_phi_sigma_from_mpa_sigma",
                                     "bt_pair_tilt",
                                     "bt_locate_pair",
                                     "bt_pair_posterior"};

/* The calls, out of line so their frames start below the probe's. */
__attribute__((noinline)) static int call(void) {
  double phi, w[BT_FUEL_MAX_NODES];
  uint32_t idx[BT_FUEL_MAX_NODES], n, bad;
  switch (which) {
    case F_LOAD:
      return bt_table_load(&tab, BT_TABLE_SYM, (size_t)BT_TABLE_LEN);
    case F_EVAL:
      return bt_eval(&tab, &st, &er);
    case F_INVERT:
      return bt_invert(&tab, (unsigned)arg_boom, (uint32_t)arg_mode, arg_x, arg_y, &ir);
    case F_PHI:
      return bt_phi_from_mpa(er.mpa, er.principal_axes[0], &phi);
    case F_CURVE: {
      double y, dy;
      return bt_curve_eval(&tab, (unsigned)arg_boom, (uint32_t)arg_mode, BT_Q_PHI, arg_x, &y, &dy);
    }
    case F_EVAL_FUEL:
      return bt_eval_fuel(set, SET_N, arg_x, &st, &er);
    case F_FUEL_SELECT:
      return bt_fuel_select(set, SET_N, arg_x, idx, w, &n);
    case F_SET_CHECK:
      return bt_table_set_check(set, SET_N, &bad);
    case F_LOCATE:
      return bt_locate(set, SET_N, before, after, &lo, &lr);
    case F_NEG2LL:
      return bt_locate_neg2ll(set, SET_N, before, after, &lo, (uint32_t)arg_boom,
                              (uint32_t)arg_mode, 4, nll_x, nll_f);
    case F_EIGEN:
      return bt_eigen_sym3((const double(*)[3])er.inertia, er.principal_moments, er.principal_axes);
    case F_CRC:
      return (int)(bt_crc32(0, BT_TABLE_SYM, 64) & 1u);
    case F_STRERROR:
      return bt_strerror(arg_mode)[0];
    case F_STATE_INIT:
      bt_state_init(&st, tab.boom_count);
      return 0;
    case F_OPTIONS_INIT:
      bt_locate_options_init(&lo);
      return 0;
    case F_LOCATE_PAIR:
      return bt_locate_pair(set, SET_N, before, after, &lo, (unsigned)arg_boom, (uint32_t)arg_mode,
                            arg_b2, (uint32_t)arg_m2, &pcand);
    case F_PAIR_POSTERIOR: {
      double two;
      return bt_pair_posterior(&lr, lo.prior_no_break, 0.05, &pcand, 1, &two);
    }
    case F_PAIR_TILT: {
      double tl[2];
      return bt_pair_tilt(&tab, (unsigned)arg_boom, (uint32_t)arg_mode, arg_x, arg_b2,
                          (uint32_t)arg_m2, arg_y, tl);
    }
    default:
      return bt_phi_sigma_from_mpa_sigma(arg_y) > 0.0;
  }
}

/* Bytes of stack used below this function's SP by call(). */
__attribute__((noinline)) static uint32_t probe(void) {
  uint32_t sp, i;
  volatile uint32_t *lo_;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  lo_ = (volatile uint32_t *)(uintptr_t)(sp - PAINT_BYTES);
  for (i = 0; i < PAINT_BYTES / 4u - 4u; i++) lo_[i] = PAINT; /* keep 16 B margin */
  (void)call();
  for (i = 0; i < PAINT_BYTES / 4u - 4u && lo_[i] == PAINT; i++) {
  }
  return PAINT_BYTES - 4u * i;
}

static uint32_t best[F_COUNT];
static void run(int f) {
  uint32_t u;
  which = f;
  if ((u = probe()) > best[f]) best[f] = u;
}

int main(void) {
  static const double fr[] = {0.0, 0.05, 0.37, 0.5, 0.81, 0.999999};
  static const double fuels[] = {0.05, 0.1, 0.3, 0.45, 0.7};
  unsigned b, p;
  int m, f;
  size_t i, j;
  run(F_LOAD);
  if (tab.loaded != BT_TABLE_LOADED) {
    printf("stackprobe: table did not load\n");
    return 1;
  }
  if (build_set() != BT_OK) {
    printf("stackprobe: table set not built\n");
    return 1;
  }
  run(F_STATE_INIT);
  run(F_OPTIONS_INIT);
  run(F_SET_CHECK);
  bt_state_init(&st, tab.boom_count);
  run(F_EVAL);
  for (b = 0; b < tab.boom_count; b++)
    for (i = 0; i < sizeof fr / sizeof fr[0]; i++) {
      bt_state_init(&st, tab.boom_count);
      st.boom[b].fraction = fr[i];
      run(F_EVAL);
      run(F_EIGEN);
      for (j = 0; j < sizeof fuels / sizeof fuels[0]; j++) {
        arg_x = fuels[j];
        run(F_EVAL_FUEL);
        run(F_FUEL_SELECT);
      }
    }
  for (p = 0; p < tab.pair_count; p++)
    for (i = 0; i + 1 < sizeof fr / sizeof fr[0]; i++) {
      bt_state_init(&st, tab.boom_count);
      st.boom[tab.pair[p].boom_i].fraction = fr[i];
      st.boom[tab.pair[p].boom_i].mode = tab.pair[p].mode_i;
      st.boom[tab.pair[p].boom_j].fraction = fr[i + 1];
      st.boom[tab.pair[p].boom_j].mode = tab.pair[p].mode_j;
      run(F_EVAL);
      run(F_PHI);
      for (j = 0; j < sizeof fuels / sizeof fuels[0]; j++) {
        arg_x = fuels[j];
        run(F_EVAL_FUEL);
      }
    }
  for (b = 0; b < tab.boom_count; b++)
    for (m = 0; m < BT_MODE_COUNT; m++) {
      double phi0, d;
      (void)bt_curve_eval(&tab, b, (uint32_t)m, BT_Q_PHI, 0.0, &phi0, &d);
      for (i = 0; i < sizeof fr / sizeof fr[0]; i++) {
        arg_boom = (int)b;
        arg_mode = m;
        arg_x = phi0 * fr[i];
        arg_y = 1e-4 * phi0 + 1e-12;
        run(F_INVERT);
        run(F_PHI_SIGMA);
        arg_x = fr[i] * tab.boom[b].length_m;
        run(F_CURVE);
      }
    }
  /* bt_locate: a break of boom 0 (both modes), on a table and between
   * tables with a fuel error (the fuel-slope path) */
  for (m = 0; m < BT_MODE_COUNT; m++)
    for (j = 0; j < 2; j++) {
      break_mpas(0, m, 0.37 * tab.boom[0].length_m, before, after);
      bt_locate_options_init(&lo);
      lo.fuel_fraction = j == 0 ? tab.fuel_fraction : 0.45;
      lo.fuel_sigma = j == 0 ? 0.0 : 0.02;
      run(F_LOCATE);
      for (i = 0; i < 4; i++) nll_x[i] = fr[i] * tab.boom[0].length_m;
      arg_boom = 0;
      arg_mode = m;
      run(F_NEG2LL);
    }
  /* bt_pair_tilt: every pair and modes (compact section, full grid or none) */
  for (b = 0; b < tab.boom_count; b++)
    for (arg_b2 = b + 1u; arg_b2 < tab.boom_count; arg_b2++)
      for (m = 0; m < BT_MODE_COUNT * BT_MODE_COUNT; m++) {
        arg_boom = (int)b;
        arg_mode = m / BT_MODE_COUNT;
        arg_m2 = m % BT_MODE_COUNT;
        arg_x = 0.37 * tab.boom[b].length_m;
        arg_y = 0.81 * tab.boom[arg_b2].length_m;
        run(F_PAIR_TILT);
      }
  /* bt_locate_pair: a two-boom shift of booms 0 and 1, every mode pair of
   * them and of 0 with the last boom, known fuel and a fuel error */
  {
    double tl[2];
    if (bt_pair_tilt(&tab, 0, 0, 0.4 * tab.boom[0].length_m, 1, 0, 0.7 * tab.boom[1].length_m,
                     tl) == BT_OK) {
      before[0] = tab.intact_tilt[0], before[1] = tab.intact_tilt[1], before[2] = 1.0;
      after[0] = tl[0], after[1] = tl[1], after[2] = 1.0;
      for (j = 0; j < 2; j++)
        for (m = 0; m < BT_MODE_COUNT * BT_MODE_COUNT; m++) {
          bt_locate_options_init(&lo);
          lo.fuel_fraction = j == 0 ? tab.fuel_fraction : 0.45;
          lo.fuel_sigma = j == 0 ? 0.0 : 0.02;
          arg_boom = 0;
          arg_mode = m / BT_MODE_COUNT;
          arg_m2 = m % BT_MODE_COUNT;
          arg_b2 = 1;
          run(F_LOCATE_PAIR);
          arg_b2 = tab.boom_count - 1u;
          run(F_LOCATE_PAIR);
          run(F_PAIR_POSTERIOR);
        }
    }
  }
  for (f = 0; f < 64; f++) {
    arg_mode = f;
    run(F_STRERROR);
  }
  run(F_CRC);
  for (f = 0; f < F_COUNT; f++)
    printf("  %-28s measured %4lu B (whole call, libm and soft-double helpers included)\n",
           names[f], (unsigned long)best[f]);
  return 0;
}
