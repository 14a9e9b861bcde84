// States one could observe next, and where a fitted correction is known:
// a grid of fuel fractions (0.05 to 0.95) times the boom states of the data,
// intact, each boom cut half way along each of its parts, each pair of
// booms and all booms cut a tenth of the way along their innermost part (positions
// from each boom's own parts). The model is linearised at the final fit there,
// so the design of further observations (next_obs.hpp) and the domain of
// validity (domain.hpp) cost a few solves per probe, not a fit.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "diagnose/linear.hpp"

namespace boomtab::diag {

struct Probe {
  ObsState state;
  std::string label;      // state class
  bool observed = false;  // inside the data's fuel range and among its boom states
};

struct ProbeSet {
  std::vector<Probe> probes;
  std::unique_ptr<FitData> data;   // probe states; "observed" = the final model's MPA
  Linearization L;                 // at the final model, columns of `effects`
  std::vector<double> change_deg;  // final against nominal MPA at each probe
  int unsolved = 0;                // probe states either model could not solve (left out)
};

// The data's domain (fuel range, boom states, time span).
Domain observed_domain(const Spacecraft& sc, const ObsSet& obs);

// `effects`: the columns needed (final model and its alternatives).
ProbeSet make_probes(const FitData& d, const Domain& dom, const Point& final_point,
                     const std::vector<std::string>& effects, double floor_rad);

}  // namespace boomtab::diag
