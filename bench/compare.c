/* bench-compare: the library's table evaluation against GSL's monotone
 * Steffen interpolation on the same knot values, for one real table.
 *
 *   compare TABLE.btab DENSE_REF.btab
 *
 * DENSE_REF is the same spacecraft and fuel generated with many more knots
 * (`boomtab gen --knots-main-wire 40`); its curves stand in for the full
 * model between the knots of TABLE (its own fit error is far below the
 * errors compared here).  Accuracy is measured at points between the knots
 * (1/4, 1/2, 3/4 of every segment).  What is compared:
 *   - one monotone curve, PHI of boom 1 (severed): bt_curve_eval (cubic
 *     Hermite with the stored, fitted slopes) against gsl_interp_steffen
 *     through the stored knot values (slopes derived by Steffen's rule);
 *   - the full one-boom state: bt_eval (11 curves, tilt -> MPA, eigen-solve)
 *     against 11 Steffen interpolants + the same MPA formula (no eigen-solve:
 *     the GSL side does less work, which favours it in ns/op).
 * Timing: each measurement loops over the points many times; 7 runs, the
 * median, ns per call; ratios are to bt_curve_eval in the same run.
 * Memory: bytes the table holds vs bytes GSL allocates (mallinfo2 around
 * gsl_interp_alloc/init) plus the knot/value arrays it needs. */
#define _GNU_SOURCE
#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "boomtab.h"

#define MAXK BT_MAX_KNOTS
#define NQ 11 /* tau1, tau2, cm x3, J x6 */
#define RUNS 7
static const double rad2deg = 57.295779513082320876798154814105;

static unsigned char buf_t[1 << 22], buf_r[1 << 22];

static int load(const char *path, unsigned char *buf, size_t cap, bt_table *t) {
  FILE *f = fopen(path, "rb");
  size_t n;
  int rc;
  if (!f) {
    perror(path);
    return -1;
  }
  n = fread(buf, 1, cap, f);
  fclose(f);
  if ((rc = bt_table_load(t, buf, n)) != BT_OK) {
    fprintf(stderr, "%s: %s\n", path, bt_strerror(rc));
    return -1;
  }
  return 0;
}

static double now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}
static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp_d);
  return v[n / 2];
}

static const int qs[NQ] = {BT_Q_TAU1, BT_Q_TAU2, BT_Q_CMX, BT_Q_CMY, BT_Q_CMZ, BT_Q_JXX,
                           BT_Q_JYY,  BT_Q_JZZ,  BT_Q_JXY, BT_Q_JXZ, BT_Q_JYZ};

static void mpa_from_tau(const bt_boom_view *b, double t1, double t2, double m[3]) {
  double tx = t1 * b->u[0] + t2 * b->v[0], ty = t1 * b->u[1] + t2 * b->v[1];
  double n = sqrt(tx * tx + ty * ty + 1.0);
  m[0] = tx / n;
  m[1] = ty / n;
  m[2] = 1.0 / n;
}

static double angle(const double a[3], const double b[3]) {
  double p = 0;
  bt_phi_from_mpa(a, b, &p);
  return p;
}

int main(int argc, char **argv) {
  static bt_table t, r;
  static double x[MAXK], y[NQ][MAXK], pts[4 * MAXK];
  gsl_interp *gi[NQ];
  gsl_interp_accel *acc;
  const bt_boom_view *b;
  unsigned n, k, np = 0, i, q;
  double err_lib = 0, err_gsl = 0, err_lib_mpa = 0, err_gsl_mpa = 0, d;
  double t_curve[RUNS], t_gsl1[RUNS], t_eval[RUNS], t_gsl11[RUNS];
  volatile double sink = 0;
  size_t gsl_bytes, before;
  int run, reps;
  bt_state st;
  bt_eval_result er;
  if (argc != 3) {
    fprintf(stderr, "usage: compare TABLE.btab DENSE_REF.btab\n");
    return 2;
  }
  if (load(argv[1], buf_t, sizeof buf_t, &t) || load(argv[2], buf_r, sizeof buf_r, &r)) return 1;
  if (t.spacecraft_hash != r.spacecraft_hash || t.fuel_fraction != r.fuel_fraction) {
    fprintf(stderr, "reference is not the same spacecraft and fuel\n");
    return 1;
  }
  gsl_set_error_handler_off();
  b = &t.boom[0];
  n = b->n_knots;
  for (k = 0; k < n; k++) {
    memcpy(&x[k], t.bytes + b->knots_offset + 8u * k, 8); /* f64 LE; bench hosts are LE */
    for (q = 0; q < NQ; q++) {
      double dy;
      bt_curve_eval(&t, 0, BT_MODE_SEVERED, qs[q], x[k], &y[q][k], &dy);
    }
  }
  /* PHI as the monotone curve: replace slot 0's values by PHI for the
   * single-curve comparison, kept separately. */
  static double yphi[MAXK];
  for (k = 0; k < n; k++) {
    double dy;
    bt_curve_eval(&t, 0, BT_MODE_SEVERED, BT_Q_PHI, x[k], &yphi[k], &dy);
  }
  for (k = 0; k + 1 < n; k++)
    for (i = 1; i <= 3; i++) pts[np++] = x[k] + (x[k + 1] - x[k]) * 0.25 * i;

  before = mallinfo2().uordblks;
  gsl_interp *gphi = gsl_interp_alloc(gsl_interp_steffen, n);
  gsl_interp_init(gphi, x, yphi, n);
  gsl_bytes = mallinfo2().uordblks - before;
  acc = gsl_interp_accel_alloc();
  for (q = 0; q < NQ; q++) {
    gi[q] = gsl_interp_alloc(gsl_interp_steffen, n);
    gsl_interp_init(gi[q], x, y[q], n);
  }

  /* Accuracy against the dense reference. */
  bt_state_init(&st, t.boom_count);
  for (i = 0; i < np; i++) {
    double yl, yr, dy, yg, ml[3], mr[3], mg[3], t1, t2;
    bt_curve_eval(&t, 0, BT_MODE_SEVERED, BT_Q_PHI, pts[i], &yl, &dy);
    bt_curve_eval(&r, 0, BT_MODE_SEVERED, BT_Q_PHI, pts[i], &yr, &dy);
    yg = gsl_interp_eval(gphi, x, yphi, pts[i], acc);
    if ((d = fabs(yl - yr)) > err_lib) err_lib = d;
    if ((d = fabs(yg - yr)) > err_gsl) err_gsl = d;
    st.boom[0].fraction = pts[i] / b->length_m;
    bt_eval(&t, &st, &er);
    memcpy(ml, er.mpa, sizeof ml);
    bt_eval(&r, &st, &er);
    memcpy(mr, er.mpa, sizeof mr);
    t1 = gsl_interp_eval(gi[0], x, y[0], pts[i], acc);
    t2 = gsl_interp_eval(gi[1], x, y[1], pts[i], acc);
    mpa_from_tau(b, t1, t2, mg);
    if ((d = angle(ml, mr)) > err_lib_mpa) err_lib_mpa = d;
    if ((d = angle(mg, mr)) > err_gsl_mpa) err_gsl_mpa = d;
  }

  reps = (int)(2000000u / np) + 1;
  for (run = 0; run < RUNS; run++) {
    double t0, yy, dy, s = 0;
    int rep;
    t0 = now_ns();
    for (rep = 0; rep < reps; rep++)
      for (i = 0; i < np; i++) {
        bt_curve_eval(&t, 0, BT_MODE_SEVERED, BT_Q_PHI, pts[i], &yy, &dy);
        s += yy;
      }
    t_curve[run] = (now_ns() - t0) / ((double)reps * np);
    t0 = now_ns();
    for (rep = 0; rep < reps; rep++)
      for (i = 0; i < np; i++) s += gsl_interp_eval(gphi, x, yphi, pts[i], acc);
    t_gsl1[run] = (now_ns() - t0) / ((double)reps * np);
    t0 = now_ns();
    for (rep = 0; rep < reps / 8 + 1; rep++)
      for (i = 0; i < np; i++) {
        st.boom[0].fraction = pts[i] / b->length_m;
        bt_eval(&t, &st, &er);
        s += er.mpa[0];
      }
    t_eval[run] = (now_ns() - t0) / ((double)(reps / 8 + 1) * np);
    t0 = now_ns();
    for (rep = 0; rep < reps / 8 + 1; rep++)
      for (i = 0; i < np; i++) {
        double v[NQ], m[3];
        for (q = 0; q < NQ; q++) v[q] = gsl_interp_eval(gi[q], x, y[q], pts[i], acc);
        mpa_from_tau(b, v[0], v[1], m);
        s += m[0] + v[5];
      }
    t_gsl11[run] = (now_ns() - t0) / ((double)(reps / 8 + 1) * np);
    sink += s;
  }
  {
    double r1[RUNS], r11[RUNS], q1, q11;
    for (run = 0; run < RUNS; run++) { /* ratios per run: load changes hit both sides */
      r1[run] = t_curve[run] / t_gsl1[run];
      r11[run] = t_eval[run] / t_gsl11[run];
    }
    q1 = median(r1, RUNS);
    q11 = median(r11, RUNS);
    double c = median(t_curve, RUNS), g1 = median(t_gsl1, RUNS), e = median(t_eval, RUNS),
           g11 = median(t_gsl11, RUNS);
    size_t curve_bytes = (size_t)n * 8u + (size_t)n * 8u; /* knots f64 + (y, dy) f32 */
    size_t gsl_curve = gsl_bytes + 2u * (size_t)n * sizeof(double);
    printf("bench-compare: %s (fuel %.2f, boom 1: %u knots, %u between-knot points)\n", argv[1],
           t.fuel_fraction, n, np);
    printf("reference: %s (boom 1: %u knots)\n\n", argv[2], r.boom[0].n_knots);
    printf(
        "| what | max error vs dense reference | ns/op (median of %d) | ratio to bt_curve_eval | "
        "bytes |\n",
        RUNS);
    printf("|---|---:|---:|---:|---:|\n");
    printf(
        "| `bt_curve_eval` PHI (Hermite, stored slopes) | %.3e deg | %.1f | 1.00 | %zu (this curve "
        "incl. knots) |\n",
        err_lib * rad2deg, c, curve_bytes);
    printf(
        "| GSL steffen PHI (same knot values) | %.3e deg | %.1f | %.2f | %zu (gsl alloc %zu + x, y "
        "arrays) |\n",
        err_gsl * rad2deg, g1, g1 / c, gsl_curve, gsl_bytes);
    printf(
        "| `bt_eval` one boom (11 curves + closed-form eigen-solve), MPA | %.3e deg | %.1f | %.2f "
        "| %zu (whole "
        "table) |\n",
        err_lib_mpa * rad2deg, e, e / c, t.size);
    printf(
        "| GSL steffen x 11 + MPA formula (no eigen) | %.3e deg | %.1f | %.2f | %zu (11 x (alloc + "
        "y) + x) |\n",
        err_gsl_mpa * rad2deg, g11, g11 / c, NQ * (gsl_bytes + (size_t)n * 8u) + (size_t)n * 8u);
    printf(
        "\nratios (issue 15 goals; medians of the per-run ratios): bt_curve_eval / steffen %.2f "
        "(goal <= 1), bt_eval / (steffen x 11 + MPA) %.2f (goal <= 1.5)\n",
        q1, q11);
    printf(
        "library ns/op for side-by-side with `boomtab bench` (full-model solve): bt_curve_eval "
        "%.1f, bt_eval %.1f\n",
        c, e);
  }
  for (q = 0; q < NQ; q++) gsl_interp_free(gi[q]);
  gsl_interp_free(gphi);
  gsl_interp_accel_free(acc);
  return sink == 12345.678 ? 3 : 0;
}
