/* Interpolation across fuel states.  Each table is one fuel fill fraction;
 * between them the mass properties are a smooth function of the fuel mass
 * (tank CM and inertia move with the fill level), so a low-order Lagrange
 * polynomial through the nearest tables is accurate.  What is interpolated
 * is what the tables store and what adds linearly: CM, the inertia tensor
 * and the OCS tilt (m_x/m_z, m_y/m_z).  Principal moments, axes, MPA and
 * phi angles are not linear in those and are recomputed afterwards.
 *
 * Tables are scanned, never sorted in place: the caller's array is const and
 * there is no heap; with at most BT_FUEL_MAX_TABLES tables a scan per
 * neighbour is cheap and bounded. */
#include <math.h>

#include "bt_internal.h"

/* Same boom geometry: lengths and attachments of every boom.  One spacecraft
 * hash should imply this; checking it keeps a boom fraction meaning the same
 * break point in every table the result is mixed from. */
static int same_geometry(const bt_table *a, const bt_table *b) {
  uint32_t k;
  int i;
  if (a->boom_count != b->boom_count) return 0;
  for (k = 0; k < a->boom_count; k++) {
    if (fabs(a->boom[k].length_m - b->boom[k].length_m) > 1e-9) return 0;
    for (i = 0; i < 3; i++)
      if (fabs(a->boom[k].attachment_m[i] - b->boom[k].attachment_m[i]) > 1e-9) return 0;
  }
  return 1;
}

static int check_tables(const bt_table *const tables[], unsigned n, int *bad) {
  unsigned i, j;
  if (n == 0u || n > BT_FUEL_MAX_TABLES) return BT_E_FUEL_COUNT;
  for (i = 0; i < n; i++) {
    const bt_table *t = tables[i];
    *bad = (int)i;
    if (t == NULL) return BT_E_NULL;
    if (t->loaded != BT_TABLE_LOADED || t->bytes == NULL) return BT_E_NOT_LOADED;
    if (t->spacecraft_hash != tables[0]->spacecraft_hash) return BT_E_FUEL_SPACECRAFT;
    if (!same_geometry(tables[0], t)) return BT_E_FUEL_BOOMS;
    for (j = 0; j < i; j++)
      if (tables[j]->fuel_fraction == t->fuel_fraction) return BT_E_FUEL_DUPLICATE;
  }
  *bad = -1;
  return BT_OK;
}

int bt_fuel_neighbour(const bt_table *const tables[], unsigned n, double x, int above) {
  unsigned i;
  int best = -1;
  for (i = 0; i < n; i++) {
    double f = tables[i]->fuel_fraction;
    if (above ? !(f > x) : !(f < x)) continue;
    if (best < 0 || (above ? f < tables[best]->fuel_fraction : f > tables[best]->fuel_fraction))
      best = (int)i;
  }
  return best;
}

int bt_fuel_select(const bt_table *const tables[], unsigned n_tables, double fuel,
                   unsigned idx[BT_FUEL_MAX_NODES], double weight[BT_FUEL_MAX_NODES],
                   unsigned *n_used, int *bad_index) {
  int bad = -1, rc, lo, hi, below, above;
  unsigned i, j, n = 0;
  unsigned sel[BT_FUEL_MAX_NODES];
  double f[BT_FUEL_MAX_NODES];
  if (bad_index) *bad_index = -1;
  if (!tables || !idx || !weight || !n_used) return BT_E_NULL;
  if ((rc = check_tables(tables, n_tables, &bad)) != BT_OK) {
    if (bad_index) *bad_index = bad;
    return rc;
  }
  if (!isfinite(fuel)) return BT_E_INPUT_NONFINITE;
  for (i = 0; i < n_tables; i++)
    if (tables[i]->fuel_fraction == fuel) {
      idx[0] = i;
      weight[0] = 1.0;
      *n_used = 1;
      return BT_OK;
    }
  lo = bt_fuel_neighbour(tables, n_tables, fuel, 0);
  hi = bt_fuel_neighbour(tables, n_tables, fuel, 1);
  if (lo < 0 || hi < 0) return BT_E_FUEL_RANGE;
  sel[n++] = (unsigned)lo;
  sel[n++] = (unsigned)hi;
  /* Grow outward, nearest table first, so the interval used stays around
   * `fuel`; near the ends of the range the stencil becomes one-sided, which
   * is still interpolation inside [lo, hi]. */
  below = bt_fuel_neighbour(tables, n_tables, tables[lo]->fuel_fraction, 0);
  above = bt_fuel_neighbour(tables, n_tables, tables[hi]->fuel_fraction, 1);
  while (n < BT_FUEL_MAX_NODES && (below >= 0 || above >= 0)) {
    int take_below = above < 0 || (below >= 0 && fuel - tables[below]->fuel_fraction <=
                                                     tables[above]->fuel_fraction - fuel);
    if (take_below) {
      sel[n++] = (unsigned)below;
      below = bt_fuel_neighbour(tables, n_tables, tables[below]->fuel_fraction, 0);
    } else {
      sel[n++] = (unsigned)above;
      above = bt_fuel_neighbour(tables, n_tables, tables[above]->fuel_fraction, 1);
    }
  }
  /* Ascending fuel (insertion sort of at most 4). */
  for (i = 1; i < n; i++)
    for (j = i; j > 0 && tables[sel[j - 1]]->fuel_fraction > tables[sel[j]]->fuel_fraction; j--) {
      unsigned t = sel[j];
      sel[j] = sel[j - 1];
      sel[j - 1] = t;
    }
  for (i = 0; i < n; i++) f[i] = tables[sel[i]]->fuel_fraction;
  for (i = 0; i < n; i++) {
    double w = 1.0;
    for (j = 0; j < n; j++)
      if (j != i) w *= (fuel - f[j]) / (f[i] - f[j]);
    idx[i] = sel[i];
    weight[i] = w;
  }
  *n_used = n;
  return BT_OK;
}

int bt_eval_fuel(const bt_table *const tables[], unsigned n_tables, double fuel, const bt_state *s,
                 bt_eval_result *out) {
  unsigned idx[BT_FUEL_MAX_NODES], n = 0, i;
  double w[BT_FUEL_MAX_NODES], cm[3] = {0, 0, 0}, J[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  double tilt[2] = {0, 0};
  bt_eval_result e;
  uint32_t n_short = 0;
  int rc, a, b;
  if (!tables || !s || !out) return BT_E_NULL;
  if ((rc = bt_fuel_select(tables, n_tables, fuel, idx, w, &n, NULL)) != BT_OK) return rc;
  for (i = 0; i < n; i++) {
    if ((rc = bt_eval(tables[idx[i]], s, &e)) != BT_OK) return rc;
    /* bt_eval guarantees mpa[2] > 0, so the tilt is recovered exactly. */
    tilt[0] += w[i] * (e.mpa[0] / e.mpa[2]);
    tilt[1] += w[i] * (e.mpa[1] / e.mpa[2]);
    for (a = 0; a < 3; a++) {
      cm[a] += w[i] * e.cm_m[a];
      for (b = 0; b < 3; b++) J[a][b] += w[i] * e.inertia[a][b];
    }
    n_short = e.n_shortened;
  }
  if (n == 1u) { /* exactly on a table: its own result, bit for bit */
    *out = e;
    return BT_OK;
  }
  return bt_result_from(tilt, cm, (const double(*)[3])J, &tables[idx[0]]->boom[s->ref_boom],
                        n_short, out);
}
