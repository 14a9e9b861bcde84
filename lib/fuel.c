/* Interpolation across fuel states.  Each table is one fuel fill fraction;
 * between them the mass properties are a smooth function of the fuel mass
 * (tank CM and inertia move with the fill level), so a low-order Lagrange
 * polynomial through the nearest tables is accurate.  What is interpolated
 * is what the tables store and what adds linearly: CM, the inertia tensor
 * and the OCS tilt (m_x/m_z, m_y/m_z).  Principal moments, axes, MPA and
 * phi angles are not linear in those and are recomputed afterwards. */
#include <math.h>

#include "bt_internal.h"

/* The stencil around the bracket [lo, hi]: grown outward, nearest table
 * first, so the interval used stays around `fuel`; near the ends of the
 * range it becomes one-sided, which is still interpolation inside [lo, hi].
 * Returns the node count; sel[] in the order taken. */
static uint32_t grow_stencil(const bt_table *const tables[], uint32_t n_tables, double fuel,
                             uint32_t lo, uint32_t hi, uint32_t sel[BT_FUEL_MAX_NODES]) {
  uint32_t n = 0;
  uint32_t below = bti_fuel_neighbour(tables, n_tables, tables[lo]->fuel_fraction, 0);
  uint32_t above = bti_fuel_neighbour(tables, n_tables, tables[hi]->fuel_fraction, 1);
  sel[n++] = lo;
  sel[n++] = hi;
  while (n < BT_FUEL_MAX_NODES && (below != BT_NO_INDEX || above != BT_NO_INDEX)) {
    const int take_below =
        above == BT_NO_INDEX || (below != BT_NO_INDEX && fuel - tables[below]->fuel_fraction <=
                                                             tables[above]->fuel_fraction - fuel);
    if (take_below) {
      sel[n++] = below;
      below = bti_fuel_neighbour(tables, n_tables, tables[below]->fuel_fraction, 0);
    } else {
      sel[n++] = above;
      above = bti_fuel_neighbour(tables, n_tables, tables[above]->fuel_fraction, 1);
    }
  }
  return n;
}

/* Ascending fuel (insertion sort of at most BT_FUEL_MAX_NODES). */
static void sort_by_fuel(const bt_table *const tables[], uint32_t sel[], uint32_t n) {
  uint32_t i, j;
  for (i = 1; i < n; i++)
    for (j = i; j > 0 && tables[sel[j - 1]]->fuel_fraction > tables[sel[j]]->fuel_fraction; j--) {
      const uint32_t swap = sel[j];
      sel[j] = sel[j - 1];
      sel[j - 1] = swap;
    }
}

int bt_fuel_select(const bt_table *const tables[], uint32_t n_tables, double fuel,
                   uint32_t idx[BT_FUEL_MAX_NODES], double weight[BT_FUEL_MAX_NODES],
                   uint32_t *n_used) {
  uint32_t i, j, n, lo, hi;
  uint32_t sel[BT_FUEL_MAX_NODES];
  double f[BT_FUEL_MAX_NODES];
  int rc;
  if (!tables || !idx || !weight || !n_used) return BT_E_NULL;
  if ((rc = bt_table_set_check(tables, n_tables, NULL)) != BT_OK) return rc;
  if (!bti_finite(fuel)) return BT_E_INPUT_NONFINITE;
  if ((rc = bti_fuel_bracket(tables, n_tables, fuel, &lo, &hi)) != BT_OK) return rc;
  if (lo == hi) { /* exactly on a table */
    idx[0] = lo;
    weight[0] = 1.0;
    *n_used = 1;
    return BT_OK;
  }
  n = grow_stencil(tables, n_tables, fuel, lo, hi, sel);
  sort_by_fuel(tables, sel, n);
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

int bt_eval_fuel(const bt_table *const tables[], uint32_t n_tables, double fuel, const bt_state *s,
                 bt_eval_result *out) {
  uint32_t idx[BT_FUEL_MAX_NODES], n = 0, i, q, n_short = 0;
  double w[BT_FUEL_MAX_NODES], sum[BT_PQ_COUNT], v[BT_PQ_COUNT];
  int rc;
  if (!tables || !s || !out) return BT_E_NULL;
  if ((rc = bt_fuel_select(tables, n_tables, fuel, idx, w, &n)) != BT_OK) return rc;
  /* The tabulated quantities of each table, weighted; the result once, from
   * the sum (no per-table eigen-solve, no per-table result on the stack).
   * On a table (one node, weight 1) the sum is that table's quantities
   * exactly, so the result is bt_eval's bit for bit. */
  for (i = 0; i < n; i++) {
    if ((rc = bti_eval_values(tables[idx[i]], s, v, &n_short)) != BT_OK) return rc;
    for (q = 0; q < BT_PQ_COUNT; q++) sum[q] = i == 0 ? w[i] * v[q] : sum[q] + w[i] * v[q];
  }
  return bti_result_from(sum, &tables[idx[0]]->boom[s->ref_boom], n_short, out);
}
