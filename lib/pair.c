/* Bicubic Hermite interaction terms of the pair grids: the tensor product
 * of the 1-D cubic Hermite basis, with value, d/dXi, d/dXj and d2/dXidXj
 * stored at each node (FORMAT.md sec. 4). */
#include "bt_internal.h"

static void basis(const bti_seg *s, double val[2], double der[2]) {
  double t = s->t, t2 = t * t, t3 = t2 * t;
  val[0] = 2.0 * t3 - 3.0 * t2 + 1.0;
  val[1] = -2.0 * t3 + 3.0 * t2;
  der[0] = (t3 - 2.0 * t2 + t) * s->h;
  der[1] = (t3 - t2) * s->h;
}

double bti_pair_term(const bt_table *t, const bt_pair_view *p, uint32_t q, const bti_seg *si,
                     const bti_seg *sj) {
  double vi[2], di[2], vj[2], dj[2], sum = 0.0;
  uint32_t a, b;
  basis(si, vi, di);
  basis(sj, vj, dj);
  for (a = 0; a < 2; a++)
    for (b = 0; b < 2; b++) {
      const unsigned char *c =
          t->bytes + p->d_offset + bt_fmt_pair_node(q, p->n_i, p->n_j, si->k + a, sj->k + b);
      sum += vi[a] * vj[b] * bti_rd_f32(c) + di[a] * vj[b] * bti_rd_f32(c + 4) +
             vi[a] * dj[b] * bti_rd_f32(c + 8) + di[a] * dj[b] * bti_rd_f32(c + 12);
    }
  return sum;
}
