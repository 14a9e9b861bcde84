// Compact pair grids (FORMAT.md sec. 4b): the interaction term D of two
// booms shortened at once, for the OCS tilt, in a low-rank separable form
//   D_q(X_i, X_j) ~ sum_k u_qk(X_i) v_qk(X_j),
// u and v cubic Hermite curves on the two booms' own single-break knots (so
// they kink where the single-break curves do, at the hardware boundaries).
// Fit: D sampled densely on a tensor of points, projected by least squares
// on the tensor Hermite basis, truncated by an SVD in the samples' metric
// (Eckart-Young), the rank the smallest that meets the tilt goal at every
// check point -- densely inside every cell and on both sides of every knot,
// hence of every part boundary.
#pragma once
#include <array>
#include <vector>

#include "model/solver.hpp"
#include "tables/budget.hpp"
#include "tables/table_image.hpp"

namespace boomtab {

using PairVec = std::array<double, PQ_COUNT>;

// Pair quantities (OCS tilt, CM, J) of a solved state.
PairVec pair_vec(const MassProps& mp);

// A solved state's CM (3) and inertia (xx, yy, zz, xy, xz, yz) into the nine
// values from `cmx` on: TQ_CMX..TQ_JYZ and PQ_CMX..PQ_JYZ keep that order.
void put_cm_inertia(const MassProps& mp, double* cmx);

// Model pair quantities with boom i at X = xi in mode mi and boom j at xj in
// mode mj (TM_* modes), every other boom intact.
PairVec pair_model(const Spacecraft& sc, double fuel, int i, int mi, double xi, int j, int mj,
                   double xj);

struct CompactPairOptions {
  int fit_per_interval = 3;     // fit samples per knot interval of each axis (knot included)
  int check_per_interval = 3;   // interior check points per knot interval of each axis
  int max_rank = 6;             // terms per quantity at most (<= BT_MAX_RANK)
  double tilt_goal_deg = 5e-4;  // goal of the whole two-boom tilt
  int threads = 0;              // model solves in parallel (0: one per core)
};

// A check point of a compact grid: where, and the model's OCS tilt there.
struct CompactCheck {
  double xi = 0, xj = 0, tx = 0, ty = 0;
};

struct CompactPairReport {
  double tilt_deg = 0;        // worst tilt error of the whole pair formula at the check points
  double xi_m = 0, xj_m = 0;  // where
  std::vector<double> rank_tilt_deg;  // that worst error at rank 0, 1, ... max_rank
  int solves = 0;
  std::vector<CompactCheck> checks;  // for the check of the written table through the library
};

// The compact grid of booms i < j in modes mi, mj, fitted against the model
// and checked with the table's own single-break sections `img.booms`.  The
// rank is the smallest whose worst check error is within a thousandth of
// the goal of the best rank's (beyond it the truncation no longer shows).
CompactPair build_compact_pair(const Spacecraft& sc, double fuel, const TableImage& img, int i,
                               int mi, int j, int mj, const CompactPairOptions& opt,
                               CompactPairReport* report);

// D_q of a compact grid at (xi, xj) (double precision, the stored data).
double compact_term(const CompactPair& p, const std::vector<double>& ki,
                    const std::vector<double>& kj, int q, double xi, double xj);

}  // namespace boomtab
