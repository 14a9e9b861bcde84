// TableImage: everything a boomtab table holds, in memory, before it is
// serialised (gen/tables/table_write.cpp) to the binary format of
// tables/FORMAT.md that the C library (lib/) reads. The generator fills it
// from fitted curves; nothing here knows about the physics model.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace boomtab {

// Quantities tabulated per boom and mode, as functions of the break location
// X in [0, L] (metres from the attachment). Order is part of the format.
enum TableQuantity : int {
  TQ_TAU1 = 0,  // tan(phi1) of the MPA about this boom (formats README sec. 3)
  TQ_TAU2,      // tan(phi2) of the MPA about this boom
  TQ_PHI,       // net MPA change from the intact state, rad (monotone)
  TQ_CMX,
  TQ_CMY,
  TQ_CMZ,  // spacecraft CM, m, OCS
  TQ_JXX,
  TQ_JYY,
  TQ_JZZ,
  TQ_JXY,
  TQ_JXZ,
  TQ_JYZ,  // inertia about CM, kg m^2
  TQ_COUNT
};

// Cubic Hermite curve on the boom's knot vector: value and dy/dX at each knot.
struct HermiteCurve {
  std::vector<double> y, dy;
  // +1: non-decreasing in X by construction, -1: non-increasing, 0: free.
  int monotone = 0;
};

struct ModeCurves {
  std::array<HermiteCurve, TQ_COUNT> q;
};

enum TableMode : int { TM_SEVERED = 0, TM_UNDEPLOYED = 1, TM_COUNT = 2 };

struct BoomSection {
  double length_m = 0;
  std::array<double, 3> attachment_m{};  // OCS, for the tilt frame u, v
  std::vector<double> part_ends_m;       // part boundaries (excluding 0), ascending
  std::vector<double> knots_m;           // strictly increasing, knots_m.front() = 0, back() = L
  std::array<ModeCurves, TM_COUNT> mode;
};

// Two booms shortened at once: the interaction term on a tensor grid,
//   q(Xi, Xj) = q_i(Xi) + q_j(Xj) - q_intact + D(Xi, Xj),
// with D stored as bicubic Hermite data (value, d/dXi, d/dXj, d2/dXidXj).
// Pair quantities: tilt in OCS (tx = mx/mz, ty = my/mz), CM (3), inertia (6).
enum PairQuantity : int {
  PQ_TX = 0,
  PQ_TY,
  PQ_CMX,
  PQ_CMY,
  PQ_CMZ,
  PQ_JXX,
  PQ_JYY,
  PQ_JZZ,
  PQ_JXY,
  PQ_JXZ,
  PQ_JYZ,
  PQ_COUNT
};

struct PairGrid {
  int boom_i = 0, boom_j = 1;  // 0-based, boom_i < boom_j
  int mode_i = TM_SEVERED, mode_j = TM_SEVERED;
  std::vector<double> xi_m, xj_m;  // grid nodes, strictly increasing, cover [0, L]
  // [quantity][4 * (a * xj_m.size() + b) + c], c = value, d/dXi, d/dXj, d2/dXidXj
  std::array<std::vector<double>, PQ_COUNT> d;
};

// Two booms shortened at once, compact (FORMAT.md sec. 4b): the tilt part
// of the interaction term only, D_q(Xi, Xj) = sum_k u_qk(Xi) v_qk(Xj) for
// q = TX, TY, each u a cubic Hermite curve (value, d/dX) on boom i's
// single-break knots and each v one on boom j's.
struct CompactTerm {
  std::vector<double> u, du;  // at boom i's knots
  std::vector<double> v, dv;  // at boom j's knots
};

struct CompactPair {
  int boom_i = 0, boom_j = 1;  // 0-based, boom_i < boom_j
  int mode_i = TM_SEVERED, mode_j = TM_SEVERED;
  std::array<std::vector<CompactTerm>, 2> q;  // [TX / TY][term]; both hold `rank` terms
  int rank() const { return static_cast<int>(q[0].size()); }
};

struct ErrorBudget {
  double tilt_deg = 0;       // max |phi_table - phi_model| over dense samples
  double cm_m = 0;           // max CM error
  double inertia_rel = 0;    // max |dJ| / max|J|
  double pair_tilt_deg = 0;  // pair section, 0 when absent
  uint32_t samples = 0;      // dense samples checked
};

struct TableImage {
  std::string spacecraft_name;
  uint64_t spacecraft_hash = 0;
  double fuel_fraction = 0;
  std::string generator_version;
  ErrorBudget budget;
  // The intact state (all booms whole) at this fuel state.
  std::array<double, 3> intact_cm_m{};
  std::array<double, 6> intact_inertia{};  // xx yy zz xy xz yz
  std::array<double, 2> intact_tilt{};     // tx, ty (OCS)
  double total_mass_kg = 0;                // intact
  std::vector<BoomSection> booms;
  std::vector<PairGrid> pairs;             // optional section
  std::vector<CompactPair> compact_pairs;  // optional section (format 1.1)
};

}  // namespace boomtab
