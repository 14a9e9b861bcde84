// The paper's Figure 7 from the full model: net MPA change PHI and its slope
// along one boom, and the Eq. 35 break-location uncertainty.
#pragma once
#include <vector>

#include "model/solver.hpp"

namespace boomtab {

struct SweepRow {
  double x_m, f_b, phi1_deg, phi2_deg, Phi_deg, dPhi_dx_deg_per_m, dx_3sigma_m;
};

// n points evenly over [0, L] of boom `boom` (0-based), severed or
// undeployed; MPA 3-sigma `sigma3_deg` per observation, Delta PHI = 2x that.
std::vector<SweepRow> sweep_boom(const Spacecraft& sc, int boom, double fuel, int n,
                                 double sigma3_deg, BoomMode mode = BoomMode::Severed);

}  // namespace boomtab
