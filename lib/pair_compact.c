/* Compact pair sections (FORMAT.md sec. 4b) and the two-boom OCS tilt:
 * t(Xi, Xj) = t_i(Xi) + t_j(Xj) - t_intact + D(Xi, Xj), D from the compact
 * section (sum of u_k(Xi) v_k(Xj)) or else from a full pair grid.  Each
 * boom's side takes one segment search and one Hermite basis for its
 * single-break tilt and its compact terms together (bti_tilt_side), the
 * same code bt_locate's single-break shifts run. */
#include "bt_internal.h"

uint32_t bti_compact_find(const bt_table *t, uint32_t i, uint32_t j, uint32_t mi, uint32_t mj) {
  uint32_t c;
  for (c = 0; c < t->compact_count; c++) {
    const bt_compact_view *v = &t->compact[c];
    if (v->boom_i == i && v->boom_j == j && v->mode_i == mi && v->mode_j == mj) return c;
  }
  return BT_NO_INDEX;
}

void bti_tilt_side(const bt_table *t, uint32_t k, uint32_t mode, double x, const bt_compact_view *c,
                   double tilt[2], double terms[2 * BT_MAX_RANK]) {
  const bt_boom_view *b = &t->boom[k];
  const bti_seg s = bti_find_seg(t->bytes + b->knots_offset, b->n_knots, x);
  const bti_basis h = bti_basis_at(&s);
  const uint32_t n = c == NULL ? 0u : BT_CPAIR_QUANTITIES * c->rank;
  uint32_t i, ni = 0, nj = 0, at = 0;
  double tau[2];
  if (c != NULL) {
    ni = t->boom[c->boom_i].n_knots;
    nj = t->boom[c->boom_j].n_knots;
    /* u on boom_i's knots first, then v on boom_j's */
    at = c->section_offset + BT_KNOT_COEF_BYTES * (s.k + (k == c->boom_j ? ni : 0u));
  }
  /* tau1, tau2, then term i - 2 (= q rank + r, tx's terms first): one
   * loop, so the Hermite value is in the code once */
  for (i = 0; i < 2u + n; i++) {
    const uint32_t off = i < 2u ? bti_coef_at(b, mode, BT_Q_TAU1 + i, s.k)
                                : at + bt_fmt_compact_term(0u, i - 2u, 0u, ni, nj);
    const double y = bti_value(t->bytes + off, &h);
    if (i < 2u)
      tau[i] = y;
    else
      terms[i - 2u] = y;
  }
  /* the loop's first two passes set tau (cppcheck cannot see it) */
  /* cppcheck-suppress uninitvar */
  tilt[0] = tau[0] * b->u[0] + tau[1] * b->v[0];
  tilt[1] = tau[0] * b->u[1] + tau[1] * b->v[1];
}

/* Interaction terms (tx, ty) of the full pair grid for booms b[0] < b[1]. */
int bti_pair_grid(const bt_table *t, const uint32_t b[2], const uint32_t m[2], const double x[2],
                  double d[2]) {
  uint32_t p, q;
  for (p = 0; p < t->pair_count; p++) {
    const bt_pair_view *g = &t->pair[p];
    if (g->boom_i == b[0] && g->boom_j == b[1] && g->mode_i == m[0] && g->mode_j == m[1]) {
      const bti_seg si = bti_find_seg(t->bytes + g->xi_offset, g->n_i, x[0]);
      const bti_seg sj = bti_find_seg(t->bytes + g->xj_offset, g->n_j, x[1]);
      for (q = 0; q < 2; q++) d[q] = bti_pair_term(t, g, q, &si, &sj);
      return BT_OK;
    }
  }
  return BT_E_NO_PAIR_GRID;
}

int bti_pair_tilt(const bt_table *t, const uint32_t b[2], const uint32_t m[2], const double x[2],
                  double tilt[2]) {
  const uint32_t c = bti_compact_find(t, b[0], b[1], m[0], m[1]);
  const bt_compact_view *cv = c == BT_NO_INDEX ? NULL : &t->compact[c];
  double u[2 * BT_MAX_RANK], v[2 * BT_MAX_RANK], ti[2], tj[2], d[2];
  uint32_t q, r;
  int rc;
  if (cv == NULL && (rc = bti_pair_grid(t, b, m, x, d)) != BT_OK) return rc;
  bti_tilt_side(t, b[0], m[0], x[0], cv, ti, u);
  bti_tilt_side(t, b[1], m[1], x[1], cv, tj, v);
  for (q = 0; q < 2; q++) {
    if (cv != NULL) {
      d[q] = 0.0;
      for (r = 0; r < cv->rank; r++) d[q] += u[q * cv->rank + r] * v[q * cv->rank + r];
    }
    tilt[q] = ti[q] + tj[q] - t->intact_tilt[q] + d[q];
  }
  return BT_OK;
}

int bt_pair_tilt(const bt_table *t, uint32_t boom_a, uint32_t mode_a, double x_a, uint32_t boom_b,
                 uint32_t mode_b, double x_b, double tilt[2]) {
  uint32_t b[2], m[2], k;
  double x[2];
  if (t == NULL || tilt == NULL) return BT_E_NULL;
  if (!bti_loaded(t)) return BT_E_NOT_LOADED;
  if (boom_a >= t->boom_count || boom_b >= t->boom_count || boom_a == boom_b)
    return BT_E_BOOM_INDEX;
  if (!bti_mode_ok(mode_a) || !bti_mode_ok(mode_b)) return BT_E_MODE;
  if (!bti_finite(x_a) || !bti_finite(x_b)) return BT_E_INPUT_NONFINITE;
  if (x_a < 0.0 || x_a > t->boom[boom_a].length_m || x_b < 0.0 || x_b > t->boom[boom_b].length_m)
    return BT_E_LOCATION;
  k = boom_a < boom_b ? 0u : 1u; /* the sections hold boom_i < boom_j */
  b[k] = boom_a;
  m[k] = mode_a;
  x[k] = x_a;
  b[1u - k] = boom_b;
  m[1u - k] = mode_b;
  x[1u - k] = x_b;
  return bti_pair_tilt(t, b, m, x, tilt);
}
