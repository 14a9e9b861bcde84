/* The result of an evaluation from the tabulated quantities: the MPA from
 * the tabulated OCS tilt, the principal moments of the tensor and the
 * principal frame about that MPA (lib/eigen3_mpa.c), the phi angles.  One function for bt_eval and
 * bt_eval_fuel, in its own frame (the eigen-solve's locals never sit beside the curve look-ups').
 */
#include <math.h>

#include "bt_internal.h"

int bti_result_from(const double v[BT_PQ_COUNT], const bt_boom_view *ref, uint32_t n_shortened,
                    bt_eval_result *out) {
  const double tx = v[BT_PQ_TX], ty = v[BT_PQ_TY];
  /* one division: m = (tx, ty, 1) / |(tx, ty, 1)| */
  const double in = 1.0 / sqrt(tx * tx + ty * ty + 1.0);
  double(*J)[3];
  int i;
  /* The tilt: finite and not so large that its square overflows.  The CM:
   * a fuel interpolation weights its tables by up to about 2 in size, and
   * a pair adds three boom values, so CM values near the float64 limit can
   * overflow although every table value is finite. */
  if (!bti_finite(in) || in == 0.0 || !bti_finite(v[BT_PQ_CMX]) || !bti_finite(v[BT_PQ_CMY]) ||
      !bti_finite(v[BT_PQ_CMZ]))
    return BT_E_DEGENERATE;
  /* the tensor straight into the caller's result, where the solver reads
   * it: no copy on the stack */
  J = out->inertia;
  J[0][0] = v[BT_PQ_JXX];
  J[1][1] = v[BT_PQ_JYY];
  J[2][2] = v[BT_PQ_JZZ];
  J[0][1] = J[1][0] = v[BT_PQ_JXY];
  J[0][2] = J[2][0] = v[BT_PQ_JXZ];
  J[1][2] = J[2][1] = v[BT_PQ_JYZ];
  out->mpa[0] = tx * in;
  out->mpa[1] = ty * in;
  out->mpa[2] = in;
  for (i = 0; i < 3; i++) out->cm_m[i] = v[BT_PQ_CMX + i];
  /* atan(m . u / m_z) = atan(tilt . u); before the principal solver, whose
   * chain of roots is the longest here, so that the two overlap */
  out->phi1_deg = BTI_DEG_PER_RAD * atan(tx * ref->u[0] + ty * ref->u[1]);
  out->phi2_deg = BTI_DEG_PER_RAD * atan(tx * ref->v[0] + ty * ref->v[1]);
  out->n_shortened = n_shortened;
  return bti_principal_from_mpa(v, (const double(*)[3])J, out->mpa, out->principal_moments,
                                out->principal_axes);
}
