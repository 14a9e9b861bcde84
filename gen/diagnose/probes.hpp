// States one could observe next, and where a fitted correction is known:
// a grid of fuel fractions (0.05 to 0.95) times the boom states of the data,
// intact, each boom cut half way along each of its parts, each pair of
// booms and all booms cut a tenth of the way along their innermost part (positions
// from each boom's own parts). The model is linearised at the final fit there,
// so the design of further observations (next_obs.hpp) and the domain of
// validity (domain.hpp) cost a few solves per probe, not a fit.
//
// A plan asks for rows in a 0.1-wide fuel band, and rows drawn across the band
// see a model that changes along it (most near empty tanks). With `band_nodes`
// each probe also carries the band's 3-point Gauss-Legendre nodes (its centre
// and centre +- 0.05 sqrt(3/5)), so the design integrates over the band
// instead of trusting its centre.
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
  // Rows of the linearisation standing for the probe's fuel band, and their
  // weights (summing to 1): the Gauss nodes, or the centre alone.
  std::vector<size_t> nodes;
  std::vector<double> weights;
};

struct ProbeSet {
  std::vector<Probe> probes;       // row i of L is probe i's centre; band nodes follow
  std::unique_ptr<FitData> data;   // probe states; "observed" = the final model's MPA
  Linearization L;                 // at the final model, columns of `effects`
  std::vector<double> change_deg;  // final against nominal MPA at each probe
  int unsolved = 0;                // probe states either model could not solve (left out)
  int unsolved_nodes = 0;  // band nodes the final model could not solve (probe at its centre)
};

// The data's domain (fuel range, boom states, time span).
Domain observed_domain(const Spacecraft& sc, const ObsSet& obs);

// `effects`: the columns needed (final model and its alternatives).
ProbeSet make_probes(const FitData& d, const Domain& dom, const Point& final_point,
                     const std::vector<std::string>& effects, double floor_rad,
                     bool band_nodes = false);

}  // namespace boomtab::diag
