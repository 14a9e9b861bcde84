// Structure tests: are the final model's residuals a smooth function of a
// regime axis? Each test is a score test on the linear model at the final
// fit: the chi2 that a family of functions (Legendre polynomials of fuel,
// time or spin rate in both tangent directions; the boom state; each boom's
// cut location; the model's own columns times fuel, time or the boom state)
// would remove once the model refits with them. On noise each is chi2 with
// the family's rank exactly (the families are projected off the model's
// columns), so the residual's structure, not its size, is what is tested:
// a remainder a vocabulary effect leaves in a few smooth directions is
// found even where the total chi2 cannot tell it from noise.
//
// The tests overlap, so the smallest p is corrected for their number by
// simulation (Westfall-Young): the same statistics on simulated noise,
// drawn directly in the families' coordinates (their covariance is known),
// so the cost does not depend on the number of rows. The families are
// generic axes of every spacecraft and data set, not a list of
// out-of-vocabulary effects.
#pragma once
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "diagnose/linear.hpp"

namespace boomtab::diag {

struct StructureInput {
  const FitData* d = nullptr;
  const Linearization* L = nullptr;  // at the final model
  const LinFit* fit = nullptr;       // the final model on L
  std::vector<double> t, spin;
  std::vector<bool> has_time, has_spin;
  int simulations = 4000;
  unsigned long long seed = 0x5eedf00dULL;  // fixed: a diagnosis is reproducible
};

StructureScan structure_scan(const StructureInput& in);

}  // namespace boomtab::diag
