/* Break location from the 2-D MPA shift: boom/mode probabilities, ML
 * location and the likelihood-ratio interval (boomtab.h, "break location";
 * the method in docs/api.md).  Nothing is stored per grid point: each pass
 * recomputes the likelihood, so memory is a few scalars per hypothesis
 * whatever the table size. */
#include <math.h>

#include "bt_internal.h"

#define LOC_GOLDEN_STEPS 60
#define LOC_BISECT_STEPS 40
#define LOC_PASSES 2 /* the integration pass runs once more if it found a lower minimum */
/* Cells whose chord bound is this far above the minimum carry < e^-20 of
 * the mass: they are skipped. */
#define LOC_ACTIVE 40.0

typedef bti_loc_model loc_model;

/* The likelihood at one X, with what the chord bounds need. */
typedef struct loc_sample {
  double x;
  double f;      /* -2 ln L(X) */
  double d[2];   /* predicted shift */
  double slope2; /* |dd/dfuel|^2 */
} loc_sample;

/* Boom k's predicted shift at X from one table: its single-break tilt
 * (bti_tilt_side, bt_curve_eval's values bit for bit) less the intact one;
 * boom, mode and X were checked by the callers. */
static void shift_of(const bt_table *t, uint32_t k, uint32_t mode, double x, double d[2]) {
  bti_tilt_side(t, k, mode, x, NULL, d, NULL);
  d[0] -= t->intact_tilt[0];
  d[1] -= t->intact_tilt[1];
}

void bti_loc_blend(const bti_loc_model *c, const double sh[4][2], double d[2], double g[2]) {
  uint32_t q;
  for (q = 0; q < 2; q++) {
    d[q] = c->t_hi == c->t_lo ? sh[0][q] : c->w_lo * sh[0][q] + c->w_hi * sh[1][q];
    g[q] = 0.0;
    if (c->slope_lo == c->slope_hi) continue;
    if (c->slope_lo == c->t_lo && c->slope_hi == c->t_hi) /* between two tables */
      g[q] = (sh[1][q] - sh[0][q]) * c->inv_dfuel;
    else /* on a table: its neighbours */
      g[q] = (sh[3][q] - sh[2][q]) * c->inv_dfuel;
  }
}

/* C = s2 I + vf g g^T, so C^-1 by Sherman-Morrison and det C = s2^2 (1 +
 * vf |g|^2 / s2). */
double bti_loc_neg2ll(const bti_loc_model *c, const double d[2], const double g[2], double *chi2,
                      double *slope2) {
  const double r0 = c->shift[0] - d[0], r1 = c->shift[1] - d[1];
  const double g2 = g[0] * g[0] + g[1] * g[1], gr = g[0] * r0 + g[1] * r1;
  const double den = c->var_noise + c->var_fuel * g2;
  const double q = (r0 * r0 + r1 * r1 - c->var_fuel * gr * gr / den) / c->var_noise;
  const double f = q + log(den / c->var_noise);
  if (chi2) *chi2 = q;
  if (slope2) *slope2 = g2;
  /* Values so large that their squares overflow (only adversarial tables
   * hold them) give inf - inf: such an X counts as impossible, and
   * bt_locate reports the hypothesis as degenerate if it is all there is. */
  return isnan(f) ? HUGE_VAL : f;
}

/* Predicted shift at the nominal fuel (d) and its fuel slope (g). */
static void predict(const loc_model *c, double x, double d[2], double g[2]) {
  double sh[4][2];
  uint32_t k;
  for (k = 0; k < 4; k++)
    if (bti_loc_reads(c, k)) shift_of(bti_loc_table(c, k), c->boom, c->mode, x, sh[k]);
  bti_loc_blend(c, (const double(*)[2])sh, d, g);
}

/* -2 ln L up to the constant shared by every hypothesis (2 ln(2 pi s2));
 * *chi2 (if not NULL) gets the quadratic form alone. */
static void sample_at(const loc_model *c, double x, loc_sample *s, double *chi2) {
  double g[2];
  predict(c, x, s->d, g);
  s->x = x;
  s->f = bti_loc_neg2ll(c, s->d, g, chi2, &s->slope2);
}

static double f_at(const loc_model *c, double x) {
  loc_sample s;
  sample_at(c, x, &s, NULL);
  return s.f;
}

/* A lower bound (for straight chords) of the quadratic form on the chord
 * from the shift at one end of a cell to the other: distance to the chord
 * under the widest variance the cell can have. */
static double chord_bound(const loc_model *c, const double d0[2], const double d1[2],
                          double var_max) {
  const double e0 = d1[0] - d0[0], e1 = d1[1] - d0[1];
  const double w0 = c->shift[0] - d0[0], w1 = c->shift[1] - d0[1];
  double ee = e0 * e0 + e1 * e1, t = 0.0, r0, r1;
  if (ee > 0.0) {
    t = (w0 * e0 + w1 * e1) / ee;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
  }
  r0 = w0 - t * e0;
  r1 = w1 - t * e1;
  return (r0 * r0 + r1 * r1) / var_max;
}

/* Lower bound of -2 ln L in the cell [a, b]: the chord bound under the
 * widest variance (room x4 for the fuel slope to grow inside the cell)
 * plus the smallest ln det term (slope down to half its smaller end
 * value); without the latter the ln det term alone would put every cell
 * below the minimum. */
static double cell_bound(const loc_model *c, const loc_sample *a, const loc_sample *b) {
  const double s_max = a->slope2 > b->slope2 ? a->slope2 : b->slope2;
  const double s_min = 0.25 * (a->slope2 < b->slope2 ? a->slope2 : b->slope2);
  const double var_max = c->var_noise + c->var_fuel * 4.0 * s_max;
  return chord_bound(c, a->d, b->d, var_max) + log1p(c->var_fuel * s_min / c->var_noise);
}

void bti_golden_start(bti_golden *g, double a, double b) {
  g->a = a;
  g->b = b;
  g->x[0] = b - BTI_GOLDEN_R * (b - a);
  g->x[1] = a + BTI_GOLDEN_R * (b - a);
}

uint32_t bti_golden_step(bti_golden *g) {
  if (g->f[0] < g->f[1]) { /* the minimum lies in [a, x1]: x0 becomes x1 */
    g->b = g->x[1];
    g->x[1] = g->x[0];
    g->f[1] = g->f[0];
    g->x[0] = g->b - BTI_GOLDEN_R * (g->b - g->a);
    return 0;
  }
  g->a = g->x[0];
  g->x[0] = g->x[1];
  g->f[0] = g->f[1];
  g->x[1] = g->a + BTI_GOLDEN_R * (g->b - g->a);
  return 1;
}

/* Golden-section minimum of f on [a, b], ends (values fa, fb) included. */
static double golden(const loc_model *c, double a, double fa, double b, double fb, double *f_min) {
  double x_best, f_best;
  bti_golden g;
  uint32_t k;
  int i;
  bti_golden_start(&g, a, b);
  for (k = 0; k < 2; k++) g.f[k] = f_at(c, g.x[k]);
  /* The tolerance ends the loop on cells narrower than about 3 m (all the
   * tables tested); the 60 steps (0.618^60 = 3e-13 of the cell) end it on
   * wider cells near X = 0. */
  for (i = 0; i < LOC_GOLDEN_STEPS && g.b - g.a > 1e-12 * (1.0 + fabs(g.a)); i++) {
    k = bti_golden_step(&g);
    g.f[k] = f_at(c, g.x[k]);
  }
  k = g.f[0] < g.f[1] ? 0u : 1u;
  x_best = g.x[k];
  f_best = g.f[k];
  /* the ends where they were evaluated (the bracket has moved since) */
  if (fa < f_best) {
    x_best = a;
    f_best = fa;
  }
  if (fb < f_best) {
    x_best = b;
    f_best = fb;
  }
  *f_min = f_best;
  return x_best;
}

/* X where f crosses `level` between x0 (value f0) and x1, by bisection. */
static double crossing(const loc_model *c, double x0, double f0, double x1, double level) {
  const int below0 = f0 <= level;
  int i;
  for (i = 0; i < LOC_BISECT_STEPS; i++) {
    const double xm = 0.5 * (x0 + x1);
    if ((f_at(c, xm) <= level) == below0)
      x0 = xm;
    else
      x1 = xm;
  }
  return 0.5 * (x0 + x1);
}

/* Scan cells: every knot interval of the hypothesis' boom cut into
 * BT_LOCATE_SUB cells, numbered 1 .. n_cells from X = 0; cell_end(c, j) is
 * the right end of cell j, the knot itself for the last cell of an
 * interval, so the cells tile [0, L] exactly. */
static uint32_t n_cells(const loc_model *c) {
  return (c->t_lo->boom[c->boom].n_knots - 1u) * BT_LOCATE_SUB;
}
static double cell_end(const loc_model *c, uint32_t cell) {
  const bt_boom_view *b = &c->t_lo->boom[c->boom];
  const uint32_t interval = (cell - 1u) / BT_LOCATE_SUB;
  const uint32_t sub = cell - interval * BT_LOCATE_SUB;
  const double x0 = bti_knot(c->t_lo, b, interval), x1 = bti_knot(c->t_lo, b, interval + 1u);
  return sub == BT_LOCATE_SUB ? x1 : x0 + (x1 - x0) / BT_LOCATE_SUB * sub;
}

/* The ML search: the best sample over every cell end, then golden-section
 * refinement of every cell whose bound says it could hold a lower value
 * than the best found so far.  Samples are recomputed, not stored. */
static void find_minimum(const loc_model *c, double *x_best, double *f_best) {
  const uint32_t n = n_cells(c);
  loc_sample prev, cur;
  uint32_t j;
  sample_at(c, 0.0, &prev, NULL);
  *x_best = 0.0;
  *f_best = prev.f;
  for (j = 1; j <= n; j++) {
    sample_at(c, cell_end(c, j), &cur, NULL);
    if (cur.f < *f_best) {
      *f_best = cur.f;
      *x_best = cur.x;
    }
  }
  for (j = 1; j <= n; j++) {
    sample_at(c, cell_end(c, j), &cur, NULL);
    if (cell_bound(c, &prev, &cur) < *f_best) {
      double f_min;
      const double x_min = golden(c, prev.x, prev.f, cur.x, cur.f, &f_min);
      if (f_min < *f_best) {
        *f_best = f_min;
        *x_best = x_min;
      }
    }
    prev = cur;
  }
}

/* One integration pass: the evidence mass (trapezoid on steps set by the
 * local likelihood width, weights exp(-(f - f_ref)/2) capped at 1) and the
 * likelihood-ratio set {f <= f_ref + BT_LOCATE_DCHI2}. */
typedef struct loc_pass {
  double f_ref, level;  /* the minimum the weights refer to, and the set's level */
  double mass;          /* int exp(-(f - f_ref)/2) dX so far */
  double f_low, x_low;  /* the lowest value met (below f_ref: a missed dip) */
  int inside;           /* the last point was inside the set */
  double segment_start; /* where the open segment began */
} loc_pass;

/* Appends [lo, hi]; when there is no room, the last segment grows to hold
 * it (a segment found later lies further out; the ML point added at the end
 * may lie anywhere, so both ends are widened as needed). */
static void add_segment(bt_locate_candidate *cd, double lo, double hi) {
  double *last = cd->segment_m[BT_LOCATE_MAX_SEGMENTS - 1u];
  if (cd->n_segments < BT_LOCATE_MAX_SEGMENTS) {
    cd->segment_m[cd->n_segments][0] = lo;
    cd->segment_m[cd->n_segments][1] = hi;
    cd->n_segments++;
    return;
  }
  if (lo < last[0]) last[0] = lo;
  if (hi > last[1]) last[1] = hi;
  cd->merged = 1u;
}

/* One trapezoid step from (xa, fa) to (xb, fb). */
static void pass_step(const loc_model *c, loc_pass *p, bt_locate_candidate *cd, double xa,
                      double fa, double xb, double fb) {
  p->mass += 0.5 * (xb - xa) *
             (exp(-0.5 * fmax(fa - p->f_ref, 0.0)) + exp(-0.5 * fmax(fb - p->f_ref, 0.0)));
  if (fb < p->f_low) {
    p->f_low = fb;
    p->x_low = xb;
  }
  /* into the set, or out of it: the crossing, in the code once */
  if (p->inside ? fb > p->level : fb <= p->level) {
    const double x = crossing(c, xa, fa, xb, p->level);
    if (p->inside) add_segment(cd, p->segment_start, x);
    p->segment_start = x;
    p->inside = !p->inside;
  }
}

/* The steps of one active cell [a, b]: a quarter of the width over which
 * the predicted shift moves by one noise sigma, from the chord slope. */
static void pass_cell(const loc_model *c, loc_pass *p, bt_locate_candidate *cd, const loc_sample *a,
                      const loc_sample *b) {
  const double e0 = b->d[0] - a->d[0], e1 = b->d[1] - a->d[1];
  const double moved = sqrt((e0 * e0 + e1 * e1) / c->var_noise);
  double steps = ceil(4.0 * moved) + 2.0, xa = a->x, fa = a->f;
  uint32_t m, n_steps;
  if (!(steps <= BT_LOCATE_MAX_STEPS)) steps = BT_LOCATE_MAX_STEPS;
  n_steps = (uint32_t)steps;
  for (m = 1; m <= n_steps; m++) {
    const double xb = m == n_steps ? b->x : a->x + (b->x - a->x) * m / n_steps;
    const double fb = m == n_steps ? b->f : f_at(c, xb);
    pass_step(c, p, cd, xa, fa, xb, fb);
    xa = xb;
    fa = fb;
  }
}

/* A whole pass over [0, L] against the minimum f_ref at x_ref.  Cells far
 * above the minimum are skipped; none of them can close an open segment:
 * `inside` always says whether the cell's left end lies in the set, and an
 * inactive cell's left end lies above f_ref + LOC_ACTIVE, above the level. */
static void integrate(const loc_model *c, double f_ref, double x_ref, loc_pass *p,
                      bt_locate_candidate *cd) {
  const uint32_t n = n_cells(c);
  const double active = f_ref + LOC_ACTIVE;
  loc_sample prev, cur;
  uint32_t j;
  p->f_ref = p->f_low = f_ref;
  p->x_low = x_ref;
  p->level = f_ref + BT_LOCATE_DCHI2;
  p->mass = 0.0;
  p->inside = 0;
  p->segment_start = 0.0;
  cd->n_segments = 0;
  cd->merged = 0;
  sample_at(c, 0.0, &prev, NULL);
  if (prev.f <= p->level) p->inside = 1;
  for (j = 1; j <= n; j++) {
    sample_at(c, cell_end(c, j), &cur, NULL);
    if (cell_bound(c, &prev, &cur) <= active || prev.f <= active || cur.f <= active)
      pass_cell(c, p, cd, &prev, &cur);
    prev = cur;
  }
}

/* What one hypothesis gives the posterior: its minimum, ML X, chi2 there,
 * and log of int exp(-(f - f_min)/2) dX. */
typedef struct loc_hypothesis {
  double f_min, x_ml, chi2, log_mass;
} loc_hypothesis;

/* The ML X, evidence and interval of one hypothesis.  The integration
 * steps are finer than the ML search's samples; if they find a lower
 * minimum (a dip the chord bounds missed, as on adversarial tables), the
 * pass is repeated once from it.  The capped weights keep a stale minimum
 * from overflowing the mass. */
static void one_hypothesis(const loc_model *c, bt_locate_candidate *cd, loc_hypothesis *h) {
  const double L = c->t_lo->boom[c->boom].length_m;
  double f_best, x_best;
  loc_pass p;
  loc_sample at_ml;
  uint32_t s;
  int pass;
  find_minimum(c, &x_best, &f_best);
  for (pass = 0; pass < LOC_PASSES; pass++) {
    integrate(c, f_best, x_best, &p, cd);
    if (!(p.f_low < f_best - 1e-9 * (1.0 + fabs(f_best)))) break;
    if (pass + 1 < LOC_PASSES) {
      f_best = p.f_low;
      x_best = p.x_low;
    }
  }
  h->f_min = f_best;
  h->x_ml = x_best;
  sample_at(c, x_best, &at_ml, &h->chi2);
  if (p.inside) add_segment(cd, p.segment_start, L);
  /* the ML point itself is always inside (it may sit between two steps;
   * with no segment at all, the ML point between the samples is the set) */
  for (s = 0; s < cd->n_segments; s++)
    if (x_best >= cd->segment_m[s][0] && x_best <= cd->segment_m[s][1]) break;
  if (s == cd->n_segments) add_segment(cd, x_best, x_best);
  h->log_mass = log(p.mass > 0.0 ? p.mass : 1e-300);
}

void bt_locate_options_init(bt_locate_options *o) {
  if (!o) return;
  o->mpa_sigma_rad = 0.001 * 0.017453292519943295;
  o->fuel_fraction = NAN; /* no default: the caller says which fuel */
  o->fuel_sigma = 0.0;
  o->prior_no_break = 0.5;
  o->model_sigma_rad = 0.0;
}

/* 1 if every one of the n values is finite. */
static int all_finite(const double *v, uint32_t n) {
  uint32_t k;
  for (k = 0; k < n; k++)
    if (!bti_finite(v[k])) return 0;
  return 1;
}

/* OCS tilt (m_x/m_z, m_y/m_z) of a measured MPA, scale-free. */
static int tilt_of(const double m[3], double t[2]) {
  double s, z;
  uint32_t k;
  if (!all_finite(m, 3)) return BT_E_INPUT_NONFINITE;
  s = fmax(fabs(m[0]), fmax(fabs(m[1]), fabs(m[2])));
  if (s == 0.0) return BT_E_ZERO_VECTOR;
  z = m[2] / s;
  if (!(z > 0.0)) return BT_E_DIRECTION;
  for (k = 0; k < 2; k++) t[k] = (m[k] / s) / z;
  return BT_OK;
}

/* A sigma whose square (with room for sums of a few) stays finite. */
static int sigma_ok(double sigma, int positive) {
  return (positive ? sigma > 0.0 : sigma >= 0.0) && bti_finite(sigma * sigma * 1e3);
}

/* The option rules other than the fuel range. */
static int check_options(const bt_locate_options *o) {
  /* the three sigmas first: the MPA's (> 0), the fuel's and the model's (>= 0) */
  const double v[5] = {o->mpa_sigma_rad, o->fuel_sigma, o->model_sigma_rad, o->fuel_fraction,
                       o->prior_no_break};
  uint32_t k;
  if (!all_finite(v, 5)) return BT_E_INPUT_NONFINITE;
  for (k = 0; k < 3; k++)
    if (!sigma_ok(v[k], k == 0u)) return BT_E_SIGMA;
  return BT_OK;
}

/* The tables for the fuel: its bracket [lo, hi] for the shift, and for the
 * fuel slope the bracket itself, or on a table that table's neighbours
 * (one-sided at the ends of the set, none with one table). */
static void fuel_model(const bt_table *const tables[], uint32_t n, double fuel, uint32_t lo,
                       uint32_t hi, const bt_locate_options *opt, loc_model *c) {
  uint32_t slope_lo = lo, slope_hi = hi;
  if (lo == hi) {
    const uint32_t below = bti_fuel_neighbour(tables, n, fuel, 0);
    const uint32_t above = bti_fuel_neighbour(tables, n, fuel, 1);
    if (below != BT_NO_INDEX) slope_lo = below;
    if (above != BT_NO_INDEX) slope_hi = above;
  }
  c->t_lo = tables[lo];
  c->t_hi = tables[hi];
  c->slope_lo = tables[slope_lo];
  c->slope_hi = tables[slope_hi];
  c->w_lo = 1.0;
  c->w_hi = 0.0;
  if (lo != hi) {
    const double f_lo = c->t_lo->fuel_fraction, f_hi = c->t_hi->fuel_fraction;
    c->w_hi = (fuel - f_lo) / (f_hi - f_lo);
    c->w_lo = 1.0 - c->w_hi;
  }
  c->inv_dfuel = 0.0;
  c->var_fuel = 0.0;
  if (slope_lo != slope_hi) {
    c->inv_dfuel = 1.0 / (c->slope_hi->fuel_fraction - c->slope_lo->fuel_fraction);
    c->var_fuel = opt->fuel_sigma * opt->fuel_sigma;
  }
}

int bti_loc_setup(const bt_table *const tables[], uint32_t n_tables, const double before[3],
                  const double after[3], const bt_locate_options *opt, bti_loc_model *c,
                  uint32_t *lo, uint32_t *hi) {
  double t_before[2], t_after[2];
  int rc;
  if (!tables || !before || !after || !opt) return BT_E_NULL;
  if ((rc = bt_table_set_check(tables, n_tables, NULL)) != BT_OK) return rc;
  if ((rc = check_options(opt)) != BT_OK) return rc;
  if ((rc = bti_fuel_bracket(tables, n_tables, opt->fuel_fraction, lo, hi)) != BT_OK) return rc;
  if (!(opt->prior_no_break > 0.0 && opt->prior_no_break < 1.0)) return BT_E_PRIOR;
  if ((rc = tilt_of(before, t_before)) != BT_OK) return rc;
  if ((rc = tilt_of(after, t_after)) != BT_OK) return rc;
  fuel_model(tables, n_tables, opt->fuel_fraction, *lo, *hi, opt, c);
  c->shift[0] = t_after[0] - t_before[0];
  c->shift[1] = t_after[1] - t_before[1];
  c->var_noise =
      2.0 * opt->mpa_sigma_rad * opt->mpa_sigma_rad + opt->model_sigma_rad * opt->model_sigma_rad;
  return BT_OK;
}

double bti_loc_mixture(const bt_locate_result *r, double log_break, double log_none, double *sum) {
  double lmax = log_none;
  uint32_t i;
  for (i = 0; i < r->n_candidates; i++)
    if (log_break + r->candidate[i].log_evidence > lmax)
      lmax = log_break + r->candidate[i].log_evidence;
  *sum = exp(log_none - lmax);
  for (i = 0; i < r->n_candidates; i++)
    *sum += exp(log_break + r->candidate[i].log_evidence - lmax);
  return lmax;
}

/* Posterior of every candidate and of no break from the log weights,
 * normalised with the largest taken out: a candidate's weight is
 * log_break + its log evidence, no break's log_none.  0 if they cannot be
 * normalised (no finite weight: a degenerate likelihood).  The weights are
 * recomputed from the candidates, not kept in an array (stack). */
static int posterior(bt_locate_result *r, double log_break, double log_none) {
  double sum;
  const double lmax = bti_loc_mixture(r, log_break, log_none, &sum);
  uint32_t i;
  if (!(sum >= 1.0 && sum <= (double)(r->n_candidates + 1u))) return 0; /* also NaN */
  r->no_break_probability = exp(log_none - lmax) / sum;
  for (i = 0; i < r->n_candidates; i++)
    r->candidate[i].probability = exp(log_break + r->candidate[i].log_evidence - lmax) / sum;
  return 1;
}

/* Exchanges two candidates a word at a time: no whole candidate (184 B)
 * is ever held on the stack. */
static void swap_candidates(bt_locate_candidate *a, bt_locate_candidate *b) {
  unsigned char *p = (unsigned char *)a, *q = (unsigned char *)b;
  size_t i;
  for (i = 0; i < sizeof *a; i++) {
    const unsigned char x = p[i];
    p[i] = q[i];
    q[i] = x;
  }
}

/* Insertion sort by descending probability (nc <= 16), stable: each
 * candidate moves down by swaps past the less probable ones. */
static void sort_candidates(bt_locate_result *r, uint32_t nc) {
  uint32_t i, j;
  for (i = 1; i < nc; i++)
    for (j = i; j > 0u && r->candidate[j - 1u].probability < r->candidate[j].probability; j--)
      swap_candidates(&r->candidate[j - 1u], &r->candidate[j]);
}

int bt_locate(const bt_table *const tables[], uint32_t n_tables, const double before[3],
              const double after[3], const bt_locate_options *opt, bt_locate_result *out) {
  double chi2_min, log_break;
  loc_model c;
  uint32_t i, nc, lo, hi;
  int rc;
  bt_locate_result *r = out; /* written in place: a local copy would double the stack */
  if (!out) return BT_E_NULL;
  rc = bti_loc_setup(tables, n_tables, before, after, opt, &c, &lo, &hi);
  if (rc != BT_OK) return rc;
  r->table_lo = lo;
  r->table_hi = hi;
  r->shift[0] = c.shift[0];
  r->shift[1] = c.shift[1];
  r->fuel_weight = c.w_hi;
  r->chi2_no_break = (c.shift[0] * c.shift[0] + c.shift[1] * c.shift[1]) / c.var_noise;
  nc = tables[0]->boom_count * BT_MODE_COUNT;
  r->n_candidates = nc;
  chi2_min = r->chi2_no_break;
  /* log posterior weight of a break, up to one constant shared with no
   * break: the prior of each candidate, plus its log evidence */
  log_break = log((1.0 - opt->prior_no_break) / (double)nc);
  for (i = 0; i < nc; i++) {
    bt_locate_candidate *cd = &r->candidate[i];
    const double L = tables[0]->boom[i / BT_MODE_COUNT].length_m;
    loc_hypothesis h;
    c.boom = i / BT_MODE_COUNT;
    c.mode = i % BT_MODE_COUNT;
    one_hypothesis(&c, cd, &h);
    cd->boom = c.boom;
    cd->mode = c.mode;
    cd->x_m = h.x_ml;
    cd->f_b = h.x_ml / L;
    cd->chi2_min = h.chi2;
    cd->log_evidence = h.log_mass - 0.5 * h.f_min - log(L);
    if (h.chi2 < chi2_min) chi2_min = h.chi2;
    if (isnan(h.chi2) || isnan(cd->log_evidence)) return BT_E_DEGENERATE;
  }
  if (!posterior(r, log_break, log(opt->prior_no_break) - 0.5 * r->chi2_no_break))
    return BT_E_DEGENERATE;
  sort_candidates(r, nc);
  return chi2_min > BT_LOCATE_FIT_CHI2 ? BT_E_NO_FIT : BT_OK;
}

int bt_locate_neg2ll(const bt_table *const tables[], uint32_t n_tables, const double before[3],
                     const double after[3], const bt_locate_options *opt, uint32_t boom,
                     uint32_t mode, uint32_t n_x, const double *x_m, double *neg2ll) {
  loc_model c;
  uint32_t lo, hi, i;
  int rc;
  double L;
  if (!x_m || !neg2ll) return BT_E_NULL;
  rc = bti_loc_setup(tables, n_tables, before, after, opt, &c, &lo, &hi);
  if (rc != BT_OK) return rc;
  if (boom >= tables[0]->boom_count) return BT_E_BOOM_INDEX;
  if (!bti_mode_ok(mode)) return BT_E_MODE;
  L = tables[0]->boom[boom].length_m;
  for (i = 0; i < n_x; i++) {
    if (!bti_finite(x_m[i])) return BT_E_INPUT_NONFINITE;
    if (x_m[i] < 0.0 || x_m[i] > L) return BT_E_LOCATION;
  }
  c.boom = boom;
  c.mode = mode;
  for (i = 0; i < n_x; i++) neg2ll[i] = f_at(&c, x_m[i]);
  return BT_OK;
}
