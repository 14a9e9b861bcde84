/* Break location from the 2-D MPA shift: boom/mode probabilities, ML
 * location and the likelihood-ratio interval (boomtab.h, "break location").
 * Nothing is stored per grid point: each pass recomputes the likelihood, so
 * memory is a few scalars per hypothesis whatever the table size. */
#include <math.h>

#include "bt_internal.h"

#define LOC_GOLDEN_STEPS 60
#define LOC_BISECT_STEPS 40
#define LOC_PASSES 2 /* pass 2 once more if its steps found a lower minimum */
#define LOC_ACTIVE                                      \
  40.0 /* cells whose chord bound is this far above the \
          minimum carry < e^-20 of the mass: skipped */

/* Everything one hypothesis needs to evaluate -2 ln L(X). */
typedef struct loc_ctx {
  const bt_table *ta, *tb; /* bracketing tables (tb may equal ta) */
  double wa, wb;           /* weights at the nominal fuel */
  const bt_table *ga, *gb; /* tables for the fuel slope (ga == gb: none) */
  double inv_df;           /* 1 / (fuel_gb - fuel_ga), 0 without a slope */
  unsigned boom;
  int mode;
  double s[2]; /* observed shift */
  double s2;   /* 2 sigma^2 + model_sigma^2 */
  double vf;   /* fuel_sigma^2 */
} loc_ctx;

static void shift_of(const bt_table *t, unsigned k, int mode, double x, double d[2]) {
  const bt_boom_view *b = &t->boom[k];
  double t1, t2, dy;
  (void)bt_curve_eval(t, k, mode, BT_Q_TAU1, x, &t1, &dy);
  (void)bt_curve_eval(t, k, mode, BT_Q_TAU2, x, &t2, &dy);
  d[0] = t1 * b->u[0] + t2 * b->v[0] - t->intact_tilt[0];
  d[1] = t1 * b->u[1] + t2 * b->v[1] - t->intact_tilt[1];
}

/* Predicted shift at the nominal fuel (d) and its fuel slope (g). */
static void predict(const loc_ctx *c, double x, double d[2], double g[2]) {
  double da[2], db[2], ga[2], gb[2];
  shift_of(c->ta, c->boom, c->mode, x, da);
  if (c->tb == c->ta) {
    d[0] = da[0];
    d[1] = da[1];
  } else {
    shift_of(c->tb, c->boom, c->mode, x, db);
    d[0] = c->wa * da[0] + c->wb * db[0];
    d[1] = c->wa * da[1] + c->wb * db[1];
  }
  if (c->ga == c->gb) {
    g[0] = 0.0;
    g[1] = 0.0;
    return;
  }
  if (c->ga == c->ta && c->gb == c->tb) {
    ga[0] = da[0];
    ga[1] = da[1];
    gb[0] = db[0];
    gb[1] = db[1];
  } else {
    shift_of(c->ga, c->boom, c->mode, x, ga);
    shift_of(c->gb, c->boom, c->mode, x, gb);
  }
  g[0] = (gb[0] - ga[0]) * c->inv_df;
  g[1] = (gb[1] - ga[1]) * c->inv_df;
}

/* -2 ln L up to the constant shared by every hypothesis (2 ln(2 pi s2)):
 * C = s2 I + vf g g^T, so C^-1 by Sherman-Morrison and det C = s2^2 (1 +
 * vf |g|^2 / s2).  *chi2 gets the quadratic form alone. */
static double neg2ll_g(const loc_ctx *c, double x, double *chi2, double d[2], double *ggo) {
  double g[2], r0, r1, gg, gr, q, den;
  predict(c, x, d, g);
  r0 = c->s[0] - d[0];
  r1 = c->s[1] - d[1];
  gg = g[0] * g[0] + g[1] * g[1];
  gr = g[0] * r0 + g[1] * r1;
  den = c->s2 + c->vf * gg;
  q = (r0 * r0 + r1 * r1 - c->vf * gr * gr / den) / c->s2;
  if (chi2) *chi2 = q;
  if (ggo) *ggo = gg;
  return q + log(den / c->s2);
}

static double neg2ll(const loc_ctx *c, double x, double *chi2, double d[2]) {
  return neg2ll_g(c, x, chi2, d, NULL);
}

static double f_at(const loc_ctx *c, double x) {
  double d[2];
  return neg2ll(c, x, NULL, d);
}

/* A lower bound (for straight chords) of -2 ln L on the chord from the
 * shift at one end of a cell to the other: distance to the chord under the
 * widest variance the cell can have. */
static double chord_bound(const loc_ctx *c, const double d0[2], const double d1[2], double smax2) {
  double e0 = d1[0] - d0[0], e1 = d1[1] - d0[1], w0 = c->s[0] - d0[0], w1 = c->s[1] - d0[1];
  double ee = e0 * e0 + e1 * e1, t = 0.0, r0, r1;
  if (ee > 0.0) {
    t = (w0 * e0 + w1 * e1) / ee;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
  }
  r0 = w0 - t * e0;
  r1 = w1 - t * e1;
  return (r0 * r0 + r1 * r1) / smax2;
}

/* Golden-section minimum of f on [a, b]. */
static double golden(const loc_ctx *c, double a, double b, double *fmin) {
  const double r = 0.6180339887498949;
  double x1 = b - r * (b - a), x2 = a + r * (b - a);
  double f1 = f_at(c, x1), f2 = f_at(c, x2), fa = f_at(c, a), fb = f_at(c, b);
  int i;
  for (i = 0; i < LOC_GOLDEN_STEPS && b - a > 1e-12 * (1.0 + fabs(a)); i++) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - r * (b - a);
      f1 = f_at(c, x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + r * (b - a);
      f2 = f_at(c, x2);
    }
  }
  {
    double xb = f1 < f2 ? x1 : x2, fbst = f1 < f2 ? f1 : f2;
    if (fa < fbst) {
      xb = a;
      fbst = fa;
    }
    if (fb < fbst) {
      xb = b;
      fbst = fb;
    }
    *fmin = fbst;
    return xb;
  }
}

/* X where f crosses `level` between x0 (f0) and x1, by bisection. */
static double crossing(const loc_ctx *c, double x0, double f0, double x1, double level) {
  int i, below0 = f0 <= level;
  for (i = 0; i < LOC_BISECT_STEPS; i++) {
    double xm = 0.5 * (x0 + x1);
    if ((f_at(c, xm) <= level) == below0)
      x0 = xm;
    else
      x1 = xm;
  }
  return 0.5 * (x0 + x1);
}

static double knot(const bt_table *t, unsigned k, uint32_t i) {
  return bt_rd_f64(t->bytes + t->boom[k].knots_offset + 8u * i);
}

/* Right end of scan cell j (1..BT_LOCATE_SUB) of knot interval i: the
 * knot itself for the last cell, so cells tile the interval exactly. */
static double cell_end(const bt_table *t, unsigned k, uint32_t i, uint32_t j) {
  const double a = knot(t, k, i), b = knot(t, k, i + 1u);
  return j == BT_LOCATE_SUB ? b : a + (b - a) / BT_LOCATE_SUB * j;
}

/* Widest variance in a cell from |g|^2 at its ends, with room (x4) for
 * the slope to grow inside it (chord bounds). */
static double var_max(const loc_ctx *c, double a, double b) {
  return c->s2 + c->vf * 4.0 * (a > b ? a : b);
}

/* Chord bound plus the smallest ln det term the cell can have (slope down
 * to half its smaller end value): without it the ln det term alone would
 * put every cell below the minimum. */
static double cell_bound(const loc_ctx *c, const double d0[2], const double d1[2], double a,
                         double b) {
  const double gmin = 0.25 * (a < b ? a : b);
  return chord_bound(c, d0, d1, var_max(c, a, b)) + log1p(c->vf * gmin / c->s2);
}

typedef struct loc_out {
  double fmin, xml, chi2, log_mass; /* log of int exp(-(f - fmin)/2) dX */
} loc_out;

static void add_segment(bt_locate_candidate *cd, double lo, double hi) {
  if (cd->n_segments < BT_LOCATE_MAX_SEGMENTS) {
    cd->segment_m[cd->n_segments][0] = lo;
    cd->segment_m[cd->n_segments][1] = hi;
    cd->n_segments++;
  } else {
    cd->segment_m[BT_LOCATE_MAX_SEGMENTS - 1u][1] = hi;
    cd->merged = 1;
  }
}

static void one_hypothesis(const loc_ctx *c, bt_locate_candidate *cd, loc_out *o) {
  const bt_table *t = c->ta;
  const uint32_t n = t->boom[c->boom].n_knots;
  const double L = t->boom[c->boom].length_m;
  double fbest, xbest, dprev[2], xprev, d[2], ggp, gg;
  double mass = 0.0, seg_lo = 0.0;
  int in = 0, pass;
  uint32_t i, j;

  /* Pass 1: sampled minimum, then refinement of every cell whose chord
   * bound says it could hold a lower value than the best sample.  The
   * samples are recomputed rather than stored (no per-sample memory). */
  fbest = neg2ll_g(c, 0.0, NULL, dprev, &ggp); /* dprev, ggp: X = 0, for the second loop */
  xbest = 0.0;
  for (i = 0; i + 1u < n; i++)
    for (j = 1; j <= BT_LOCATE_SUB; j++) {
      const double x = cell_end(t, c->boom, i, j);
      const double f = neg2ll_g(c, x, NULL, d, &gg);
      if (f < fbest) {
        fbest = f;
        xbest = x;
      }
    }
  xprev = 0.0;
  for (i = 0; i + 1u < n; i++) {
    for (j = 1; j <= BT_LOCATE_SUB; j++) {
      const double x = cell_end(t, c->boom, i, j);
      (void)neg2ll_g(c, x, NULL, d, &gg);
      if (cell_bound(c, dprev, d, ggp, gg) < fbest) {
        double fm, xm = golden(c, xprev, x, &fm);
        if (fm < fbest) {
          fbest = fm;
          xbest = xm;
        }
      }
      dprev[0] = d[0];
      dprev[1] = d[1];
      xprev = x;
      ggp = gg;
    }
  }
  /* Pass 2: mass (trapezoid on steps set by the local likelihood width)
   * and the likelihood-ratio set.  Cells far above the minimum only
   * close an open segment.  Its steps are finer than pass 1's samples; if
   * they find a lower minimum (a dip the chord bounds missed, as on
   * adversarial tables), the pass is repeated once from it.  The weights
   * are capped at 1 so a stale minimum can never overflow the mass. */
  for (pass = 0; pass < LOC_PASSES; pass++) {
    double flow = fbest, xlow = xbest;
    const double level = fbest + BT_LOCATE_DCHI2;
    double fprev;
    cd->n_segments = 0;
    cd->merged = 0;
    mass = 0.0;
    in = 0;
    xprev = 0.0;
    fprev = neg2ll_g(c, 0.0, NULL, dprev, &ggp);
    if (fprev <= level) {
      in = 1;
      seg_lo = 0.0;
    }
    for (i = 0; i + 1u < n; i++) {
      for (j = 1; j <= BT_LOCATE_SUB; j++) {
        const double x = cell_end(t, c->boom, i, j);
        double f = neg2ll_g(c, x, NULL, d, &gg);
        const double cb = cell_bound(c, dprev, d, ggp, gg);
        if (cb <= fbest + LOC_ACTIVE || fprev <= fbest + LOC_ACTIVE || f <= fbest + LOC_ACTIVE) {
          /* step: a quarter of the width over which the predicted shift
           * moves by one noise sigma, from the chord slope */
          const double e0 = d[0] - dprev[0], e1 = d[1] - dprev[1];
          const double moved = sqrt((e0 * e0 + e1 * e1) / c->s2);
          double steps = ceil(4.0 * moved) + 2.0, xa = xprev, fa = fprev;
          uint32_t m, ns;
          if (!(steps <= BT_LOCATE_MAX_STEPS)) steps = BT_LOCATE_MAX_STEPS;
          ns = (uint32_t)steps;
          for (m = 1; m <= ns; m++) {
            const double xb = m == ns ? x : xprev + (x - xprev) * m / ns;
            const double fb = m == ns ? f : f_at(c, xb);
            mass += 0.5 * (xb - xa) *
                    (exp(-0.5 * fmax(fa - fbest, 0.0)) + exp(-0.5 * fmax(fb - fbest, 0.0)));
            if (fb < flow) {
              flow = fb;
              xlow = xb;
            }
            if (!in && fb <= level) {
              in = 1;
              seg_lo = crossing(c, xa, fa, xb, level);
            } else if (in && fb > level) {
              in = 0;
              add_segment(cd, seg_lo, crossing(c, xa, fa, xb, level));
            }
            xa = xb;
            fa = fb;
          }
        } else if (in) {
          in = 0;
          add_segment(cd, seg_lo, xprev);
        }
        dprev[0] = d[0];
        dprev[1] = d[1];
        xprev = x;
        fprev = f;
        ggp = gg;
      }
    }
    if (!(flow < fbest - 1e-9 * (1.0 + fabs(fbest)))) break;
    if (pass + 1 < LOC_PASSES) {
      fbest = flow;
      xbest = xlow;
    }
  }
  o->fmin = fbest;
  o->xml = xbest;
  (void)neg2ll(c, xbest, &o->chi2, d);
  if (in) add_segment(cd, seg_lo, L);
  if (cd->n_segments == 0u) add_segment(cd, xbest, xbest); /* ML off the samples */
  /* the ML point itself is always inside (it may sit between two steps) */
  for (i = 0; i < cd->n_segments; i++)
    if (xbest >= cd->segment_m[i][0] && xbest <= cd->segment_m[i][1]) break;
  if (i == cd->n_segments) add_segment(cd, xbest, xbest);
  if (!(mass > 0.0)) mass = 1e-300;
  o->log_mass = log(mass);
}

void bt_locate_options_init(bt_locate_options *o) {
  if (!o) return;
  o->sigma_rad = 0.001 * 0.017453292519943295;
  o->fuel_fraction = 0.5;
  o->fuel_sigma = 0.0;
  o->prior_no_break = 0.5;
  o->model_sigma_rad = 0.0;
}

static int tilt_of(const double m[3], double t[2]) {
  double s;
  if (!isfinite(m[0]) || !isfinite(m[1]) || !isfinite(m[2])) return BT_E_INPUT_NONFINITE;
  s = fmax(fabs(m[0]), fmax(fabs(m[1]), fabs(m[2])));
  if (s == 0.0) return BT_E_ZERO_VECTOR;
  if (!(m[2] / s > 0.0)) return BT_E_LOCATE_DIRECTION;
  t[0] = (m[0] / s) / (m[2] / s);
  t[1] = (m[1] / s) / (m[2] / s);
  return BT_OK;
}

/* Checks the inputs and fills the hypothesis-independent part of *c (the
 * fuel tables and weights, the shift, the noise); lo/hi: tables used. */
static int loc_setup(const bt_table *const *tables, uint32_t n_tables, const double before[3],
                     const double after[3], const bt_locate_options *opt, loc_ctx *c,
                     uint32_t *lo_out, uint32_t *hi_out) {
  const bt_table *t0;
  double tb[2], ta[2], f0;
  uint32_t i, j, lo, hi, gl, gh, nb;
  int rc;

  if (!tables || !before || !after || !opt) return BT_E_NULL;
  if (n_tables == 0u || n_tables > BT_LOCATE_MAX_TABLES) return BT_E_LOCATE_TABLES;
  for (i = 0; i < n_tables; i++) {
    if (!tables[i]) return BT_E_NULL;
    if (tables[i]->loaded != BT_TABLE_LOADED) return BT_E_LOCATE_TABLES;
  }
  t0 = tables[0];
  nb = t0->boom_count;
  for (i = 1; i < n_tables; i++) {
    if (tables[i]->boom_count != nb) return BT_E_LOCATE_TABLES;
    for (j = 0; j < nb; j++)
      if (fabs(tables[i]->boom[j].length_m - t0->boom[j].length_m) > 1e-9 * t0->boom[j].length_m)
        return BT_E_LOCATE_TABLES;
    for (j = 0; j < i; j++)
      if (tables[i]->fuel_fraction == tables[j]->fuel_fraction) return BT_E_LOCATE_FUEL;
  }
  if (!isfinite(opt->sigma_rad) || !isfinite(opt->fuel_fraction) || !isfinite(opt->fuel_sigma) ||
      !isfinite(opt->prior_no_break) || !isfinite(opt->model_sigma_rad))
    return BT_E_INPUT_NONFINITE;
  if (!(opt->sigma_rad > 0.0) || !isfinite(opt->sigma_rad * opt->sigma_rad * 1e3))
    return BT_E_SIGMA;
  if (opt->fuel_fraction < 0.0 || opt->fuel_fraction > 1.0 || opt->fuel_sigma < 0.0)
    return BT_E_LOCATE_FUEL;
  if (!(opt->prior_no_break > 0.0 && opt->prior_no_break < 1.0) || opt->model_sigma_rad < 0.0)
    return BT_E_LOCATE_PRIOR;
  rc = tilt_of(before, tb);
  if (rc != BT_OK) return rc;
  rc = tilt_of(after, ta);
  if (rc != BT_OK) return rc;

  /* Fuel: the tables just below and just above the nominal fuel.  On a
   * table: its own curves, its neighbours (if any) for the slope only.
   * Outside the tables: the nearest one and the next one inward. */
  f0 = opt->fuel_fraction;
  {
    const int below = bt_fuel_neighbour(tables, n_tables, f0, 0);
    const int above = bt_fuel_neighbour(tables, n_tables, f0, 1);
    int on = -1;
    for (i = 0; i < n_tables; i++)
      if (tables[i]->fuel_fraction == f0) on = (int)i;
    if (on >= 0) {
      lo = hi = (uint32_t)on;
      gl = below >= 0 ? (uint32_t)below : lo;
      gh = above >= 0 ? (uint32_t)above : lo;
    } else if (below >= 0 && above >= 0) {
      gl = lo = (uint32_t)below;
      gh = hi = (uint32_t)above;
    } else {
      const int near = below >= 0 ? below : above;
      int next =
          bt_fuel_neighbour(tables, n_tables, tables[near]->fuel_fraction, below >= 0 ? 0 : 1);
      if (next < 0) next = near; /* one table */
      lo = (uint32_t)(below >= 0 ? next : near);
      hi = (uint32_t)(below >= 0 ? near : next);
      gl = lo;
      gh = hi;
    }
  }
  c->ta = tables[lo];
  c->tb = tables[hi];
  c->ga = tables[gl];
  c->gb = tables[gh];
  if (c->ta == c->tb) {
    c->wa = 1.0;
    c->wb = 0.0;
  } else {
    const double fa = c->ta->fuel_fraction, fb = c->tb->fuel_fraction;
    c->wb = (f0 - fa) / (fb - fa);
    c->wa = 1.0 - c->wb;
  }
  if (c->ga == c->gb) {
    c->inv_df = 0.0;
    c->vf = 0.0;
  } else {
    c->inv_df = 1.0 / (c->gb->fuel_fraction - c->ga->fuel_fraction);
    c->vf = opt->fuel_sigma * opt->fuel_sigma;
  }
  c->s[0] = ta[0] - tb[0];
  c->s[1] = ta[1] - tb[1];
  c->s2 = 2.0 * opt->sigma_rad * opt->sigma_rad + opt->model_sigma_rad * opt->model_sigma_rad;
  *lo_out = lo;
  *hi_out = hi;
  return BT_OK;
}

int bt_locate(const bt_table *const *tables, uint32_t n_tables, const double before[3],
              const double after[3], const bt_locate_options *opt, bt_locate_result *out) {
  const bt_table *t0;
  double logp[BT_MAX_BOOMS * BT_MODE_COUNT + 1u], lmax, sum;
  double smin;
  loc_ctx c;
  uint32_t i, lo = 0, hi = 0, nb, nc;
  int rc;
  bt_locate_result *r; /* written in place: a local copy would double the stack */

  if (!out) return BT_E_NULL;
  r = out;
  rc = loc_setup(tables, n_tables, before, after, opt, &c, &lo, &hi);
  if (rc != BT_OK) return rc;
  t0 = tables[0];
  nb = t0->boom_count;
  r->shift[0] = c.s[0];
  r->shift[1] = c.s[1];
  r->table_lo = lo;
  r->table_hi = hi;
  r->fuel_weight = c.wb;
  r->chi2_no_break = (c.s[0] * c.s[0] + c.s[1] * c.s[1]) / c.s2;
  nc = nb * BT_MODE_COUNT;
  r->n_candidates = nc;
  smin = r->chi2_no_break;
  /* log posterior weights, up to one constant: no-break first */
  logp[nc] = log(opt->prior_no_break) - 0.5 * r->chi2_no_break;
  for (i = 0; i < nc; i++) {
    bt_locate_candidate *cd = &r->candidate[i];
    loc_out o;
    const double L = t0->boom[i / BT_MODE_COUNT].length_m;
    c.boom = i / BT_MODE_COUNT;
    c.mode = (int)(i % BT_MODE_COUNT);
    one_hypothesis(&c, cd, &o);
    cd->boom = c.boom;
    cd->mode = c.mode;
    cd->x_m = o.xml;
    cd->f_b = o.xml / L;
    cd->chi2_min = o.chi2;
    cd->log_evidence = o.log_mass - 0.5 * o.fmin - log(L);
    logp[i] = log((1.0 - opt->prior_no_break) / (double)nc) + cd->log_evidence;
    if (o.chi2 < smin) smin = o.chi2;
  }
  lmax = logp[nc];
  for (i = 0; i < nc; i++)
    if (logp[i] > lmax) lmax = logp[i];
  sum = 0.0;
  for (i = 0; i <= nc; i++) sum += exp(logp[i] - lmax);
  r->no_break_probability = exp(logp[nc] - lmax) / sum;
  for (i = 0; i < nc; i++) r->candidate[i].probability = exp(logp[i] - lmax) / sum;
  /* insertion sort, descending probability (nc <= 16) */
  for (i = 1; i < nc; i++) {
    bt_locate_candidate key = r->candidate[i];
    uint32_t j = i;
    while (j > 0u && r->candidate[j - 1u].probability < key.probability) {
      r->candidate[j] = r->candidate[j - 1u];
      j--;
    }
    r->candidate[j] = key;
  }
  return smin > BT_LOCATE_FIT_CHI2 ? BT_E_LOCATE_NO_FIT : BT_OK;
}

int bt_locate_neg2ll(const bt_table *const *tables, uint32_t n_tables, const double before[3],
                     const double after[3], const bt_locate_options *opt, unsigned boom, int mode,
                     uint32_t n_x, const double *x_m, double *neg2ll) {
  loc_ctx c;
  uint32_t lo, hi, i;
  int rc;
  double L;
  if (!x_m || !neg2ll) return BT_E_NULL;
  rc = loc_setup(tables, n_tables, before, after, opt, &c, &lo, &hi);
  if (rc != BT_OK) return rc;
  if (boom >= tables[0]->boom_count) return BT_E_BOOM_INDEX;
  if (mode != BT_MODE_SEVERED && mode != BT_MODE_UNDEPLOYED) return BT_E_MODE;
  L = tables[0]->boom[boom].length_m;
  for (i = 0; i < n_x; i++) {
    if (!isfinite(x_m[i])) return BT_E_INPUT_NONFINITE;
    if (x_m[i] < 0.0 || x_m[i] > L) return BT_E_FRACTION;
  }
  c.boom = boom;
  c.mode = mode;
  for (i = 0; i < n_x; i++) neg2ll[i] = f_at(&c, x_m[i]);
  return BT_OK;
}
