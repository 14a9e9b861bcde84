/* Compact pair sections (FORMAT.md sec. 4b) and the two-boom OCS tilt:
 * t(Xi, Xj) = t_i(Xi) + t_j(Xj) - t_intact + D(Xi, Xj), D from the compact
 * section (sum of u_k(Xi) v_k(Xj)) or else from a full pair grid. */
#include "bt_internal.h"

uint32_t bti_compact_find(const bt_table *t, uint32_t i, uint32_t j, uint32_t mi, uint32_t mj) {
  uint32_t c;
  for (c = 0; c < t->compact_count; c++) {
    const bt_compact_view *v = &t->compact[c];
    if (v->boom_i == i && v->boom_j == j && v->mode_i == mi && v->mode_j == mj) return c;
  }
  return BT_NO_INDEX;
}

void bti_compact_side(const bt_table *t, const bt_compact_view *c, uint32_t side, const bti_seg *s,
                      double out[2 * BT_MAX_RANK]) {
  const uint32_t ni = t->boom[c->boom_i].n_knots, nj = t->boom[c->boom_j].n_knots;
  const uint32_t skip =
      c->section_offset + (side ? BT_KNOT_COEF_BYTES * ni : 0u) + BT_KNOT_COEF_BYTES * s->k;
  const bti_basis b = bti_basis_at(s);
  uint32_t q, k;
  for (q = 0; q < BT_CPAIR_QUANTITIES; q++)
    for (k = 0; k < c->rank; k++)
      out[q * c->rank + k] =
          bti_value(t->bytes + skip + bt_fmt_compact_term(q, k, c->rank, ni, nj), &b);
}

void bti_single_tilt(const bt_table *t, uint32_t k, uint32_t mode, const bti_seg *s,
                     double tilt[2]) {
  const bt_boom_view *b = &t->boom[k];
  const bti_basis h = bti_basis_at(s);
  const unsigned char *c = t->bytes + bti_coef_at(b, mode, BT_Q_TAU1, s->k);
  const double tau1 = bti_value(c, &h);
  const double tau2 = bti_value(c + BT_KNOT_COEF_BYTES * b->n_knots, &h);
  tilt[0] = tau1 * b->u[0] + tau2 * b->v[0];
  tilt[1] = tau1 * b->u[1] + tau2 * b->v[1];
}

/* The full pair grid for booms i < j in modes mi, mj, or NULL. */
static const bt_pair_view *full_grid(const bt_table *t, uint32_t i, uint32_t j, uint32_t mi,
                                     uint32_t mj) {
  uint32_t p;
  for (p = 0; p < t->pair_count; p++) {
    const bt_pair_view *c = &t->pair[p];
    if (c->boom_i == i && c->boom_j == j && c->mode_i == mi && c->mode_j == mj) return c;
  }
  return NULL;
}

/* Interaction of the tilt at (x[0] on boom i, x[1] on boom j), i < j. */
static int interaction(const bt_table *t, const uint32_t b[2], const uint32_t m[2],
                       const double x[2], double d[2]) {
  const uint32_t c = bti_compact_find(t, b[0], b[1], m[0], m[1]);
  const bt_pair_view *g;
  bti_seg si, sj;
  uint32_t q;
  if (c != BT_NO_INDEX) {
    const bt_compact_view *v = &t->compact[c];
    double u[2 * BT_MAX_RANK], w[2 * BT_MAX_RANK];
    uint32_t k;
    si = bti_find_seg(t->bytes + t->boom[b[0]].knots_offset, t->boom[b[0]].n_knots, x[0]);
    sj = bti_find_seg(t->bytes + t->boom[b[1]].knots_offset, t->boom[b[1]].n_knots, x[1]);
    bti_compact_side(t, v, 0u, &si, u);
    bti_compact_side(t, v, 1u, &sj, w);
    for (q = 0; q < 2; q++) {
      d[q] = 0.0;
      for (k = 0; k < v->rank; k++) d[q] += u[q * v->rank + k] * w[q * v->rank + k];
    }
    return BT_OK;
  }
  g = full_grid(t, b[0], b[1], m[0], m[1]);
  if (g == NULL) return BT_E_NO_PAIR_GRID;
  si = bti_find_seg(t->bytes + g->xi_offset, g->n_i, x[0]);
  sj = bti_find_seg(t->bytes + g->xj_offset, g->n_j, x[1]);
  for (q = 0; q < 2; q++) d[q] = bti_pair_term(t, g, q, &si, &sj);
  return BT_OK;
}

int bt_pair_tilt(const bt_table *t, uint32_t boom_a, uint32_t mode_a, double x_a, uint32_t boom_b,
                 uint32_t mode_b, double x_b, double tilt[2]) {
  uint32_t b[2], m[2], k;
  double x[2], d[2], ti[2], tj[2];
  bti_seg s;
  int rc;
  if (t == NULL || tilt == NULL) return BT_E_NULL;
  if (!bti_loaded(t)) return BT_E_NOT_LOADED;
  if (boom_a >= t->boom_count || boom_b >= t->boom_count || boom_a == boom_b)
    return BT_E_BOOM_INDEX;
  if (!bti_mode_ok(mode_a) || !bti_mode_ok(mode_b)) return BT_E_MODE;
  if (!isfinite(x_a) || !isfinite(x_b)) return BT_E_INPUT_NONFINITE;
  if (x_a < 0.0 || x_a > t->boom[boom_a].length_m || x_b < 0.0 || x_b > t->boom[boom_b].length_m)
    return BT_E_LOCATION;
  k = boom_a < boom_b ? 0u : 1u; /* the grids hold boom_i < boom_j */
  b[k] = boom_a;
  m[k] = mode_a;
  x[k] = x_a;
  b[1u - k] = boom_b;
  m[1u - k] = mode_b;
  x[1u - k] = x_b;
  if ((rc = interaction(t, b, m, x, d)) != BT_OK) return rc;
  s = bti_find_seg(t->bytes + t->boom[b[0]].knots_offset, t->boom[b[0]].n_knots, x[0]);
  bti_single_tilt(t, b[0], m[0], &s, ti);
  s = bti_find_seg(t->bytes + t->boom[b[1]].knots_offset, t->boom[b[1]].n_knots, x[1]);
  bti_single_tilt(t, b[1], m[1], &s, tj);
  for (k = 0; k < 2; k++) tilt[k] = ti[k] + tj[k] - t->intact_tilt[k] + d[k];
  return BT_OK;
}
