/* _loop.h: the loops of the Python binding over NumPy arrays (_loop.c).
 * The binding reads these declarations through the preprocessor, as it
 * reads boomtab.h (build_header.py), so they are written once.
 * Each returns the index of the first element whose status is not BT_OK
 * (n if none); status[i] is written for every element. */
#ifndef BOOMTAB_PY_LOOP_H
#define BOOMTAB_PY_LOOP_H
#include <stddef.h>
#include <stdint.h>

#include "boomtab.h"

size_t btpy_eval_many(const bt_table *t, const bt_state *states, size_t n, bt_eval_result *out,
                      int *status);
size_t btpy_eval_fuel_many(const bt_table *const tables[], uint32_t n_tables, const double *fuel,
                           const bt_state *states, size_t n, bt_eval_result *out, int *status);
size_t btpy_invert_many(const bt_table *t, const uint32_t *boom, const int *mode, const double *phi,
                        const double *sigma_phi, size_t n, bt_invert_result *out, int *status);
#endif
