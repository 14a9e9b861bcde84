/* Table sets: tables of one spacecraft at distinct fuel fill fractions, the
 * input of every multi-table function.  One check for all of them, so a
 * set refused by one entry point is refused by every other with the same
 * code, and one fuel bracketing, so they refuse the same fuels.
 *
 * Tables are scanned, never sorted: the caller's array is const and there is
 * no heap; with at most BT_MAX_TABLES tables a scan is cheap and bounded. */
#include <math.h>

#include "bt_internal.h"

/* Lengths and attachments agree to this (m).  One spacecraft hash should
 * imply equal geometry; checking it keeps a boom fraction meaning the same
 * break point in every table a result is mixed from. */
#define BTI_GEOMETRY_TOL_M 1e-9

static int same_geometry(const bt_table *a, const bt_table *b) {
  uint32_t k, i;
  if (a->boom_count != b->boom_count) return 0;
  for (k = 0; k < a->boom_count; k++) {
    if (fabs(a->boom[k].length_m - b->boom[k].length_m) > BTI_GEOMETRY_TOL_M) return 0;
    for (i = 0; i < 3; i++)
      if (fabs(a->boom[k].attachment_m[i] - b->boom[k].attachment_m[i]) > BTI_GEOMETRY_TOL_M)
        return 0;
  }
  return 1;
}

/* Table i against tables 0 .. i-1 (all already accepted). */
static int check_member(const bt_table *const tables[], uint32_t i) {
  const bt_table *t = tables[i];
  uint32_t j;
  if (t == NULL) return BT_E_NULL;
  if (!bti_loaded(t)) return BT_E_NOT_LOADED;
  if (t->spacecraft_hash != tables[0]->spacecraft_hash) return BT_E_SET_SPACECRAFT;
  if (!same_geometry(tables[0], t)) return BT_E_SET_GEOMETRY;
  for (j = 0; j < i; j++)
    if (tables[j]->fuel_fraction == t->fuel_fraction) return BT_E_SET_FUEL_DUPLICATE;
  return BT_OK;
}

int bt_table_set_check(const bt_table *const tables[], uint32_t n_tables, uint32_t *bad_index) {
  uint32_t i;
  if (bad_index) *bad_index = BT_NO_INDEX;
  if (!tables) return BT_E_NULL;
  if (n_tables == 0u || n_tables > BT_MAX_TABLES) return BT_E_SET_COUNT;
  for (i = 0; i < n_tables; i++) {
    const int rc = check_member(tables, i);
    if (rc == BT_OK) continue;
    if (bad_index) *bad_index = i;
    return rc;
  }
  return BT_OK;
}

uint32_t bti_fuel_neighbour(const bt_table *const tables[], uint32_t n, double x, int above) {
  uint32_t i, best = BT_NO_INDEX;
  for (i = 0; i < n; i++) {
    const double f = tables[i]->fuel_fraction;
    if (above ? !(f > x) : !(f < x)) continue;
    if (best == BT_NO_INDEX ||
        (above ? f < tables[best]->fuel_fraction : f > tables[best]->fuel_fraction))
      best = i;
  }
  return best;
}

int bti_fuel_bracket(const bt_table *const tables[], uint32_t n, double fuel, uint32_t *lo,
                     uint32_t *hi) {
  uint32_t i;
  for (i = 0; i < n; i++)
    if (tables[i]->fuel_fraction == fuel) {
      *lo = *hi = i;
      return BT_OK;
    }
  *lo = bti_fuel_neighbour(tables, n, fuel, 0);
  *hi = bti_fuel_neighbour(tables, n, fuel, 1);
  return *lo == BT_NO_INDEX || *hi == BT_NO_INDEX ? BT_E_FUEL_RANGE : BT_OK;
}
