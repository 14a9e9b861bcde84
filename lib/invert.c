/* Inverse use of the PHI curve: net MPA change -> break location, with the
 * Eq. 35 width and the exact interval from PHI +- Delta PHI. */
#include <math.h>

#include "bt_internal.h"

#define BT_ROOT_MAX_STEPS 64

typedef struct phi_curve {
  const bt_table *t;
  const bt_boom_view *b;
  const unsigned char *knots, *coef; /* PHI's (y, dy) pairs */
  uint32_t n;
} phi_curve;

static double knot_y(const phi_curve *c, uint32_t k) {
  return bti_rd_f32(c->coef + 8u * k);
}

/* Root of PHI(x) = p inside segment k, where y_k > p >= y_{k+1}: the
 * admissible cubic is strictly decreasing there, so a bracket is kept and
 * each Newton step that leaves it is replaced by bisection.  The cubic is
 * bt_curve_eval's (bti_hermite_seg), so the root inverts the very values
 * bt_curve_eval returns. */
static double solve_segment(const phi_curve *c, uint32_t k, double p) {
  bti_seg s;
  double lo = 0.0, hi = 1.0, x0 = bti_rd_f64(c->knots + 8u * k);
  double y0 = knot_y(c, k), y1 = knot_y(c, k + 1u);
  const unsigned char *q = c->coef + 8u * k;
  int it;
  s.k = k;
  s.h = bti_rd_f64(c->knots + 8u * (k + 1u)) - x0;
  s.ih = 1.0 / s.h;
  s.t = (y0 - p) / (y0 - y1);
  /* The bracket halves at least every other step, so 64 steps are never
   * used up before it closes (a stated bound; coverage: never taken). */
  for (it = 0; it < BT_ROOT_MAX_STEPS; it++) {
    double y, dy, tn;
    bti_hermite_seg(&s, y0, bti_rd_f32(q + 4), y1, bti_rd_f32(q + 12), &y, &dy);
    if (y == p) break;
    if (y > p)
      lo = s.t;
    else
      hi = s.t;
    tn = s.t - (y - p) / (dy * s.h);
    if (!(tn > lo && tn < hi)) tn = 0.5 * (lo + hi);
    if (hi - lo <= 1e-16 || tn == s.t) break;
    s.t = tn;
  }
  return x0 + s.t * s.h;
}

/* PHI runs from y_0 = PHI(0) down to y_{n-1} = 0.  largest = 0: the
 * smallest x with PHI(x) <= p; largest = 1: the largest x with
 * PHI(x) >= p.  They differ only on flat stretches; both clamp to [0, L]. */
static double phi_inverse(const phi_curve *c, double p, int largest) {
  uint32_t lo = 0, hi = c->n - 1u;
  int it;
  if (largest ? p <= 0.0 : p < 0.0) return c->b->length_m;
  if (largest ? p > knot_y(c, 0) : p >= knot_y(c, 0)) return 0.0;
  /* Invariant: y_lo on the "above" side of p, y_hi on the other.  32
   * halvings bound any uint32 count (BT_MAX_KNOTS needs 10): never taken. */
  for (it = 0; it < 32 && hi - lo > 1u; it++) {
    uint32_t mid = lo + (hi - lo) / 2u;
    int above = largest ? knot_y(c, mid) >= p : knot_y(c, mid) > p;
    if (above)
      lo = mid;
    else
      hi = mid;
  }
  return solve_segment(c, lo, p);
}

int bt_invert(const bt_table *t, uint32_t boom, uint32_t mode, double phi_rad, double phi_sigma_rad,
              bt_invert_result *out) {
  phi_curve c;
  bt_invert_result r;
  double y, dy, L, phi0;
  if (!t || !out) return BT_E_NULL;
  if (!bti_loaded(t)) return BT_E_NOT_LOADED;
  if (boom >= t->boom_count) return BT_E_BOOM_INDEX;
  if (!bti_mode_ok(mode)) return BT_E_MODE;
  if (!bti_finite(phi_rad) || !bti_finite(phi_sigma_rad)) return BT_E_INPUT_NONFINITE;
  if (!(phi_sigma_rad > 0.0) || !bti_finite(3.0 * phi_sigma_rad)) return BT_E_SIGMA;
  c.t = t;
  c.b = &t->boom[boom];
  c.n = c.b->n_knots;
  c.knots = t->bytes + c.b->knots_offset;
  c.coef = t->bytes + bti_coef_at(c.b, mode, BT_Q_PHI, 0);
  L = c.b->length_m;
  phi0 = knot_y(&c, 0);
  r.dphi = 3.0 * phi_sigma_rad;
  if (phi_rad > phi0 + r.dphi || phi_rad < -r.dphi) return BT_E_NO_SOLUTION;
  r.clipped = phi_rad > phi0 || phi_rad < 0.0 ? 1u : 0u;
  r.x_m = phi_inverse(&c, phi_rad, 0);
  r.f_b = r.x_m / L;
  (void)bt_curve_eval(t, boom, mode, BT_Q_PHI, r.x_m, &y, &dy);
  r.dphi_dx = dy;
  /* Eq. 35; where the curve is flat it gives no bound, so the whole boom. */
  r.dx_3sigma_m = fabs(dy) > 0.0 ? r.dphi / fabs(dy) : L;
  if (!(r.dx_3sigma_m <= L)) r.dx_3sigma_m = L;
  r.interval_m[0] = phi_inverse(&c, phi_rad + r.dphi, 0);
  r.interval_m[1] = phi_inverse(&c, phi_rad - r.dphi, 1);
  *out = r;
  return BT_OK;
}

/* The paper's convention (Eq. 35): Delta PHI is twice the MPA 3-sigma, the
 * two observations' errors added linearly (docs/api.md). */
double bt_phi_sigma_from_mpa_sigma(double mpa_sigma_rad) {
  return 2.0 * mpa_sigma_rad;
}

/* Each vector is scaled by its largest |component| first, so neither tiny
 * nor huge inputs underflow or overflow in the cross product. */
static int scaled(const double a[3], double s[3]) {
  double m = 0.0;
  int i;
  for (i = 0; i < 3; i++) {
    if (!bti_finite(a[i])) return BT_E_INPUT_NONFINITE;
    if (fabs(a[i]) > m) m = fabs(a[i]);
  }
  if (m == 0.0) return BT_E_ZERO_VECTOR;
  for (i = 0; i < 3; i++) s[i] = a[i] / m;
  return BT_OK;
}

int bt_phi_from_mpa(const double before[3], const double after[3], double *phi_rad) {
  double a[3], b[3], cc = 0.0, dot = 0.0;
  int rc, i;
  if (!before || !after || !phi_rad) return BT_E_NULL;
  if ((rc = scaled(before, a)) != BT_OK) return rc;
  if ((rc = scaled(after, b)) != BT_OK) return rc;
  /* |a x b|^2 and a . b, component by component (each sum in x, y, z order) */
  for (i = 0; i < 3; i++) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const double c = a[j] * b[k] - a[k] * b[j];
    cc = i == 0 ? c * c : cc + c * c;
    dot = i == 0 ? a[i] * b[i] : dot + a[i] * b[i];
  }
  *phi_rad = atan2(sqrt(cc), dot);
  return BT_OK;
}
