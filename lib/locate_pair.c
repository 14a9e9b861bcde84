/* Two booms at once (boomtab.h, "two booms at once"): the generator's
 * two-boom estimate (gen/locate/two_boom.cpp) on the tables' two-boom tilt
 * instead of the full model.  Per hypothesis: -2 ln L on a grid of the two
 * booms' parts, kept only as its two profiles (for every node of one boom
 * the best node of the other: in the result, no grid is stored), their
 * minima refined by Gauss-Newton, the Fisher information at the best, and
 * the consistent set traced as the profile along the weak axis, which is
 * what decides "identifiable" (local Fisher information alone misses
 * valleys that bend at the hardware boundaries). */
#include <math.h>

#include "bt_internal.h"

/* Build option BT_NO_PAIR_LOCATE (docs/api.md, "Build options"): the
 * two-boom estimate left out, for a flight computer whose flash cannot
 * hold it (about 7.7 KiB of soft-double code on the Cortex-M4 at -Os);
 * every other function is unchanged, and these two are not defined (a
 * call fails to link rather than at run time). */
#ifndef BT_NO_PAIR_LOCATE

#define LP_GOLDEN_STEPS 40
#define LP_GOLDEN_TOL 1e-6 /* m: a golden section ends below this width */
#define LP_GN_STEPS 30
#define LP_JAC_STEP 1e-3  /* m: central differences, as the generator's */
#define LP_DUPLICATE 1e-3 /* m: minima closer than this are one */
#define LP_TWO_PI 6.283185307179586

/* One hypothesis being searched: bt_locate's likelihood model (its tables,
 * weights, shift and noise) for the two booms boom[0] < boom[1]. */
typedef struct lp_search {
  bti_loc_model c;
  uint32_t boom[2], mode[2];
  double len[2];
  bt_pair_candidate *r;
  const bt_table *tab[4];            /* the tables the likelihood reads */
  const bt_compact_view *compact[4]; /* their compact sections (NULL: a full grid) */
} lp_search;

/* The predicted shift from table t at x: the two-boom tilt of
 * bti_pair_tilt, bit for bit, less the intact tilt, from each boom's side
 * kept in r->side while that boom's X stays the same (most evaluations
 * move one boom only). */
static void pair_shift(lp_search *s, const bt_table *t, const double x[2], double d[2]) {
  const bt_compact_view *cv;
  bt_pair_side *side;
  double grid[2] = {0.0, 0.0};
  uint32_t slot = 0, q, a;
  while (slot < 3u && s->tab[slot] != t) slot++;
  cv = s->compact[slot];
  side = s->r->side[slot];
  for (a = 0; a < 2; a++)
    if (side[a].table != t || side[a].x != x[a]) {
      bti_tilt_side(t, s->boom[a], s->mode[a], x[a], cv, side[a].tilt, side[a].terms);
      side[a].table = t;
      side[a].x = x[a];
    }
  if (cv == NULL) (void)bti_pair_grid(t, s->boom, s->mode, x, grid);
  for (q = 0; q < 2; q++) {
    double dq = cv == NULL ? grid[q] : 0.0;
    uint32_t r;
    for (r = 0; cv != NULL && r < cv->rank; r++)
      dq += side[0].terms[q * cv->rank + r] * side[1].terms[q * cv->rank + r];
    /* bti_pair_tilt's two-boom tilt, then less the intact tilt */
    d[q] = side[0].tilt[q] + side[1].tilt[q] - t->intact_tilt[q] + dq;
    d[q] -= t->intact_tilt[q];
  }
}

/* The predicted shift d at the nominal fuel and its fuel slope g: the
 * fuel blend of bt_locate's (lib/locate.c) on the two-boom shift. */
static void predict(lp_search *s, const double x[2], double d[2], double g[2]) {
  double sh[4][2];
  uint32_t k;
  for (k = 0; k < 4; k++)
    if (bti_loc_reads(&s->c, k)) pair_shift(s, s->tab[k], x, sh[k]);
  bti_loc_blend(&s->c, (const double(*)[2])sh, d, g);
}

/* -2 ln L at (xi, xj) in bt_locate's constant (its sample_at). */
static double f_at(lp_search *s, double xi, double xj, double *chi2) {
  const double x[2] = {xi, xj};
  double d[2], g[2];
  s->r->evaluations++;
  predict(s, x, d, g);
  return bti_loc_neg2ll(&s->c, d, g, chi2, NULL);
}

/* Part end p of boom v, the last one the boom's tip. */
static double part_end(const bt_table *t, const bt_boom_view *v, uint32_t p) {
  return p + 1u >= v->n_parts ? v->length_m : bti_rd_f64(t->bytes + v->parts_offset + 8u * p);
}

/* Grid nodes of boom b: BT_PAIR_MAIN_CELLS equal cells on the first part,
 * BT_PAIR_PART_CELLS on each other, and the tip (the generator's nodes()). */
static uint32_t node_count(const bt_table *t, uint32_t b) {
  const uint32_t np = t->boom[b].n_parts > 0u ? t->boom[b].n_parts : 1u;
  return BT_PAIR_MAIN_CELLS + BT_PAIR_PART_CELLS * (np - 1u) + 1u;
}
static double node_at(const bt_table *t, uint32_t boom, uint32_t k) {
  const bt_boom_view *v = &t->boom[boom];
  const uint32_t np = v->n_parts > 0u ? v->n_parts : 1u;
  double lo = 0.0;
  uint32_t p;
  for (p = 0; p < np; p++) {
    const uint32_t cells = p == 0 ? BT_PAIR_MAIN_CELLS : BT_PAIR_PART_CELLS;
    const double hi = part_end(t, v, p);
    if (k < cells) return lo + (hi - lo) * k / cells;
    k -= cells;
    lo = hi;
  }
  return v->length_m;
}

static double node_x(const lp_search *s, uint32_t axis, uint32_t k) {
  return s->r->grid_x[axis][k];
}

/* The grid pass: -2 ln L at every node pair, kept as the two profiles
 * (grid_best, grid_f) of the result. */
static int grid_pass(lp_search *s) {
  bt_pair_candidate *r = s->r;
  uint32_t a, b, ax;
  int finite = 0;
  for (ax = 0; ax < 2; ax++)
    for (a = 0; a < r->n_nodes[ax]; a++) r->grid_f[ax][a] = HUGE_VAL;
  for (a = 0; a < r->n_nodes[0]; a++) {
    const double xi = node_x(s, 0, a);
    for (b = 0; b < r->n_nodes[1]; b++) {
      const double f = f_at(s, xi, node_x(s, 1, b), NULL);
      if (f < r->grid_f[0][a]) {
        r->grid_f[0][a] = f;
        r->grid_best[0][a] = b;
      }
      if (f < r->grid_f[1][b]) {
        r->grid_f[1][b] = f;
        r->grid_best[1][b] = a;
      }
      finite |= f < HUGE_VAL;
    }
  }
  return finite ? BT_OK : BT_E_DEGENERATE;
}

/* Inserts p into the list l[0..*n), sorted by -2 ln L (after its equals),
 * at most BT_PAIR_MAX_STARTS long (the best kept); not if a point listed
 * is within `same` of it on both axes (same = 0: only an equal X pair). */
static void insert_point(bt_pair_point l[], uint32_t *n, const bt_pair_point *p, double same) {
  uint32_t k, at;
  for (k = 0; k < *n; k++) {
    const double d0 = fabs(l[k].x_m[0] - p->x_m[0]), d1 = fabs(l[k].x_m[1] - p->x_m[1]);
    if ((d0 < same || d0 == 0.0) && (d1 < same || d1 == 0.0)) return;
  }
  for (at = *n; at > 0u && l[at - 1u].neg2ll > p->neg2ll; at--) {
  }
  if (at >= BT_PAIR_MAX_STARTS) return;
  for (k = *n < BT_PAIR_MAX_STARTS ? *n : BT_PAIR_MAX_STARTS - 1u; k > at; k--) l[k] = l[k - 1u];
  l[at] = *p;
  if (*n < BT_PAIR_MAX_STARTS) (*n)++;
}

static void add_start(bt_pair_point st[], uint32_t *n, double xi, double xj, double f) {
  bt_pair_point p;
  p.x_m[0] = xi;
  p.x_m[1] = xj;
  p.neg2ll = f;
  p.fisher_w = 0.0;
  insert_point(st, n, &p, 0.0);
}

/* Starts: the local minima of both profiles (each with its best node of
 * the other boom), best first. */
static uint32_t grid_starts(const lp_search *s, bt_pair_point st[]) {
  const bt_pair_candidate *r = s->r;
  uint32_t n = 0, ax, k;
  for (ax = 0; ax < 2; ax++) {
    const double *f = r->grid_f[ax];
    for (k = 0; k < r->n_nodes[ax]; k++) {
      const uint32_t o = r->grid_best[ax][k];
      if (!(f[k] < HUGE_VAL) || (k > 0 && f[k - 1u] < f[k]) ||
          (k + 1u < r->n_nodes[ax] && f[k + 1u] < f[k]))
        continue;
      const double xk = node_x(s, ax, k), xo = node_x(s, 1u - ax, o);
      add_start(st, &n, ax == 0u ? xk : xo, ax == 0u ? xo : xk, f[k]);
    }
  }
  return n;
}

/* -2 ln L at u on axis ua and w on the other. */
static double f_slice(lp_search *s, uint32_t ua, double u, double w) {
  return ua == 0u ? f_at(s, u, w, NULL) : f_at(s, w, u, NULL);
}

/* d(x) and its Jacobian J[a][q] = d d_q / d x_a by central differences
 * (step LP_JAC_STEP, clipped to the boom); g the fuel slope at x. */
static void jacobian(lp_search *s, const double x[2], double d[2], double g[2], double J[2][2]) {
  uint32_t a, q;
  predict(s, x, d, g);
  for (a = 0; a < 2; a++) {
    double xp[2], xm[2], dp[2], dm[2], gg[2];
    xp[0] = xm[0] = x[0];
    xp[1] = xm[1] = x[1];
    xp[a] = fmin(s->len[a], x[a] + LP_JAC_STEP);
    xm[a] = fmax(0.0, x[a] - LP_JAC_STEP);
    predict(s, xp, dp, gg);
    predict(s, xm, dm, gg);
    for (q = 0; q < 2; q++) J[a][q] = (dp[q] - dm[q]) / (xp[a] - xm[a]);
  }
}

/* C^-1 = (I - k g g^T) / s2 with k = vf / (s2 + vf |g|^2) (Sherman-Morrison). */
static void cov_inverse(const lp_search *s, const double g[2], double W[2][2]) {
  const double s2 = s->c.var_noise, vf = s->c.var_fuel;
  const double k = vf / (s2 + vf * (g[0] * g[0] + g[1] * g[1]));
  W[0][0] = (1.0 - k * g[0] * g[0]) / s2;
  W[1][1] = (1.0 - k * g[1] * g[1]) / s2;
  W[0][1] = W[1][0] = -k * g[0] * g[1] / s2;
}

/* u^T W v. */
static double wdot(const double W[2][2], const double u[2], const double v[2]) {
  return u[0] * (W[0][0] * v[0] + W[0][1] * v[1]) + u[1] * (W[1][0] * v[0] + W[1][1] * v[1]);
}

/* The normal matrix J^T W J (J's rows the derivatives along each X). */
static void normal(const double W[2][2], const double J[2][2], double F[2][2]) {
  uint32_t a, b;
  for (a = 0; a < 2; a++)
    for (b = 0; b < 2; b++) F[a][b] = wdot(W, J[a], J[b]);
}

/* Fisher information J^T C^-1 J at x. */
static void fisher_at(lp_search *s, const double x[2], double F[2][2]) {
  double d[2], g[2], J[2][2], W[2][2];
  jacobian(s, x, d, g, J);
  cov_inverse(s, g, W);
  normal((const double(*)[2])W, (const double(*)[2])J, F);
}

/* r = s - d, the observed shift less the predicted one. */
static void residual(const lp_search *s, const double d[2], double r[2]) {
  r[0] = s->c.shift[0] - d[0];
  r[1] = s->c.shift[1] - d[1];
}

/* Gauss-Newton with Levenberg damping on r = s - d(x) at the covariance of
 * the start (the generator's Ceres fit, twice: the second time at the
 * covariance of the first result), inside the box [0, L]^2. */
static void gauss_newton(lp_search *s, double x[2]) {
  int round, it;
  for (round = 0; round < 2; round++) {
    double d[2], g[2], J[2][2], W[2][2], lambda = 1e-3;
    predict(s, x, d, g);
    cov_inverse(s, g, W);
    for (it = 0; it < LP_GN_STEPS; it++) {
      double r[2], A[2][2], v[2], det, xn[2], rn[2], qn, q0;
      uint32_t a;
      jacobian(s, x, d, g, J);
      residual(s, d, r);
      q0 = wdot((const double(*)[2])W, r, r);
      normal((const double(*)[2])W, (const double(*)[2])J, A);
      for (a = 0; a < 2; a++) v[a] = wdot((const double(*)[2])W, J[a], r);
      for (a = 0; a < 2; a++) A[a][a] *= 1.0 + lambda;
      det = A[0][0] * A[1][1] - A[0][1] * A[1][0];
      if (!(det > 0.0) || !bti_finite(det)) break;
      for (a = 0; a < 2; a++) {
        const double step = (A[1u - a][1u - a] * v[a] - A[a][1u - a] * v[1u - a]) / det;
        xn[a] = fmin(s->len[a], fmax(0.0, x[a] + step));
      }
      predict(s, xn, d, g);
      residual(s, d, rn);
      qn = wdot((const double(*)[2])W, rn, rn);
      if (qn < q0) {
        const double moved = fabs(xn[0] - x[0]) + fabs(xn[1] - x[1]);
        x[0] = xn[0];
        x[1] = xn[1];
        lambda *= 0.1;
        if (moved < 1e-10 || q0 - qn < 1e-14 * (1.0 + q0)) break;
      } else {
        lambda *= 10.0;
        if (lambda > 1e12) break;
      }
    }
    if (!(s->c.var_fuel > 0.0)) break; /* a fixed covariance: once is the answer */
  }
}

/* Golden-section minimum of -2 ln L along w at fixed u on [a, b]. */
static double golden_w(lp_search *s, uint32_t ua, double u, double a, double b, double *f_min) {
  bti_golden g;
  uint32_t k;
  int i;
  bti_golden_start(&g, a, b);
  for (k = 0; k < 2; k++) g.f[k] = f_slice(s, ua, u, g.x[k]);
  for (i = 0; i < LP_GOLDEN_STEPS && g.b - g.a > LP_GOLDEN_TOL; i++) {
    k = bti_golden_step(&g);
    g.f[k] = f_slice(s, ua, u, g.x[k]);
  }
  k = g.f[0] < g.f[1] ? 0u : 1u;
  *f_min = g.f[k];
  return g.x[k];
}

/* The eigen-decomposition of the 2x2 Fisher information and what follows
 * from it: rank, condition, sigmas, correlation, weak extent, intervals. */
static void fisher_summary(lp_search *s) {
  bt_pair_candidate *r = s->r;
  const double a = r->fisher[0][0], b = r->fisher[0][1], c = r->fisher[1][1];
  const double m = 0.5 * (a + c), h = hypot(0.5 * (a - c), b);
  const double lmin = m - h, lmax = fmax(m + h, 0.0), det = a * c - b * b;
  /* (b, lmin - a) and (lmin - c, b) both solve (F - lmin) v = 0: the
   * longer, i.e. the one whose other component is the larger */
  const int second = fabs(lmin - c) > fabs(lmin - a);
  const double vx = second ? lmin - c : b, vy = second ? b : lmin - a, n = hypot(vx, vy);
  uint32_t k;
  r->eigenvalues[0] = lmin;
  r->eigenvalues[1] = m + h;
  r->weak_axis[0] = n > 0.0 ? vx / n : (a <= c ? 1.0 : 0.0);
  r->weak_axis[1] = n > 0.0 ? vy / n : (a <= c ? 0.0 : 1.0);
  r->rank = lmax <= 0.0 ? 0u : (lmin > 1e-12 * lmax ? 2u : 1u);
  r->condition = HUGE_VAL;
  r->correlation = 0.0;
  r->weak_extent_m = HUGE_VAL;
  if (r->rank == 2u) {
    r->condition = lmax / lmin;
    r->weak_extent_m = sqrt(BT_PAIR_DCHI2 / lmin);
  }
  for (k = 0; k < 2; k++) {
    r->sigma_m[k] = HUGE_VAL;
    r->interval_m[k][0] = 0.0;
    r->interval_m[k][1] = s->len[k];
    if (r->rank == 2u) {
      const double inv = (k == 0u ? c : a) / det, w = sqrt(BT_PAIR_DCHI2 * inv);
      r->sigma_m[k] = sqrt(inv);
      r->interval_m[k][0] = fmax(0.0, r->x_m[k] - w);
      r->interval_m[k][1] = fmin(s->len[k], r->x_m[k] + w);
    }
  }
  if (r->rank == 2u) r->correlation = (-b / det) / (r->sigma_m[0] * r->sigma_m[1]);
}

static void set_best(lp_search *s, const bt_pair_point *p) {
  bt_pair_candidate *r = s->r;
  uint32_t k;
  for (k = 0; k < 2; k++) {
    r->x_m[k] = p->x_m[k];
    r->f_b[k] = p->x_m[k] / s->len[k];
  }
  r->neg2ll_min = f_at(s, p->x_m[0], p->x_m[1], &r->chi2_min);
  fisher_at(s, r->x_m, r->fisher);
  fisher_summary(s);
}

/* Every start refined (kept as it was if the refinement does not improve
 * on it); the distinct minima into r->solution, best first. */
static void refine_starts(lp_search *s, const bt_pair_point st[], uint32_t n) {
  bt_pair_candidate *r = s->r;
  uint32_t k;
  r->n_solutions = 0;
  for (k = 0; k < n; k++) {
    bt_pair_point p = st[k];
    double chi2;
    gauss_newton(s, p.x_m);
    p.neg2ll = f_at(s, p.x_m[0], p.x_m[1], &chi2);
    if (!(p.neg2ll <= st[k].neg2ll)) p = st[k];
    insert_point(r->solution, &r->n_solutions, &p, LP_DUPLICATE);
  }
}

/* One profile slice at u on axis ua (node: u is that grid node, its best
 * node of the other axis known from the grid pass; else the other axis is
 * scanned): golden section between the best node's neighbours, then the
 * Fisher information across the curve.  neg2ll HUGE_VAL: nothing finite. */
static void slice(lp_search *s, uint32_t ua, uint32_t node, int on_node, double u,
                  bt_pair_point *p) {
  const bt_pair_candidate *r = s->r;
  const uint32_t wa = 1u - ua, nw = r->n_nodes[wa];
  uint32_t kb = 0;
  double fb = HUGE_VAL, fm, w, F[2][2];
  if (on_node) {
    kb = r->grid_best[ua][node];
    fb = r->grid_f[ua][node];
  } else {
    uint32_t k;
    for (k = 0; k < nw; k++) {
      const double wk = node_x(s, wa, k);
      const double fk = f_slice(s, ua, u, wk);
      if (fk < fb) {
        fb = fk;
        kb = k;
      }
    }
  }
  p->neg2ll = HUGE_VAL;
  if (!(fb < HUGE_VAL)) return;
  w = golden_w(s, ua, u, node_x(s, wa, kb > 0u ? kb - 1u : 0u),
               node_x(s, wa, kb + 1u < nw ? kb + 1u : nw - 1u), &fm);
  p->x_m[ua] = u;
  p->x_m[wa] = fm < fb ? w : node_x(s, wa, kb);
  p->neg2ll = fm < fb ? fm : fb;
  fisher_at(s, p->x_m, F);
  p->fisher_w = F[wa][wa];
}

static double lowest(const bt_pair_candidate *r, uint32_t n, double f_min) {
  uint32_t k;
  for (k = 0; k < n; k++)
    if (r->curve[k].neg2ll < f_min) f_min = r->curve[k].neg2ll;
  return f_min;
}

/* Largest extent along either axis of the slices inside the set. */
static double span(const bt_pair_candidate *r, uint32_t n, double f_min) {
  const double level = lowest(r, n, f_min) + BT_PAIR_DCHI2;
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  uint32_t k, a;
  for (k = 0; k < n; k++)
    if (r->curve[k].neg2ll <= level)
      for (a = 0; a < 2; a++) {
        lo[a] = fmin(lo[a], r->curve[k].x_m[a]);
        hi[a] = fmax(hi[a], r->curve[k].x_m[a]);
      }
  return fmax(hi[0] - lo[0], hi[1] - lo[1]);
}

/* The profile along the weak axis: on the grid nodes first (curve[k R]),
 * then, if the set is long or not resolved, between them too; by u
 * ascending, slices without a finite value left out.  Returns the count. */
static uint32_t trace(lp_search *s, double reach) {
  bt_pair_candidate *r = s->r;
  const uint32_t ua = r->curve_along_first ? 0u : 1u, nu = r->n_nodes[ua];
  const uint32_t R = BT_PAIR_CURVE_REFINE, n = (nu - 1u) * R + 1u;
  uint32_t k, j = 0;
  for (k = 0; k < n; k++) r->curve[k].neg2ll = HUGE_VAL;
  for (k = 0; k < nu; k++) slice(s, ua, k, 1, node_x(s, ua, k), &r->curve[k * R]);
  if (span(r, n, r->neg2ll_min) > 2.0 * reach || !(r->rank == 2u && r->weak_extent_m <= reach))
    for (k = 0; k + 1u < nu; k++) {
      const double u0 = node_x(s, ua, k), u1 = node_x(s, ua, k + 1u);
      uint32_t m;
      for (m = 1; m < R; m++) slice(s, ua, 0, 0, u0 + (u1 - u0) * m / R, &r->curve[k * R + m]);
    }
  for (k = 0; k < n; k++)
    if (r->curve[k].neg2ll < HUGE_VAL) r->curve[j++] = r->curve[k];
  return j;
}

/* ln (1/(L_i L_j)) int int L: Laplace over the distinct minima inside the
 * set when identifiable, else the slices' Laplace terms across the curve
 * integrated along it by the trapezoid rule (the generator's). */
static double log_evidence(lp_search *s, uint32_t n) {
  const bt_pair_candidate *r = s->r;
  const uint32_t ua = r->curve_along_first ? 0u : 1u;
  double lmax = -HUGE_VAL, sum = 0.0, term;
  uint32_t k, pass;
  for (pass = 0; pass < 2; pass++) /* the largest term first, then the sum */
    for (k = 0; k < (r->identifiable ? r->n_solutions : n); k++) {
      const bt_pair_point *p = r->identifiable ? &r->solution[k] : &r->curve[k];
      double a, arg, c; /* term = -neg2ll / 2 + a + c ln arg */
      if (r->identifiable) {
        double F[2][2];
        if (p->neg2ll > r->neg2ll_min + BT_PAIR_DCHI2) continue;
        fisher_at(s, p->x_m, F);
        arg = F[0][0] * F[1][1] - F[0][1] * F[1][0]; /* det F */
        a = log(LP_TWO_PI);
        c = -0.5;
      } else {
        const double dl = k > 0u ? p->x_m[ua] - r->curve[k - 1u].x_m[ua] : 0.0;
        const double dr = k + 1u < n ? r->curve[k + 1u].x_m[ua] - p->x_m[ua] : 0.0;
        arg = 0.5 * (dl + dr); /* the width */
        a = p->fisher_w > 0.0 ? 0.5 * log(LP_TWO_PI / p->fisher_w) : log(s->len[1u - ua]);
        c = 1.0;
      }
      if (!(arg > 0.0)) continue;
      term = -0.5 * p->neg2ll + a + c * log(arg);
      if (pass == 0)
        lmax = fmax(lmax, term);
      else if (bti_finite(lmax))
        sum += exp(term - lmax);
    }
  return (sum > 0.0 ? lmax + log(sum) : -HUGE_VAL) - log(s->len[0] * s->len[1]);
}

/* The hypothesis into s: bt_locate's setup, the booms ascending, a pair
 * section for them in every table the likelihood reads, the grid sizes. */
static int pair_setup(const bt_table *const tables[], uint32_t n_tables, const double before[3],
                      const double after[3], const bt_locate_options *opt, const uint32_t b[2],
                      const uint32_t m[2], lp_search *s) {
  uint32_t lo, hi, k, a;
  int rc;
  if ((rc = bti_loc_setup(tables, n_tables, before, after, opt, &s->c, &lo, &hi)) != BT_OK)
    return rc;
  if (b[0] >= tables[0]->boom_count || b[1] >= tables[0]->boom_count || b[0] == b[1])
    return BT_E_BOOM_INDEX;
  if (!bti_mode_ok(m[0]) || !bti_mode_ok(m[1])) return BT_E_MODE;
  /* a known fuel: the slope only ever enters times var_fuel = 0 */
  if (!(s->c.var_fuel > 0.0)) s->c.slope_lo = s->c.slope_hi = s->c.t_lo;
  k = b[0] < b[1] ? 0u : 1u; /* the sections hold boom_i < boom_j */
  s->boom[0] = b[k];
  s->mode[0] = m[k];
  s->boom[1] = b[1u - k];
  s->mode[1] = m[1u - k];
  s->tab[0] = s->c.t_lo;
  s->tab[1] = s->c.t_hi;
  s->tab[2] = s->c.slope_lo;
  s->tab[3] = s->c.slope_hi;
  for (k = 0; k < 4; k++) {
    const double x0[2] = {0.0, 0.0};
    double tl[2];
    const uint32_t c = bti_compact_find(s->tab[k], s->boom[0], s->boom[1], s->mode[0], s->mode[1]);
    if (bti_pair_tilt(s->tab[k], s->boom, s->mode, x0, tl) != BT_OK) return BT_E_NO_PAIR_GRID;
    s->compact[k] = c == BT_NO_INDEX ? NULL : &s->tab[k]->compact[c];
    s->r->side[k][0].table = s->r->side[k][1].table = NULL;
  }
  for (a = 0; a < 2; a++) {
    s->len[a] = s->c.t_lo->boom[s->boom[a]].length_m;
    s->r->n_nodes[a] = node_count(s->c.t_lo, s->boom[a]);
    if (s->r->n_nodes[a] > BT_PAIR_MAX_NODES) return BT_E_UNSUPPORTED;
    for (k = 0; k < s->r->n_nodes[a]; k++) s->r->grid_x[a][k] = node_at(s->c.t_lo, s->boom[a], k);
  }
  return BT_OK;
}

/* A lower point the profile found than the refined minima: the new best,
 * first among the solutions. */
static void profile_best(lp_search *s) {
  bt_pair_candidate *r = s->r;
  uint32_t k, kb = 0;
  for (k = 1; k < r->n_curve; k++)
    if (r->curve[k].neg2ll < r->curve[kb].neg2ll) kb = k;
  if (r->n_curve == 0u || !(r->curve[kb].neg2ll < r->neg2ll_min)) return;
  /* below every solution (the first is at neg2ll_min): it goes first */
  insert_point(r->solution, &r->n_solutions, &r->curve[kb], -1.0);
  set_best(s, &r->solution[0]);
}

/* Keeps the curve slices and solutions inside the set, in order. */
static void keep_inside(bt_pair_candidate *r) {
  const double level = r->neg2ll_min + BT_PAIR_DCHI2;
  bt_pair_point *const list[2] = {r->curve, r->solution};
  uint32_t *const count[2] = {&r->n_curve, &r->n_solutions};
  uint32_t i, k, j;
  for (i = 0; i < 2; i++) {
    for (k = 0, j = 0; k < *count[i]; k++)
      if (list[i][k].neg2ll <= level) list[i][j++] = list[i][k];
    *count[i] = j;
  }
}

int bt_locate_pair(const bt_table *const tables[], uint32_t n_tables, const double before[3],
                   const double after[3], const bt_locate_options *opt, uint32_t boom_a,
                   uint32_t mode_a, uint32_t boom_b, uint32_t mode_b, bt_pair_candidate *out) {
  const uint32_t b[2] = {boom_a, boom_b}, m[2] = {mode_a, mode_b};
  bt_pair_point *st = out ? out->curve : NULL; /* the starts, until the curve is traced */
  lp_search s;
  uint32_t n;
  double reach;
  int rc;
  if (!out) return BT_E_NULL;
  s.r = out;
  out->evaluations = 0;
  out->probability = 0.0;
  if ((rc = pair_setup(tables, n_tables, before, after, opt, b, m, &s)) != BT_OK) return rc;
  out->boom_i = s.boom[0];
  out->boom_j = s.boom[1];
  out->mode_i = s.mode[0];
  out->mode_j = s.mode[1];
  if ((rc = grid_pass(&s)) != BT_OK) return rc;
  n = grid_starts(&s, st);
  refine_starts(&s, st, n);
  set_best(&s, &out->solution[0]);
  reach = BT_PAIR_IDENT_EXTENT * fmin(s.len[0], s.len[1]);
  out->curve_along_first = fabs(out->weak_axis[0]) >= fabs(out->weak_axis[1]);
  out->n_curve = trace(&s, reach);
  profile_best(&s);
  out->identifiable = out->rank == 2u && out->weak_extent_m <= reach &&
                      span(out, out->n_curve, out->neg2ll_min) <= 2.0 * reach;
  out->log_evidence = log_evidence(&s, out->n_curve);
  keep_inside(out);
  if (!bti_finite(out->neg2ll_min) || isnan(out->log_evidence)) return BT_E_DEGENERATE;
  return BT_OK;
}

int bt_pair_posterior(const bt_locate_result *single, double prior_no_break, double prior_two_boom,
                      bt_pair_candidate *pairs, uint32_t n, double *two_boom) {
  double lmax = -HUGE_VAL, sum = 0.0, z, l1max, l1sum, l1, l2;
  uint32_t k;
  if (!single || !pairs) return BT_E_NULL;
  if (n == 0u || !(prior_no_break > 0.0 && prior_no_break < 1.0) ||
      !(prior_two_boom > 0.0 && prior_two_boom < 1.0))
    return BT_E_PRIOR;
  for (k = 0; k < n; k++) lmax = fmax(lmax, pairs[k].log_evidence);
  if (!bti_finite(lmax)) return BT_E_DEGENERATE;
  for (k = 0; k < n; k++) sum += exp(pairs[k].log_evidence - lmax);
  z = lmax + log(sum);
  for (k = 0; k < n; k++) pairs[k].probability = exp(pairs[k].log_evidence - z);
  if (!two_boom) return BT_OK;
  /* bt_locate's mixture: no break, and each candidate with its share */
  l1max = bti_loc_mixture(single, log((1.0 - prior_no_break) / (double)single->n_candidates),
                          log(prior_no_break) - 0.5 * single->chi2_no_break, &l1sum);
  l1 = log(1.0 - prior_two_boom) + l1max + log(l1sum);
  l2 = log(prior_two_boom) + z - log((double)n);
  *two_boom = 1.0 / (1.0 + exp(l1 - l2));
  return isnan(*two_boom) ? BT_E_DEGENERATE : BT_OK;
}
#else
typedef int bti_no_pair_locate_; /* ISO C: a translation unit declares something */
#endif
