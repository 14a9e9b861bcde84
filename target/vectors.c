/* Test vectors: one program, built for the host, for a Cortex-M4 (bare
 * metal under QEMU, semihosting) and for big-endian PowerPC (qemu-ppc).
 * It loads a table linked in as a C array, runs a fixed list of library
 * calls and prints every result with %.17g, one "case field value..." per
 * line.  target/compare.c then checks the target's lines against the
 * host's (same keys, numbers equal to 1e-12 relative).
 *
 * The cases are derived from the loaded table (its booms, pair grids and
 * PHI range), so any valid table works: the fixture one by default, a
 * generated tables/<name>.c with TARGET_TABLE_C / TARGET_TABLE_SYM.
 * Strict C99, no heap, printf only: it must run where there is no OS. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "boomtab.h"

#ifndef BT_TABLE_SYM
#define BT_TABLE_SYM fixture_table
#endif
#define BT_CAT_(a, b) a##b
#define BT_CAT(a, b) BT_CAT_(a, b)
#define BT_TABLE_LEN BT_CAT(BT_TABLE_SYM, _len)

/* The shape table_c_source() writes. */
extern const unsigned char BT_TABLE_SYM[];
extern const unsigned long BT_TABLE_LEN;

#define N_ELEMS(a) (sizeof(a) / sizeof((a)[0]))

static bt_table tab; /* 4.4 KiB: static, not on a small target stack */
static unsigned long n_cases;

#include "table_set.h"

static void put_vec(const char *c, const char *f, const double *v, int n) {
  int i;
  printf("%s %s", c, f);
  for (i = 0; i < n; i++) printf(" %.17g", v[i]);
  printf("\n");
}

static void put_eval(const char *c, int rc, const bt_eval_result *r) {
  double up[6];
  int i;
  n_cases++;
  printf("%s rc %d\n", c, rc);
  if (rc != BT_OK) return;
  put_vec(c, "cm", r->cm_m, 3);
  up[0] = r->inertia[0][0];
  up[1] = r->inertia[1][1];
  up[2] = r->inertia[2][2];
  up[3] = r->inertia[0][1];
  up[4] = r->inertia[0][2];
  up[5] = r->inertia[1][2];
  put_vec(c, "J", up, 6);
  put_vec(c, "moments", r->principal_moments, 3);
  for (i = 0; i < 3; i++) {
    double col[3];
    col[0] = r->principal_axes[0][i];
    col[1] = r->principal_axes[1][i];
    col[2] = r->principal_axes[2][i];
    printf("%s axis%d", c, i);
    put_vec("", "", col, 3);
  }
  put_vec(c, "mpa", r->mpa, 3);
  printf("%s phi12_deg %.17g %.17g\n", c, r->phi1_deg, r->phi2_deg);
  printf("%s n_short %lu\n", c, (unsigned long)r->n_shortened);
}

static void put_invert(const char *c, int rc, const bt_invert_result *r) {
  n_cases++;
  printf("%s rc %d\n", c, rc);
  if (rc != BT_OK) return;
  printf("%s x %.17g %.17g\n", c, r->x_m, r->f_b);
  printf("%s slope %.17g dphi %.17g dx3s %.17g\n", c, r->dphi_dx, r->dphi, r->dx_3sigma_m);
  printf("%s interval %.17g %.17g clipped %lu\n", c, r->interval_m[0], r->interval_m[1],
         (unsigned long)r->clipped);
}

static void header_cases(void) {
  static const char digits[] = "123456789";
  const unsigned char *b = BT_TABLE_SYM;
  unsigned long n = BT_TABLE_LEN;
  printf("crc check %lu\n", (unsigned long)bt_crc32(0, digits, 9));
  printf("crc table %lu\n", (unsigned long)bt_crc32(0, b, n - 4u));
  printf("table size %lu booms %lu pairs %lu\n", (unsigned long)tab.size,
         (unsigned long)tab.boom_count, (unsigned long)tab.pair_count);
  printf("table fuel %.17g mass %.17g\n", tab.fuel_fraction, tab.total_mass_kg);
  put_vec("table", "intact_cm", tab.intact_cm_m, 3);
  put_vec("table", "intact_J", tab.intact_inertia, 6);
  put_vec("table", "intact_tilt", tab.intact_tilt, 2);
  n_cases += 2;
}

static void eigen_cases(void) {
  /* two nearly equal transverse moments, as on a spinning spacecraft */
  static const double a[3][3] = {{1200.0, -2.0, 3.0}, {0.0, 1200.000001, -1.5}, {0.0, 0.0, 1900.0}};
  static const double d[3][3] = {{5.0, 0.0, 0.0}, {0.0, 5.0, 0.0}, {0.0, 0.0, 1.0}};
  double w[3], v[3][3], col[3];
  int rc, i, k;
  const double(*m[2])[3] = {a, d};
  for (k = 0; k < 2; k++) {
    char c[16];
    sprintf(c, "eigen%d", k);
    rc = bt_eigen_sym3(m[k], w, v);
    n_cases++;
    printf("%s rc %d\n", c, rc);
    if (rc != BT_OK) continue;
    put_vec(c, "values", w, 3);
    for (i = 0; i < 3; i++) {
      col[0] = v[0][i];
      col[1] = v[1][i];
      col[2] = v[2][i];
      printf("%s vec%d", c, i);
      put_vec("", "", col, 3);
    }
  }
}

static void phi_cases(void) {
  static const double pairs[][6] = {{0.0, 0.0, 1.0, 1e-9, 0.0, 1.0},
                                    {1e-300, 2e-300, 1e-299, 1e-300, 2.0000001e-300, 1e-299},
                                    {1e300, -2e299, 3e300, 1e300, -2e299, 2.9e300},
                                    {1.0, 0.0, 0.0, -1.0, 1e-12, 0.0},
                                    {0.3, -0.2, 0.9, -0.1, 0.4, 0.8},
                                    {1.0, 2.0, 3.0, 0.0, 0.0, 0.0}};
  size_t i;
  for (i = 0; i < N_ELEMS(pairs); i++) {
    double phi = -1.0;
    int rc = bt_phi_from_mpa(pairs[i], pairs[i] + 3, &phi);
    n_cases++;
    printf("phi%lu rc %d value %.17g\n", (unsigned long)i, rc, rc == BT_OK ? phi : 0.0);
  }
}

static void curve_cases(void) {
  static const double fr[] = {0.0, 0.123, 0.5, 0.87654321, 1.0, 1.5};
  unsigned b;
  int m, q;
  size_t i;
  for (b = 0; b < tab.boom_count; b++)
    for (m = 0; m < BT_MODE_COUNT; m++)
      for (q = 0; q < BT_Q_COUNT; q++)
        for (i = 0; i < N_ELEMS(fr); i++) {
          double y = 0.0, dy = 0.0;
          int rc = bt_curve_eval(&tab, b, m, q, fr[i] * tab.boom[b].length_m, &y, &dy);
          n_cases++;
          printf("curve%u.%d.%d.%lu rc %d %.17g %.17g\n", b, m, q, (unsigned long)i, rc, y, dy);
        }
}

/* bt_pair_tilt for every ordered pair of booms and both modes each: the
 * compact sections of a 1.1 table, the full grids of a 1.0 one, and
 * BT_E_NO_PAIR_GRID where the table has neither (printed as a case too). */
static void pair_tilt_cases(void) {
  static const double fr[][2] = {{0.0, 0.0}, {0.3, 0.7}, {0.55, 0.12}, {0.9, 0.99}, {1.0, 0.5}};
  unsigned a, b;
  int ma, mb;
  size_t i;
  for (a = 0; a < tab.boom_count; a++)
    for (b = 0; b < tab.boom_count; b++)
      for (ma = 0; ma < BT_MODE_COUNT; ma++)
        for (mb = 0; mb < BT_MODE_COUNT; mb++)
          for (i = 0; i < N_ELEMS(fr); i++) {
            double tl[2] = {0.0, 0.0};
            const int rc = bt_pair_tilt(&tab, a, (uint32_t)ma, fr[i][0] * tab.boom[a].length_m, b,
                                        (uint32_t)mb, fr[i][1] * tab.boom[b].length_m, tl);
            n_cases++;
            printf("ptilt%u.%d.%u.%d.%lu rc %d %.17g %.17g\n", a, ma, b, mb, (unsigned long)i, rc,
                   tl[0], tl[1]);
          }
}

static void eval_cases(void) {
  static const double fr[] = {0.0, 0.05, 0.37, 0.5, 0.81, 0.999999};
  static const double fp[][2] = {
      {0.0, 0.0}, {0.3, 0.7}, {0.55, 0.12}, {0.9, 0.99}, {1.0 - 1e-9, 0.25}};
  bt_state s;
  bt_eval_result r;
  char c[48];
  unsigned b;
  int m;
  size_t i;
  uint32_t p;
  bt_state_init(&s, tab.boom_count);
  sprintf(c, "eval.intact");
  put_eval(c, bt_eval(&tab, &s, &r), &r);
  for (b = 0; b < tab.boom_count; b++)
    for (m = 0; m < BT_MODE_COUNT; m++)
      for (i = 0; i < N_ELEMS(fr); i++) {
        bt_state_init(&s, tab.boom_count);
        s.ref_boom = (b + 1u) % tab.boom_count;
        s.boom[b].fraction = fr[i];
        s.boom[b].mode = m;
        sprintf(c, "eval1.%u.%d.%lu", b, m, (unsigned long)i);
        put_eval(c, bt_eval(&tab, &s, &r), &r);
      }
  for (p = 0; p < tab.pair_count; p++) {
    const bt_pair_view *pv = &tab.pair[p];
    for (i = 0; i < N_ELEMS(fp); i++) {
      bt_state_init(&s, tab.boom_count);
      s.ref_boom = pv->boom_j;
      s.boom[pv->boom_i].fraction = fp[i][0];
      s.boom[pv->boom_i].mode = (int)pv->mode_i;
      s.boom[pv->boom_j].fraction = fp[i][1];
      s.boom[pv->boom_j].mode = (int)pv->mode_j;
      sprintf(c, "eval2.%lu.%lu", (unsigned long)p, (unsigned long)i);
      put_eval(c, bt_eval(&tab, &s, &r), &r);
    }
  }
  /* refusals: each status must be the same everywhere too */
  bt_state_init(&s, tab.boom_count);
  s.boom[0].fraction = 1.5;
  put_eval("evalerr.fraction", bt_eval(&tab, &s, &r), &r);
  s.boom[0].fraction = nan("");
  put_eval("evalerr.nan", bt_eval(&tab, &s, &r), &r);
  s.boom[0].fraction = 0.5;
  s.boom[0].mode = 7;
  put_eval("evalerr.mode", bt_eval(&tab, &s, &r), &r);
  bt_state_init(&s, tab.boom_count + 1u);
  put_eval("evalerr.count", bt_eval(&tab, &s, &r), &r);
  if (tab.boom_count >= 3) {
    bt_state_init(&s, tab.boom_count);
    s.boom[0].fraction = s.boom[1].fraction = s.boom[2].fraction = 0.5;
    put_eval("evalerr.three", bt_eval(&tab, &s, &r), &r);
  }
  if (tab.boom_count >= 2) { /* undeployed/undeployed: not in the fixture */
    bt_state_init(&s, tab.boom_count);
    s.boom[0].fraction = s.boom[tab.boom_count - 1u].fraction = 0.5;
    s.boom[0].mode = s.boom[tab.boom_count - 1u].mode = BT_MODE_UNDEPLOYED;
    put_eval("evalerr.pair", bt_eval(&tab, &s, &r), &r);
  }
}

static void invert_cases(void) {
  static const double share[] = {1.0, 0.999, 0.75, 0.5, 0.25, 0.01, 1e-6, 0.0};
  bt_invert_result r;
  bt_eval_result e0, e1;
  bt_state s;
  char c[48];
  unsigned b;
  int m;
  size_t i;
  for (b = 0; b < tab.boom_count; b++)
    for (m = 0; m < BT_MODE_COUNT; m++) {
      double phi0 = 0.0, d = 0.0, sig;
      (void)bt_curve_eval(&tab, b, m, BT_Q_PHI, 0.0, &phi0, &d);
      sig = phi0 > 0.0 ? 1e-4 * phi0 : 1e-9;
      for (i = 0; i < N_ELEMS(share); i++) {
        sprintf(c, "inv.%u.%d.%lu", b, m, (unsigned long)i);
        put_invert(c, bt_invert(&tab, b, m, share[i] * phi0, sig, &r), &r);
      }
      sprintf(c, "inv.%u.%d.wide", b, m);
      put_invert(c, bt_invert(&tab, b, m, 0.5 * phi0, 0.1 * phi0 + 1e-9, &r), &r);
      sprintf(c, "inv.%u.%d.above", b, m);
      put_invert(c, bt_invert(&tab, b, m, phi0 + 1.5 * sig, sig, &r), &r);
      sprintf(c, "inv.%u.%d.below", b, m);
      put_invert(c, bt_invert(&tab, b, m, -2.0 * sig, sig, &r), &r);
      sprintf(c, "inv.%u.%d.nosol", b, m);
      put_invert(c, bt_invert(&tab, b, m, phi0 + 10.0 * sig, sig, &r), &r);
      sprintf(c, "inv.%u.%d.sigma", b, m);
      put_invert(c, bt_invert(&tab, b, m, 0.5 * phi0, 0.0, &r), &r);
    }
  /* end to end: MPA before/after -> PHI -> break location */
  bt_state_init(&s, tab.boom_count);
  if (bt_eval(&tab, &s, &e0) != BT_OK) return;
  for (b = 0; b < tab.boom_count; b++) {
    double phi = 0.0;
    int rc;
    bt_state_init(&s, tab.boom_count);
    s.boom[b].fraction = 0.4375;
    rc = bt_eval(&tab, &s, &e1);
    if (rc == BT_OK) rc = bt_phi_from_mpa(e0.mpa, e1.mpa, &phi);
    sprintf(c, "e2e.%u", b);
    printf("%s phi %d %.17g\n", c, rc, phi);
    if (rc == BT_OK) put_invert(c, bt_invert(&tab, b, BT_MODE_SEVERED, phi, 1e-7, &r), &r);
  }
}

/* The set of target/table_set.h, and its check; 0 if it cannot be made. */
static int make_set(void) {
  unsigned k;
  uint32_t bad = 0;
  int rc = build_set();
  if (rc == -1) {
    printf("set skipped: table larger than %lu bytes\n", (unsigned long)SET_CAP);
    return 0;
  }
  for (k = 0; k + 1u < SET_N; k++)
    printf("set copy%u loaded %lu fuel %.17g\n", k, (unsigned long)set_tab[k].loaded,
           set_tab[k].fuel_fraction);
  printf("set build rc %d\n", rc);
  if (rc != BT_OK) return 0;
  rc = bt_table_set_check(set, SET_N, &bad);
  printf("set check rc %d bad %lu\n", rc, (unsigned long)bad);
  n_cases++;
  return rc == BT_OK;
}

static void set_check_cases(void) {
  const bt_table *dup[2], *holed[2];
  uint32_t bad = 0;
  int rc;
  dup[0] = &tab, dup[1] = &tab;
  rc = bt_table_set_check(dup, 2, &bad);
  printf("setcheck.duplicate rc %d bad %lu\n", rc, (unsigned long)bad);
  holed[0] = &tab, holed[1] = NULL;
  rc = bt_table_set_check(holed, 2, &bad);
  printf("setcheck.null rc %d bad %lu\n", rc, (unsigned long)bad);
  rc = bt_table_set_check(set, 0, &bad);
  printf("setcheck.empty rc %d bad %lu\n", rc, (unsigned long)bad);
  n_cases += 3;
}

static void fuel_cases(void) {
  const double fuels[] = {0.05, 0.1, 0.2, 0.3, 0.45, 0.7, 0.85, 0.9, 0.01};
  bt_state s;
  bt_eval_result r;
  char c[48];
  size_t i;
  unsigned b;
  int m;
  for (i = 0; i < N_ELEMS(fuels); i++) {
    uint32_t idx[BT_FUEL_MAX_NODES], n = 0, k;
    double w[BT_FUEL_MAX_NODES];
    int rc = bt_fuel_select(set, SET_N, fuels[i], idx, w, &n);
    n_cases++;
    printf("fsel.%lu rc %d", (unsigned long)i, rc);
    if (rc == BT_OK)
      for (k = 0; k < n; k++) printf(" %.17g:%.17g", set[idx[k]]->fuel_fraction, w[k]);
    printf("\n");
    bt_state_init(&s, tab.boom_count);
    sprintf(c, "feval.%lu.intact", (unsigned long)i);
    put_eval(c, bt_eval_fuel(set, SET_N, fuels[i], &s, &r), &r);
    for (b = 0; b < tab.boom_count; b++)
      for (m = 0; m < BT_MODE_COUNT; m++) {
        bt_state_init(&s, tab.boom_count);
        s.ref_boom = (b + 1u) % tab.boom_count;
        s.boom[b].fraction = 0.37 + 0.1 * (double)m;
        s.boom[b].mode = (uint32_t)m;
        sprintf(c, "feval.%lu.%u.%d", (unsigned long)i, b, m);
        put_eval(c, bt_eval_fuel(set, SET_N, fuels[i], &s, &r), &r);
      }
    if (tab.pair_count > 0) {
      const bt_pair_view *pv = &tab.pair[0];
      bt_state_init(&s, tab.boom_count);
      s.boom[pv->boom_i].fraction = 0.3;
      s.boom[pv->boom_i].mode = pv->mode_i;
      s.boom[pv->boom_j].fraction = 0.6;
      s.boom[pv->boom_j].mode = pv->mode_j;
      sprintf(c, "feval.%lu.pair", (unsigned long)i);
      put_eval(c, bt_eval_fuel(set, SET_N, fuels[i], &s, &r), &r);
    }
  }
  bt_state_init(&s, tab.boom_count + 1u);
  put_eval("fevalerr.count", bt_eval_fuel(set, SET_N, 0.2, &s, &r), &r);
  bt_state_init(&s, tab.boom_count);
  put_eval("fevalerr.nan", bt_eval_fuel(set, SET_N, nan(""), &s, &r), &r);
}

static void put_locate(const char *c, int rc, const bt_locate_result *r) {
  uint32_t i, k;
  n_cases++;
  printf("%s rc %d\n", c, rc);
  if (rc != BT_OK && rc != BT_E_NO_FIT) return;
  printf("%s nobreak %.17g chi2 %.17g shift %.17g %.17g\n", c, r->no_break_probability,
         r->chi2_no_break, r->shift[0], r->shift[1]);
  printf("%s tables %lu %lu weight %.17g n %lu\n", c, (unsigned long)r->table_lo,
         (unsigned long)r->table_hi, r->fuel_weight, (unsigned long)r->n_candidates);
  for (i = 0; i < r->n_candidates; i++) {
    const bt_locate_candidate *d = &r->candidate[i];
    printf(
        "%s cand%lu %lu %lu p %.17g logev %.17g x~ %.17g f~ %.17g chi2~ %.17g seg %lu merged %lu",
        c, (unsigned long)i, (unsigned long)d->boom, (unsigned long)d->mode, d->probability,
        d->log_evidence, d->x_m, d->f_b, d->chi2_min, (unsigned long)d->n_segments,
        (unsigned long)d->merged);
    for (k = 0; k < d->n_segments; k++)
      printf(" %.17g %.17g", d->segment_m[k][0], d->segment_m[k][1]);
    printf("\n");
  }
}

static bt_locate_result loc; /* 3000 B: static, not on a small target stack */

static void locate_cases(void) {
  static const double xs[] = {0.0, 0.21, 0.5, 0.77, 1.0};
  bt_locate_options o;
  double before[3], after[3], x[N_ELEMS(xs)], f[N_ELEMS(xs)];
  char c[48];
  unsigned b;
  int m, rc;
  size_t i;
  bt_locate_options_init(&o);
  printf("lopt sigma %.17g fuel_sigma %.17g prior %.17g model %.17g\n", o.mpa_sigma_rad,
         o.fuel_sigma, o.prior_no_break, o.model_sigma_rad);
  printf("phisigma %.17g\n", bt_phi_sigma_from_mpa_sigma(o.mpa_sigma_rad));
  n_cases += 2;
  for (b = 0; b < tab.boom_count; b++)
    for (m = 0; m < BT_MODE_COUNT; m++) {
      const double L = tab.boom[b].length_m;
      break_mpas(b, m, 0.37 * L, before, after);
      /* on the linked table's fuel, known fuel: plain arithmetic only */
      o.fuel_fraction = tab.fuel_fraction;
      o.fuel_sigma = 0.0;
      sprintf(c, "loc.%u.%d", b, m);
      put_locate(c, bt_locate(set, SET_N, before, after, &o, &loc), &loc);
      for (i = 0; i < N_ELEMS(xs); i++) x[i] = xs[i] * L;
      rc = bt_locate_neg2ll(set, SET_N, before, after, &o, b, (uint32_t)m, N_ELEMS(xs), x, f);
      sprintf(c, "nll.%u.%d", b, m);
      put_vec(c, rc == BT_OK ? "ok" : "fail", f, rc == BT_OK ? (int)N_ELEMS(xs) : 0);
      n_cases++;
    }
  /* between tables, with a fuel error: the fuel slope and its term */
  break_mpas(0, BT_MODE_SEVERED, 0.6 * tab.boom[0].length_m, before, after);
  o.fuel_fraction = 0.45;
  o.fuel_sigma = 0.02;
  o.model_sigma_rad = 1e-6;
  put_locate("loc.fuel", bt_locate(set, SET_N, before, after, &o, &loc), &loc);
  for (i = 0; i < N_ELEMS(xs); i++) x[i] = xs[i] * tab.boom[0].length_m;
  rc = bt_locate_neg2ll(set, SET_N, before, after, &o, 0, BT_MODE_SEVERED, N_ELEMS(xs), x, f);
  put_vec("nll.fuel", rc == BT_OK ? "ok" : "fail", f, rc == BT_OK ? (int)N_ELEMS(xs) : 0);
  n_cases++;
  /* no break at all, and the refusals */
  o.fuel_sigma = 0.0;
  o.model_sigma_rad = 0.0;
  o.fuel_fraction = tab.fuel_fraction;
  put_locate("loc.none", bt_locate(set, SET_N, before, before, &o, &loc), &loc);
  o.fuel_fraction = 0.99;
  put_locate("locerr.fuel", bt_locate(set, SET_N, before, after, &o, &loc), &loc);
  o.fuel_fraction = tab.fuel_fraction;
  after[2] = -1.0;
  put_locate("locerr.direction", bt_locate(set, SET_N, before, after, &o, &loc), &loc);
  after[2] = 1.0;
  x[0] = 2.0 * tab.boom[0].length_m;
  rc = bt_locate_neg2ll(set, SET_N, before, after, &o, 0, BT_MODE_SEVERED, 1, x, f);
  printf("nllerr.location rc %d\n", rc);
  n_cases++;
}

static bt_pair_candidate pc[BT_MODE_COUNT * BT_MODE_COUNT]; /* 11 KB each: static */

/* One two-boom candidate: its summary.  `exact`: a known fuel, where the
 * likelihood is plain arithmetic and every step of the search is the same
 * on every target (counts printed); otherwise libm's last bit may move
 * the searches, so only the minimisers and values at them, to 1e-6 (~). */
static void put_pair(const char *c, int rc, const bt_pair_candidate *r, int exact) {
  n_cases++;
  printf("%s rc %d\n", c, rc);
  if (rc != BT_OK) return;
  /* chi2 and -2 ln L at a perfect fit are rounding noise near 0, where a
   * relative comparison means nothing: printed as 1 + the value */
  printf("%s booms %lu %lu modes %lu %lu x~ %.17g y~ %.17g 1+chi2~ %.17g 1+f~ %.17g\n", c,
         (unsigned long)r->boom_i, (unsigned long)r->boom_j, (unsigned long)r->mode_i,
         (unsigned long)r->mode_j, r->x_m[0], r->x_m[1], 1.0 + r->chi2_min, 1.0 + r->neg2ll_min);
  printf("%s ev~ %.17g l0~ %.17g l1~ %.17g p %.17g\n", c, r->log_evidence, r->eigenvalues[0],
         r->eigenvalues[1], r->probability);
  if (!exact) return;
  printf("%s rank %lu ident %lu along %lu curve %lu sol %lu evals %lu\n", c, (unsigned long)r->rank,
         (unsigned long)r->identifiable, (unsigned long)r->curve_along_first,
         (unsigned long)r->n_curve, (unsigned long)r->n_solutions, (unsigned long)r->evaluations);
  if (r->n_curve > 0)
    printf("%s curve0 x~ %.17g y~ %.17g last x~ %.17g y~ %.17g\n", c, r->curve[0].x_m[0],
           r->curve[0].x_m[1], r->curve[r->n_curve - 1u].x_m[0], r->curve[r->n_curve - 1u].x_m[1]);
}

/* bt_locate_pair on booms 0 and 1 (every mode pair) and 0 and the last
 * boom, from a two-boom shift of the linked table (compact sections or a
 * full grid; BT_E_NO_PAIR_GRID where there is neither), on the set at a
 * known fuel and between tables with a fuel error; bt_pair_posterior. */
static void pair_locate_cases(void) {
  const uint32_t last = tab.boom_count - 1u;
  bt_locate_options o;
  double before[3], after[3], t[2] = {0.0, 0.0}, two = 0.0;
  char c[48];
  uint32_t m;
  int rc;
  rc = bt_pair_tilt(&tab, 0, BT_MODE_SEVERED, 0.4 * tab.boom[0].length_m, 1, BT_MODE_SEVERED,
                    0.7 * tab.boom[1].length_m, t);
  printf("lpair.observe rc %d\n", rc);
  n_cases++;
  if (rc != BT_OK) return;
  before[0] = tab.intact_tilt[0], before[1] = tab.intact_tilt[1], before[2] = 1.0;
  after[0] = t[0], after[1] = t[1], after[2] = 1.0;
  bt_locate_options_init(&o);
  o.fuel_fraction = tab.fuel_fraction;
  for (m = 0; m < BT_MODE_COUNT * BT_MODE_COUNT; m++) {
    sprintf(c, "lpair.0.1.%lu", (unsigned long)m);
    rc = bt_locate_pair(set, SET_N, before, after, &o, 0, m / 2u, 1, m % 2u, &pc[m]);
    put_pair(c, rc, &pc[m], 1);
  }
  put_locate("lpair.single", bt_locate(set, SET_N, before, after, &o, &loc), &loc);
  rc = bt_pair_posterior(&loc, o.prior_no_break, 0.05, pc, BT_MODE_COUNT * BT_MODE_COUNT, &two);
  printf("lpair.posterior rc %d two~ %.17g p0~ %.17g\n", rc, two, pc[0].probability);
  n_cases++;
  rc = bt_locate_pair(set, SET_N, before, after, &o, last, 1, 0, 0, &pc[0]);
  put_pair("lpair.last", rc, &pc[0], 1);
  o.fuel_fraction = 0.45;
  o.fuel_sigma = 0.02;
  rc = bt_locate_pair(set, SET_N, before, after, &o, 0, 0, 1, 0, &pc[0]);
  put_pair("lpair.fuel", rc, &pc[0], 0);
  printf("lpairerr.same rc %d\n",
         bt_locate_pair(set, SET_N, before, after, &o, 1, 0, 1, 0, &pc[0]));
  printf("lpairerr.mode rc %d\n",
         bt_locate_pair(set, SET_N, before, after, &o, 0, 2, 1, 0, &pc[0]));
  n_cases += 2;
}

int main(void) {
  int rc = bt_table_load(&tab, BT_TABLE_SYM, (size_t)BT_TABLE_LEN);
  printf("vectors: boomtab %s, table %lu bytes\n", BT_VERSION_STRING, (unsigned long)BT_TABLE_LEN);
  printf("load rc %d\n", rc);
  if (rc != BT_OK) {
    printf("load failed: %s\n", bt_strerror(rc));
    return 1;
  }
  header_cases();
  eigen_cases();
  phi_cases();
  curve_cases();
  eval_cases();
  pair_tilt_cases();
  invert_cases();
  if (make_set()) {
    set_check_cases();
    fuel_cases();
    locate_cases();
    pair_locate_cases();
  }
  printf("end cases %lu\n", n_cases);
  return 0;
}
