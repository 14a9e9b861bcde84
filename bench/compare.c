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
 *     Hermite with the stored, fitted slopes: value and slope) against
 *     gsl_interp_eval of gsl_interp_steffen through the stored knot values
 *     (value only; slopes derived by Steffen's rule);
 *   - the full one-boom state: bt_eval (11 curves, tilt -> MPA, principal
 *     moments and axes) against 11 Steffen evaluations on the same knots
 *     (issue 15's baseline: the GSL side does no MPA and no eigen-solve),
 *     and against the 11 plus the MPA formula (the baseline of 0.2.0's
 *     figures).
 * Timing: every operation runs over the same sequences of X.  "Fresh":
 * NPT points drawn uniformly on [0, L] in random order, each used once a
 * round (what a flight computer sees: one state after another, unrelated;
 * GSL's interval cache rarely hits).  "Replayed": the first NREP of them,
 * passed over again and again to the same number of calls (the benchmark's
 * order before library 0.3.0's last measurement): a branch predictor
 * learns a sequence that short, which a search with data-dependent
 * branches (GSL's) gains from and a branch-free look-up does not, so the
 * figure is printed beside, not used for the goals.  "Sorted": the NPT
 * points in increasing order (the cache nearly always hits).  ROUNDS
 * interleaved rounds, each timing every operation once on each order;
 * printed are medians of ns per call and of the per-round ratios (a change
 * of load on the shared machine hits a whole round).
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
#define ROUNDS 21
#define NPT (1 << 18) /* fresh X a round: beyond what a predictor can learn */
#define NREP 4096     /* the replayed sequence's length */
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
static double median(const double *v, int n) {
  double s[ROUNDS];
  memcpy(s, v, sizeof(double) * (size_t)n);
  qsort(s, (size_t)n, sizeof *s, cmp_d);
  return s[n / 2];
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

/* ---------------------------------------------------------------- timing */

typedef struct timing_ctx {
  const bt_table *t;
  const double *x, (*y)[MAXK], *yphi; /* knots, the 11 curves', PHI's values */
  gsl_interp **gi, *gphi;
  gsl_interp_accel *acc;
  const double *pts; /* X values, in the order timed ... */
  int npt, reps;     /* ... npt of them, passed over reps times */
  double sink;
} timing_ctx;

enum { OP_CURVE, OP_STEFFEN1, OP_EVAL, OP_STEFFEN11, OP_STEFFEN11_MPA, OP_COUNT };
static const char *op_name[OP_COUNT] = {"`bt_curve_eval` PHI (value and slope)",
                                        "GSL steffen PHI (value)",
                                        "`bt_eval` one boom (11 curves, MPA, moments, axes)",
                                        "GSL steffen x 11", "GSL steffen x 11 + MPA formula"};

/* ns per call of operation `op` over c->pts, c->reps passes. */
static double time_op(timing_ctx *c, int op) {
  const bt_boom_view *b = &c->t->boom[0];
  const double L = b->length_m;
  double s = 0, t0 = now_ns();
  int rep, i, q;
  bt_state st;
  bt_eval_result er;
  bt_state_init(&st, c->t->boom_count);
  for (rep = 0; rep < c->reps; rep++)
    for (i = 0; i < c->npt; i++) {
      const double xx = c->pts[i];
      double yy, dy, v[NQ], m[3];
      switch (op) {
        case OP_CURVE:
          bt_curve_eval(c->t, 0, BT_MODE_SEVERED, BT_Q_PHI, xx, &yy, &dy);
          s += yy + dy;
          break;
        case OP_STEFFEN1:
          s += gsl_interp_eval(c->gphi, c->x, c->yphi, xx, c->acc);
          break;
        case OP_EVAL:
          st.boom[0].fraction = xx / L;
          bt_eval(c->t, &st, &er);
          s += er.mpa[0] + er.principal_moments[0];
          break;
        default:
          for (q = 0; q < NQ; q++) v[q] = gsl_interp_eval(c->gi[q], c->x, c->y[q], xx, c->acc);
          s += v[5];
          if (op == OP_STEFFEN11_MPA) {
            mpa_from_tau(b, v[0], v[1], m);
            s += m[0];
          }
      }
    }
  c->sink += s;
  /* bt_eval's fraction = X / L costs a division the others do not make;
   * it is part of what a caller with X in metres pays, so it stays in. */
  return (now_ns() - t0) / ((double)c->reps * c->npt);
}

/* n X uniform on [0, L] by a fixed LCG: the same points on every run, and
 * the first n of a longer draw are a shorter one's. */
static void random_points(double *p, int n, double L) {
  unsigned long long s = 12345;
  int i;
  for (i = 0; i < n; i++) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    p[i] = L * (double)(s >> 11) * (1.0 / 9007199254740992.0);
  }
}

/* The three point orders of the header comment. */
enum { ORD_FRESH, ORD_REPLAY, ORD_SORTED, ORD_COUNT };

/* Every operation once per round on each point order; per-round ns. */
static void rounds(timing_ctx *c, const double *rnd, const double *seq,
                   double ns[ORD_COUNT][OP_COUNT][ROUNDS]) {
  int r, op, o;
  for (r = 0; r < ROUNDS; r++)
    for (op = 0; op < OP_COUNT; op++)
      for (o = 0; o < ORD_COUNT; o++) {
        c->pts = o == ORD_SORTED ? seq : rnd;
        c->npt = o == ORD_REPLAY ? NREP : NPT;
        c->reps = o == ORD_REPLAY ? NPT / NREP : 1;
        ns[o][op][r] = time_op(c, op);
      }
}

/* Median over n <= ROUNDS rounds of a[r] / (scale b[r]). */
static double ratio_median_n(const double *a, const double *b, double scale, int n) {
  double q[ROUNDS];
  int r;
  for (r = 0; r < n; r++) q[r] = a[r] / (scale * b[r]);
  return median(q, n);
}
static double ratio_median(const double *a, const double *b, double scale) {
  return ratio_median_n(a, b, scale, ROUNDS);
}

static void time_all(timing_ctx *c) {
  static double rnd[NPT], seq[NPT], ns[ORD_COUNT][OP_COUNT][ROUNDS];
  const double L = c->t->boom[0].length_m;
  double best;
  int i, op, o;
  random_points(rnd, NPT, L);
  memcpy(seq, rnd, sizeof seq);
  qsort(seq, NPT, sizeof *seq, cmp_d);
  rounds(c, rnd, seq, ns);
  printf(
      "\ntiming: %d X uniform on [0, L] of boom 1, %d interleaved rounds; fresh: each X once a "
      "round; replayed: the first %d, %d passes; sorted: the %d in order; medians\n",
      NPT, ROUNDS, NREP, NPT / NREP, NPT);
  printf(
      "| operation | ns/call, fresh random X | replayed random X | sorted X |\n"
      "|---|---:|---:|---:|\n");
  for (op = 0; op < OP_COUNT; op++) {
    printf("| %s |", op_name[op]);
    for (o = 0; o < ORD_COUNT; o++) printf(" %.1f |", median(ns[o][op], ROUNDS));
    printf("\n");
  }
  printf(
      "\nratios (issue 15 goals on fresh random X; medians of the per-round ratios;\n"
      "replayed and sorted in ()):\n");
  printf("  bt_curve_eval / steffen                  %.2f (%.2f, %.2f)   goal <= 1\n",
         ratio_median(ns[ORD_FRESH][OP_CURVE], ns[ORD_FRESH][OP_STEFFEN1], 1),
         ratio_median(ns[ORD_REPLAY][OP_CURVE], ns[ORD_REPLAY][OP_STEFFEN1], 1),
         ratio_median(ns[ORD_SORTED][OP_CURVE], ns[ORD_SORTED][OP_STEFFEN1], 1));
  printf("  bt_eval / (11 steffen)                   %.2f (%.2f, %.2f)   goal <= 1.5\n",
         ratio_median(ns[ORD_FRESH][OP_EVAL], ns[ORD_FRESH][OP_STEFFEN11], 1),
         ratio_median(ns[ORD_REPLAY][OP_EVAL], ns[ORD_REPLAY][OP_STEFFEN11], 1),
         ratio_median(ns[ORD_SORTED][OP_EVAL], ns[ORD_SORTED][OP_STEFFEN11], 1));
  printf("  bt_eval / (11 steffen + MPA formula)     %.2f (%.2f, %.2f)   (0.2.0's baseline)\n",
         ratio_median(ns[ORD_FRESH][OP_EVAL], ns[ORD_FRESH][OP_STEFFEN11_MPA], 1),
         ratio_median(ns[ORD_REPLAY][OP_EVAL], ns[ORD_REPLAY][OP_STEFFEN11_MPA], 1),
         ratio_median(ns[ORD_SORTED][OP_EVAL], ns[ORD_SORTED][OP_STEFFEN11_MPA], 1));
  for (i = 1, best = ns[ORD_FRESH][OP_EVAL][0]; i < ROUNDS; i++)
    if (ns[ORD_FRESH][OP_EVAL][i] < best) best = ns[ORD_FRESH][OP_EVAL][i];
  printf("  bt_eval ns, fresh random X: median %.1f, best round %.1f   goal <= 100\n",
         median(ns[ORD_FRESH][OP_EVAL], ROUNDS), best);
}

/* `--lengths`: one curve against one steffen on random sequences of
 * SWEEP_MAX / len distinct X, each replayed to SWEEP_MAX calls a round:
 * where a sequence is short enough for the branch predictor to learn,
 * GSL's search gains and the index's branch-free look-up does not (the
 * figures docs/api.md, *Speed*, gives for the choice of fresh X). */
#define SWEEP_MAX (1 << 20)
#define SWEEP_ROUNDS 11 /* <= ROUNDS, the medians' scratch */
static void time_lengths(timing_ctx *c) {
  static double pts[SWEEP_MAX], ns[2][SWEEP_ROUNDS];
  static const int lens[] = {1024, 4096, 16384, 65536, 262144, SWEEP_MAX};
  const double L = c->t->boom[0].length_m;
  int i, r, op;
  random_points(pts, SWEEP_MAX, L);
  printf("\nsequence length sweep: %d calls a round, %d interleaved rounds; medians\n", SWEEP_MAX,
         SWEEP_ROUNDS);
  printf(
      "| distinct X | passes | `bt_curve_eval` ns | `steffen` ns | ratio "
      "|\n|---:|---:|---:|---:|---:|\n");
  c->pts = pts;
  for (i = 0; i < (int)(sizeof lens / sizeof lens[0]); i++) {
    c->npt = lens[i];
    c->reps = SWEEP_MAX / lens[i];
    for (r = 0; r < SWEEP_ROUNDS; r++)
      for (op = 0; op < 2; op++) ns[op][r] = time_op(c, op == 0 ? OP_CURVE : OP_STEFFEN1);
    printf("| %d | %d | %.1f | %.1f | %.2f |\n", lens[i], c->reps, median(ns[0], SWEEP_ROUNDS),
           median(ns[1], SWEEP_ROUNDS), ratio_median_n(ns[0], ns[1], 1, SWEEP_ROUNDS));
  }
}

/* ---------------------------------------------------------------- accuracy */

int main(int argc, char **argv) {
  static bt_table t, r;
  static double x[MAXK], y[NQ][MAXK], yphi[MAXK], pts[4 * MAXK];
  gsl_interp *gi[NQ], *gphi;
  gsl_interp_accel *acc;
  const bt_boom_view *b;
  unsigned n, k, np = 0, i, q;
  double err_lib = 0, err_gsl = 0, err_lib_mpa = 0, err_gsl_mpa = 0, d;
  size_t gsl_bytes, before;
  bt_state st;
  bt_eval_result er;
  timing_ctx c;
  if (argc != 3 && !(argc == 4 && strcmp(argv[3], "--lengths") == 0)) {
    fprintf(stderr, "usage: compare TABLE.btab DENSE_REF.btab [--lengths]\n");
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
    double dy;
    memcpy(&x[k], t.bytes + b->knots_offset + 8u * k, 8); /* f64 LE; bench hosts are LE */
    for (q = 0; q < NQ; q++) bt_curve_eval(&t, 0, BT_MODE_SEVERED, qs[q], x[k], &y[q][k], &dy);
    bt_curve_eval(&t, 0, BT_MODE_SEVERED, BT_Q_PHI, x[k], &yphi[k], &dy);
  }
  for (k = 0; k + 1 < n; k++)
    for (i = 1; i <= 3; i++) pts[np++] = x[k] + (x[k + 1] - x[k]) * 0.25 * i;

  before = mallinfo2().uordblks;
  gphi = gsl_interp_alloc(gsl_interp_steffen, n);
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
  printf("bench-compare: %s (fuel %.2f, boom 1: %u knots, %u between-knot points)\n", argv[1],
         t.fuel_fraction, n, np);
  printf("reference: %s (boom 1: %u knots)\n\n", argv[2], r.boom[0].n_knots);
  printf("| what | max error vs dense reference | bytes |\n|---|---:|---:|\n");
  printf(
      "| `bt_curve_eval` PHI (Hermite, stored slopes) | %.3e deg | %zu (this curve incl. knots) "
      "|\n",
      err_lib * rad2deg, (size_t)n * 16u);
  printf("| GSL steffen PHI (same knot values) | %.3e deg | %zu (gsl alloc %zu + x, y arrays) |\n",
         err_gsl * rad2deg, gsl_bytes + 2u * (size_t)n * sizeof(double), gsl_bytes);
  printf("| `bt_eval` one boom, MPA | %.3e deg | %zu (whole table) |\n", err_lib_mpa * rad2deg,
         t.size);
  printf("| GSL steffen x 11 + MPA formula | %.3e deg | %zu (11 x (alloc + y) + x) |\n",
         err_gsl_mpa * rad2deg, NQ * (gsl_bytes + (size_t)n * 8u) + (size_t)n * 8u);

  c.t = &t;
  c.x = x;
  c.y = (const double(*)[MAXK])y;
  c.yphi = yphi;
  c.gi = gi;
  c.gphi = gphi;
  c.acc = acc;
  c.sink = 0;
  if (argc == 4)
    time_lengths(&c);
  else
    time_all(&c);
  for (q = 0; q < NQ; q++) gsl_interp_free(gi[q]);
  gsl_interp_free(gphi);
  gsl_interp_accel_free(acc);
  return c.sink == 12345.678 ? 3 : 0;
}
