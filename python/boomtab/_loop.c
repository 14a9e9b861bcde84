/* _loop.c: the loops of the Python binding over NumPy arrays, in C.
 *
 * A Python loop of one library call per state costs microseconds of
 * interpreter time per state; these loops call the library once per array
 * element instead, so a NumPy array of boom states is evaluated at the
 * library's own speed.  They are compiled against the same boomtab.h as the
 * binding's declarations and link against nothing: the bt_* symbols are
 * resolved, when the binding dlopens this file, from the libboomtab.so it
 * loaded first (RTLD_GLOBAL), so both always use the same library. */
#include "_loop.h"

size_t btpy_eval_many(const bt_table *t, const bt_state *states, size_t n, bt_eval_result *out,
                      int *status) {
  size_t first = n;
  for (size_t i = 0; i < n; i++) {
    status[i] = bt_eval(t, &states[i], &out[i]);
    if (status[i] != BT_OK && first == n) first = i;
  }
  return first;
}

size_t btpy_eval_fuel_many(const bt_table *const tables[], uint32_t n_tables, const double *fuel,
                           const bt_state *states, size_t n, bt_eval_result *out, int *status) {
  size_t first = n;
  for (size_t i = 0; i < n; i++) {
    status[i] = bt_eval_fuel(tables, n_tables, fuel[i], &states[i], &out[i]);
    if (status[i] != BT_OK && first == n) first = i;
  }
  return first;
}

size_t btpy_invert_many(const bt_table *t, const uint32_t *boom, const int *mode, const double *phi,
                        const double *sigma_phi, size_t n, bt_invert_result *out, int *status) {
  size_t first = n;
  for (size_t i = 0; i < n; i++) {
    status[i] = bt_invert(t, boom[i], mode[i], phi[i], sigma_phi[i], &out[i]);
    if (status[i] != BT_OK && first == n) first = i;
  }
  return first;
}
