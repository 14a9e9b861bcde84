/* Bicubic Hermite interaction terms of the pair grids: the tensor product
 * of the 1-D cubic Hermite basis, with value, d/dXi, d/dXj and d2/dXidXj
 * stored at each node (FORMAT.md sec. 4). */
#include "bt_internal.h"

static void basis(const bt_seg *s, double val[2], double der[2]) {
  double t = s->t, t2 = t * t, t3 = t2 * t;
  val[0] = 2.0 * t3 - 3.0 * t2 + 1.0;
  val[1] = -2.0 * t3 + 3.0 * t2;
  der[0] = (t3 - 2.0 * t2 + t) * s->h;
  der[1] = (t3 - t2) * s->h;
}

double bt_pair_term(const bt_table *t, const bt_pair_view *p, int q, const bt_seg *si,
                    const bt_seg *sj) {
  double vi[2], di[2], vj[2], dj[2], sum = 0.0;
  int a, b;
  basis(si, vi, di);
  basis(sj, vj, dj);
  for (a = 0; a < 2; a++)
    for (b = 0; b < 2; b++) {
      uint32_t node = ((uint32_t)q * p->n_i + si->k + (uint32_t)a) * p->n_j + sj->k + (uint32_t)b;
      const unsigned char *c = t->bytes + p->d_offset + 16u * node;
      sum += vi[a] * vj[b] * bt_rd_f32(c) + di[a] * vj[b] * bt_rd_f32(c + 4) +
             vi[a] * dj[b] * bt_rd_f32(c + 8) + di[a] * dj[b] * bt_rd_f32(c + 12);
    }
  return sum;
}
