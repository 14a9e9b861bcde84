/* Forward evaluation: boom state -> mass properties.  Every quantity is
 * carried in pair-grid order (tx, ty, cm[3], J[6]) so the one-boom, the
 * two-boom and the intact cases combine by plain addition. */
#include <math.h>

#include "bt_internal.h"

#define NV BT_PQ_COUNT

void bt_state_init(bt_state *s, uint32_t n_booms) {
  uint32_t k;
  if (s == NULL) return;
  s->n_booms = n_booms;
  s->ref_boom = 0;
  for (k = 0; k < BT_MAX_BOOMS; k++) {
    s->boom[k].fraction = 1.0;
    s->boom[k].mode = BT_MODE_SEVERED;
  }
}

int bt_curve_eval(const bt_table *t, uint32_t boom, uint32_t mode, uint32_t quantity, double x_m,
                  double *y, double *dy) {
  const bt_boom_view *b;
  bti_seg s;
  double yy, dd;
  if (!t || !y || !dy) return BT_E_NULL;
  if (!bti_loaded(t)) return BT_E_NOT_LOADED;
  if (boom >= t->boom_count) return BT_E_BOOM_INDEX;
  if (!bti_mode_ok(mode)) return BT_E_MODE;
  if (quantity >= (uint32_t)BT_Q_COUNT) return BT_E_QUANTITY;
  if (!bti_finite(x_m)) return BT_E_INPUT_NONFINITE;
  b = &t->boom[boom];
  s = bti_boom_seg(t, boom, x_m);
  bti_curve_on_seg(t, b, mode, quantity, &s, &yy, &dd);
  *y = yy;
  *dy = dd;
  return BT_OK;
}

static void intact_values(const bt_table *t, double v[NV]) {
  int i;
  v[BT_PQ_TX] = t->intact_tilt[0];
  v[BT_PQ_TY] = t->intact_tilt[1];
  for (i = 0; i < 3; i++) v[BT_PQ_CMX + i] = t->intact_cm_m[i];
  for (i = 0; i < 6; i++) v[BT_PQ_JXX + i] = t->intact_inertia[i];
}

/* Boom k's curves at X; its tilt (tau1, tau2) about its own frame becomes
 * OCS tilt: m ~ tau1 u + tau2 v + z, with u, v horizontal, so m_z = 1.
 * The pair quantities after the tilt are the boom quantities after PHI,
 * in the same order (CM, then J). */
static void boom_values(const bt_table *t, uint32_t k, uint32_t mode, double x, double v[NV]) {
  const bt_boom_view *b = &t->boom[k];
  const bti_seg s = bti_boom_seg(t, k, x);
  const bti_basis h = bti_basis_at(&s);
  /* curve q's pair at knot s.k: stride n_knots pairs between curves */
  const unsigned char *c = t->bytes + bti_coef_at(b, mode, 0, s.k);
  const uint32_t stride = BT_KNOT_COEF_BYTES * b->n_knots;
  const double tau1 = bti_value(c + BT_Q_TAU1 * stride, &h);
  const double tau2 = bti_value(c + BT_Q_TAU2 * stride, &h);
  uint32_t q;
  v[BT_PQ_TX] = tau1 * b->u[0] + tau2 * b->v[0];
  v[BT_PQ_TY] = tau1 * b->u[1] + tau2 * b->v[1];
  for (q = BT_Q_CMX; q < BT_Q_COUNT; q++)
    v[q - BT_Q_CMX + BT_PQ_CMX] = bti_value(c + q * stride, &h);
}

/* The state's rules, and which booms are short (the first two in idx). */
static int check_state(const bt_table *t, const bt_state *s, uint32_t idx[2], uint32_t *n_short) {
  uint32_t k, n = 0;
  if (s->n_booms != t->boom_count) return BT_E_BOOM_COUNT;
  if (s->ref_boom >= t->boom_count) return BT_E_BOOM_INDEX;
  for (k = 0; k < t->boom_count; k++) {
    const double f = s->boom[k].fraction;
    /* one test passes every valid fraction (NaN fails it too); only a
     * failure asks which rule was broken */
    if (!(f >= 0.0 && f <= 1.0)) return bti_finite(f) ? BT_E_FRACTION : BT_E_INPUT_NONFINITE;
    if (!bti_mode_ok(s->boom[k].mode)) return BT_E_MODE;
    if (f < 1.0 && n < 2) idx[n] = k;
    if (f < 1.0) n++;
  }
  *n_short = n;
  return n > 2 ? BT_E_UNSUPPORTED : BT_OK;
}

/* The pair grid for booms i < j in modes mi, mj, or NULL. */
static const bt_pair_view *find_pair(const bt_table *t, uint32_t i, uint32_t j, uint32_t mi,
                                     uint32_t mj) {
  uint32_t p;
  for (p = 0; p < t->pair_count; p++) {
    const bt_pair_view *c = &t->pair[p];
    if (c->boom_i == i && c->boom_j == j && c->mode_i == mi && c->mode_j == mj) return c;
  }
  return NULL;
}

static int combine_pair(const bt_table *t, const bt_state *s, const uint32_t idx[2], double v[NV]) {
  const uint32_t i = idx[0], j = idx[1], mi = s->boom[i].mode, mj = s->boom[j].mode;
  const double xi = s->boom[i].fraction * t->boom[i].length_m;
  const double xj = s->boom[j].fraction * t->boom[j].length_m;
  const bt_pair_view *pv = find_pair(t, i, j, mi, mj);
  double vi[NV], v0[NV];
  bti_seg si, sj;
  uint32_t q;
  if (pv == NULL) return BT_E_NO_PAIR_GRID;
  /* boom j's values go straight into v (one array less on the stack) */
  boom_values(t, i, mi, xi, vi);
  boom_values(t, j, mj, xj, v);
  intact_values(t, v0);
  si = bti_find_seg(t->bytes + pv->xi_offset, pv->n_i, xi);
  sj = bti_find_seg(t->bytes + pv->xj_offset, pv->n_j, xj);
  for (q = 0; q < NV; q++) v[q] = vi[q] + v[q] - v0[q] + bti_pair_term(t, pv, q, &si, &sj);
  return BT_OK;
}

int bti_eval_values(const bt_table *t, const bt_state *s, double v[BT_PQ_COUNT],
                    uint32_t *n_short) {
  uint32_t idx[2] = {0, 0};
  int rc;
  if (!bti_loaded(t)) return BT_E_NOT_LOADED;
  if ((rc = check_state(t, s, idx, n_short)) != BT_OK) return rc;
  if (*n_short == 0)
    intact_values(t, v);
  else if (*n_short == 1)
    boom_values(t, idx[0], s->boom[idx[0]].mode,
                s->boom[idx[0]].fraction * t->boom[idx[0]].length_m, v);
  else
    return combine_pair(t, s, idx, v);
  return BT_OK;
}

int bt_eval(const bt_table *t, const bt_state *s, bt_eval_result *out) {
  double v[NV];
  uint32_t n_short = 0;
  int rc;
  if (!t || !s || !out) return BT_E_NULL;
  if ((rc = bti_eval_values(t, s, v, &n_short)) != BT_OK) return rc;
  return bti_result_from(v, &t->boom[s->ref_boom], n_short, out);
}
