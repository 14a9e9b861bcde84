/* Internal helpers shared by the lib/ sources: little-endian reads, the
 * loaded-table test, cubic Hermite kernels, fuel bracketing.  Not part of
 * the API: every global symbol here is prefixed bti_, hidden from the
 * shared library (mk/install.mk) and free to change. */
#ifndef BT_INTERNAL_H
#define BT_INTERNAL_H

#include <float.h>
#include <math.h>
#include <string.h>

#include "boomtab.h"
#include "bt_format.h"

/* The format stores IEEE-754 binary32/binary64; the host must use them too
 * (true of every target we build for, including soft-float Cortex-M). */
typedef char bti_float_is_ieee_[(FLT_MANT_DIG == 24 && DBL_MANT_DIG == 53) ? 1 : -1];

#define BTI_JACOBI_EPS 1e-15
#define BTI_DEG_PER_RAD 57.295779513082320876798154814105

/* Byte-wise little-endian reads: independent of host endianness and of
 * buffer alignment.  Callers have validated the range beforehand. */
static inline uint32_t bti_rd_u32(const unsigned char *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}
static inline uint16_t bti_rd_u16(const unsigned char *p) {
  return (uint16_t)((unsigned)p[0] | ((unsigned)p[1] << 8));
}
static inline uint64_t bti_rd_u64(const unsigned char *p) {
  return (uint64_t)bti_rd_u32(p) | ((uint64_t)bti_rd_u32(p + 4) << 32);
}
static inline double bti_rd_f64(const unsigned char *p) {
  uint64_t u = bti_rd_u64(p);
  double d;
  memcpy(&d, &u, sizeof d);
  return d;
}
static inline double bti_rd_f32(const unsigned char *p) {
  uint32_t u = bti_rd_u32(p);
  float f;
  memcpy(&f, &u, sizeof f);
  return (double)f;
}

/* isfinite by the exponent bits (IEEE 754 binary64, as every f64 read
 * above assumes): the same answer, in integer code.  On a soft-double
 * target (the Cortex-M4's FPU is single precision) isfinite is a call to
 * a double compare, about 50 B of code at each of the library's uses. */
static inline int bti_finite(double x) {
  uint64_t u;
  memcpy(&u, &x, sizeof u);
  return (u & 0x7ff0000000000000u) != 0x7ff0000000000000u;
}

/* "Is it loaded", the one test every entry point makes of a table. */
static inline int bti_loaded(const bt_table *t) {
  return t != NULL && t->loaded == BT_TABLE_LOADED && t->bytes != NULL;
}

static inline int bti_mode_ok(uint32_t mode) {
  return mode < (uint32_t)BT_MODE_COUNT;
}

/* The knot look-up of the evaluation paths (bti_boom_seg).  Where double
 * arithmetic is hardware it is inlined even where the compiler's cost
 * model would make a call of it: a call and its struct return through
 * memory cost as much as the look-up.  Where it is itself library calls
 * (the Cortex-M4's single-precision FPU) an inlined copy costs about
 * 450 B of flash a call site, and a call next to nothing beside the
 * soft-double work: one copy then. */
#if defined(__GNUC__) && defined(__arm__) && !(defined(__ARM_FP) && (__ARM_FP & 8))
#define BTI_SEG_INLINE static __attribute__((noinline, unused))
#elif defined(__GNUC__)
#define BTI_SEG_INLINE static inline __attribute__((always_inline))
#else
#define BTI_SEG_INLINE static inline
#endif

/* Position inside one Hermite segment: knots x[k] <= x <= x[k+1]. */
typedef struct bti_seg {
  uint32_t k; /* segment index, 0 .. n-2 */
  double t;   /* (x - x[k]) / h, in [0, 1] */
  double h;   /* x[k+1] - x[k] > 0 */
  double ih;  /* 1 / h: the one division of a look-up (bti_find_seg sets it) */
} bti_seg;

/* Segment of x (clamped to [x[0], x[n-1]]) in n >= 2 float64 knots at p. */
bti_seg bti_find_seg(const unsigned char *knots, uint32_t n, double x);

/* Builds boom i's knot index (bt_table.seg[i]) from its validated view
 * and knots (x[0] = 0, x[n-1] = length_m, increasing). */
void bti_seg_index(bt_table *t, uint32_t i);

/* The index cell of x for a boom: x * scale truncated, saturating at both
 * ends.  The index is built with it, so a knot and an X in the same cell
 * compare as the cells do (the map is monotone: a rounded product, then
 * truncation).  It saturates where the clamp to [x[0], L] does (L * scale
 * is within two roundings of 64, so past 63), and NaN lands in cell 0 as
 * it lands on x[0]: the cell of x is that of the clamped x, and the
 * look-up need not wait for the clamp. */
static inline uint32_t bti_seg_cell(const bt_seg_index *ix, double x) {
  const double u = x * ix->scale;
  if (!(u >= 1.0)) return 0;
  return u < (double)BT_SEG_CELLS ? (uint32_t)u : BT_SEG_CELLS - 1u;
}

/* Segment k at clamped x: t = (x - x[k]) / h by the rounded reciprocal,
 * which may put the product an ulp above 1 (the clamp takes it back). */
static inline bti_seg bti_seg_of(const unsigned char *knots, uint32_t k, double x) {
  bti_seg s;
  const double x0 = bti_rd_f64(knots + 8u * k);
  s.k = k;
  s.h = bti_rd_f64(knots + 8u * (k + 1u)) - x0;
  s.ih = 1.0 / s.h;
  s.t = (x - x0) * s.ih;
  if (s.t > 1.0) s.t = 1.0;
  return s;
}

/* bti_find_seg over the knots of boom `boom`, through its index: the same segment
 * and the same t, h, 1/h for every x, NaN included (it maps to x[0]).
 * x[n-1] = L exactly (the loader checks).  In a cell with at most one
 * knot, knots 1 .. e lie in earlier cells (so below x) and knots past
 * e + 1 in later ones (so above x): the segment is e or e + 1, one
 * compare; x = L may count knot n-1, whose segment is n-2.  A crowded
 * cell (near the tip, where the part ends put their knots) searches. */
#ifdef BT_NO_SEG_INDEX
/* Build option BT_NO_SEG_INDEX (the Cortex-M4 build, where flash is the
 * constraint and a look-up's cost is soft-double work either way): no
 * index is built and every look-up searches.  Same segment, t, h and 1/h
 * for every x (bti_boom_seg is specified as bti_find_seg), so the same
 * results bit for bit; `test_seg_index_off` runs the evaluation tests'
 * comparison on this build. */
static inline bti_seg bti_boom_seg(const bt_table *t, uint32_t boom, double x) {
  const bt_boom_view *b = &t->boom[boom];
  return bti_find_seg(t->bytes + b->knots_offset, b->n_knots, x);
}
#else
BTI_SEG_INLINE bti_seg bti_boom_seg(const bt_table *t, uint32_t boom, double x) {
  const bt_boom_view *b = &t->boom[boom];
  const bt_seg_index *ix = &t->seg[boom];
  const unsigned char *kn = t->bytes + b->knots_offset;
  uint32_t e = ix->cell[bti_seg_cell(ix, x)], k;
  if (!(x > bti_rd_f64(kn))) x = bti_rd_f64(kn);
  if (x > b->length_m) x = b->length_m;
  if (e & BT_SEG_CROWDED) return bti_find_seg(kn, b->n_knots, x);
  k = e + (bti_rd_f64(kn + 8u * (e + 1u)) <= x);
  return bti_seg_of(kn, k < b->n_knots - 1u ? k : b->n_knots - 2u, x);
}
#endif

/* Cubic Hermite value and d/dx on a segment from bti_find_seg for end
 * values/derivatives, in the form with the fewest operations that is still
 * exact at both knots: with u = 1 - t and
 * D = y1 - y0, p = u y0 + t y1 + t u (u A - t B), A = h d0 - D,
 * B = h d1 - D (at t = 0 and t = 1 the bracket's factor is an exact zero);
 * the slope dp/dt / h = (D + (u - t)(u A - t B) - t u (A + B)) / h
 * multiplies by the reciprocal the search computed, so a look-up divides
 * once.  About 20 operations against the textbook basis' 35. */
static inline void bti_hermite_seg(const bti_seg *s, double y0, double d0, double y1, double d1,
                                   double *y, double *dy) {
  const double t = s->t, u = 1.0 - t, d = y1 - y0, a = s->h * d0 - d, b = s->h * d1 - d;
  const double q = u * a - t * b, tu = t * u;
  *y = u * y0 + t * y1 + tu * q;
  *dy = (d + (u - t) * q - tu * (a + b)) * s->ih;
}

/* Knot k of boom b (float64 X). */
static inline double bti_knot(const bt_table *t, const bt_boom_view *b, uint32_t k) {
  return bti_rd_f64(t->bytes + b->knots_offset + 8u * k);
}

/* Offset of knot k's (y, dy) pair of curve (mode, q) in a boom section. */
static inline uint32_t bti_coef_at(const bt_boom_view *b, uint32_t mode, uint32_t q, uint32_t k) {
  return b->coef_offset + bt_fmt_coef(bt_fmt_curve(mode, q), b->n_knots, k);
}

/* Curve (mode, q) of boom b on segment s. */
static inline void bti_curve_on_seg(const bt_table *t, const bt_boom_view *b, uint32_t mode,
                                    uint32_t q, const bti_seg *s, double *y, double *dy) {
  const unsigned char *c = t->bytes + bti_coef_at(b, mode, q, s->k);
  bti_hermite_seg(s, bti_rd_f32(c), bti_rd_f32(c + 4), bti_rd_f32(c + 8), bti_rd_f32(c + 12), y,
                  dy);
}

/* The cubic Hermite value basis on one segment, the slope terms scaled by
 * h: computed once and shared by every curve evaluated at the same X
 * (bt_eval takes eleven).  The value, h00 y0 + h10 h d0 + h01 y1 + h11 h d1
 * in that order, as the textbook basis. */
typedef struct bti_basis {
  double h00, h10h, h01, h11h;
} bti_basis;

static inline bti_basis bti_basis_at(const bti_seg *s) {
  const double t = s->t, t2 = t * t, t3 = t2 * t;
  bti_basis b;
  b.h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
  b.h10h = (t3 - 2.0 * t2 + t) * s->h;
  b.h01 = -2.0 * t3 + 3.0 * t2;
  b.h11h = (t3 - t2) * s->h;
  return b;
}

/* Value of the curve whose knot-k (y, dy) pair starts at c, on the segment
 * of basis b: c holds f32 y0, d0, y1, d1. */
static inline double bti_value(const unsigned char *c, const bti_basis *b) {
  return b->h00 * bti_rd_f32(c) + b->h10h * bti_rd_f32(c + 4) + b->h01 * bti_rd_f32(c + 8) +
         b->h11h * bti_rd_f32(c + 12);
}

/* Principal moments and frame of the tensor J of the tabulated quantities
 * v (pair-grid order; J also as the 3x3 it makes, for the eigen-solve
 * fallback) about the unit MPA m = (tx, ty, 1) / |(tx, ty, 1)| of v's
 * tilt: lib/eigen3_mpa.c, bt_eval's solver.  w = J's eigenvalues,
 * descending; column 0 of vec = m, columns 1, 2 the eigenvectors of J
 * restricted to the plane orthogonal to m (larger first, largest-magnitude
 * component positive).  BT_OK or BT_E_DEGENERATE (not finite, or an MPA
 * whose tilt's powers overflow). */
int bti_principal_from_mpa(const double v[BT_PQ_COUNT], const double J[3][3], const double m[3],
                           double w[3], double vec[3][3]);

/* Checks the monotone rules of FORMAT.md sec. 5 for one curve: the failing
 * knot index, or BT_NO_INDEX if the curve satisfies them. */
uint32_t bti_check_monotone(const unsigned char *knots, const unsigned char *coef, uint32_t n,
                            int sign);

/* Interaction term q of a pair grid at (xi, xj). */
double bti_pair_term(const bt_table *t, const bt_pair_view *p, uint32_t q, const bti_seg *si,
                     const bti_seg *sj);

/* Compact pair section of booms i < j in modes mi, mj, or BT_NO_INDEX
 * (lib/pair_compact.c). */
uint32_t bti_compact_find(const bt_table *t, uint32_t i, uint32_t j, uint32_t mi, uint32_t mj);
/* Interaction terms (tx, ty) of the full pair grid for booms b[0] < b[1]
 * in modes m at x (lib/pair_compact.c): BT_OK or BT_E_NO_PAIR_GRID. */
int bti_pair_grid(const bt_table *t, const uint32_t b[2], const uint32_t m[2], const double x[2],
                  double d[2]);
/* Boom k's side of an OCS tilt at x (clamped to its knots) in `mode`, on
 * one segment search and one Hermite basis: its single-break tilt (tx, ty)
 * and, when c is not NULL, compact section c's terms on k's side (u when
 * k = c->boom_i, v when k = c->boom_j): terms[q rank + r].  Shared by
 * bt_pair_tilt and bt_locate's single-break shifts. */
void bti_tilt_side(const bt_table *t, uint32_t k, uint32_t mode, double x, const bt_compact_view *c,
                   double tilt[2], double terms[2 * BT_MAX_RANK]);
/* bt_pair_tilt on checked arguments, booms b[0] < b[1] (lib/pair_compact.c):
 * BT_OK or BT_E_NO_PAIR_GRID. */
int bti_pair_tilt(const bt_table *t, const uint32_t b[2], const uint32_t m[2], const double x[2],
                  double tilt[2]);

/* Everything -2 ln L of one single-break hypothesis (boom, mode) needs
 * (lib/locate.c); the two-boom search (lib/locate_pair.c) takes the
 * hypothesis-independent part. */
typedef struct bti_loc_model {
  const bt_table *t_lo, *t_hi;         /* tables bracketing the fuel (t_hi may be t_lo) */
  double w_lo, w_hi;                   /* their weights at the nominal fuel */
  const bt_table *slope_lo, *slope_hi; /* tables for the fuel slope (equal: none) */
  double inv_dfuel;                    /* 1 / (their fuel difference), 0 without a slope */
  uint32_t boom, mode;
  double shift[2];  /* observed shift s */
  double var_noise; /* 2 mpa_sigma^2 + model_sigma^2, per axis */
  double var_fuel;  /* fuel_sigma^2 (0 without a slope) */
} bti_loc_model;

/* The fuel blend shared by bt_locate and bt_locate_pair (lib/locate.c),
 * as plain functions on the shifts the caller computed (no callback: the
 * static stack paths of target-check cannot follow one).  Table k of
 * {t_lo, t_hi, slope_lo, slope_hi} is read when bti_loc_reads(c, k);
 * bti_loc_blend makes the shift at the nominal fuel d and its fuel slope g
 * from their shifts sh[k] (the others are not read); bti_loc_neg2ll is
 * -2 ln L at (d, g) up to the constant every hypothesis shares (HUGE_VAL
 * where it is not finite), with the quadratic form alone into *chi2 and
 * |g|^2 into *slope2 (either may be NULL). */
static inline int bti_loc_reads(const bti_loc_model *c, uint32_t k) {
  if (k == 0u) return 1;
  if (k == 1u) return c->t_hi != c->t_lo;
  /* the slope's own tables only on a table (between two: the bracket's) */
  return c->slope_lo != c->slope_hi && !(c->slope_lo == c->t_lo && c->slope_hi == c->t_hi);
}
static inline const bt_table *bti_loc_table(const bti_loc_model *c, uint32_t k) {
  return k == 0u ? c->t_lo : k == 1u ? c->t_hi : k == 2u ? c->slope_lo : c->slope_hi;
}
void bti_loc_blend(const bti_loc_model *c, const double sh[4][2], double d[2], double g[2]);
double bti_loc_neg2ll(const bti_loc_model *c, const double d[2], const double g[2], double *chi2,
                      double *slope2);

/* bt_locate's mixture of no break (log weight log_none) and each of r's
 * candidates (log_break + its log evidence): the largest log weight, and
 * into *sum the sum of every weight divided by it (lib/locate.c; also
 * bt_pair_posterior's single-break side). */
double bti_loc_mixture(const bt_locate_result *r, double log_break, double log_none, double *sum);

/* Golden-section search as plain steps, for bt_locate and bt_locate_pair
 * (lib/locate.c; no callback, as above): the bracket [a, b] and its two
 * inner points x[0] < x[1] with their values f[], which the caller fills.
 * bti_golden_start sets a, b and x; bti_golden_step moves the bracket to
 * the side of the lower value and returns k, the point x[k] that is new
 * (its f[k] for the caller to evaluate). */
#define BTI_GOLDEN_R 0.6180339887498949
typedef struct bti_golden {
  double a, b, x[2], f[2];
} bti_golden;
void bti_golden_start(bti_golden *g, double a, double b);
uint32_t bti_golden_step(bti_golden *g);

/* Checks bt_locate's inputs and fills the hypothesis-independent part of
 * *c (fuel tables and weights, shift, noise); lo/hi: the tables used.
 * BT_OK or bt_locate's input codes (lib/locate.c). */
int bti_loc_setup(const bt_table *const tables[], uint32_t n_tables, const double before[3],
                  const double after[3], const bt_locate_options *opt, bti_loc_model *c,
                  uint32_t *lo, uint32_t *hi);

/* The tabulated quantities of state s in pair-grid order (enum
 * bt_pair_quantity: OCS tilt, CM, inertia xx yy zz xy xz yz) and how many
 * booms are short: bt_eval less the principal axes.  BT_OK, or the codes
 * of bt_eval's table and state checks (not BT_E_NULL: callers check). */
int bti_eval_values(const bt_table *t, const bt_state *s, double v[BT_PQ_COUNT], uint32_t *n_short);

/* Fills `out` from the quantities v of bti_eval_values: the unit MPA from
 * the OCS tilt, principal moments and frame (bti_principal_from_mpa),
 * phi1/phi2 (deg)
 * about boom `ref` and n_shortened.  Shared by bt_eval and bt_eval_fuel.
 * Returns BT_OK or BT_E_DEGENERATE (tilt, CM or tensor not finite); the
 * eigen-solve writes into `out` directly (no stack copy), so on its
 * failure the principal fields of `out` are undefined. */
int bti_result_from(const double v[BT_PQ_COUNT], const bt_boom_view *ref, uint32_t n_shortened,
                    bt_eval_result *out);

/* Index of the table whose fuel fraction is the largest below x (above = 0)
 * or the smallest above x (above = 1), strictly; BT_NO_INDEX if none. */
uint32_t bti_fuel_neighbour(const bt_table *const tables[], uint32_t n, double x, int above);

/* The tables around `fuel` in a checked table set: on a table, lo = hi =
 * it; otherwise the nearest below (lo) and above (hi).  BT_OK, or
 * BT_E_FUEL_RANGE when `fuel` lies outside the set's fuel range.  Shared
 * by the fuel interpolation and bt_locate, so both refuse the same fuels. */
int bti_fuel_bracket(const bt_table *const tables[], uint32_t n, double fuel, uint32_t *lo,
                     uint32_t *hi);

#endif
