// Out-of-vocabulary truths for the validation: effects real spacecraft can
// have that the diagnosis' vocabulary (formats README sec. 5) does not hold,
// so validate-diagnosis can check that a diagnosis notices what it was not
// told about. The list is open-ended on purpose: each entry is a name, its
// parameters (with typical scales) and the MPA it makes a row observe; a
// new one is one more entry in oov.cpp, and nothing in the diagnosis knows
// any of them.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "diagnose/obs.hpp"

namespace boomtab::diag {

struct OovEffect {
  std::string name;
  std::string what;                 // one line for reports
  std::vector<std::string> params;  // parameter names
  // Typical magnitudes: a random direction is drawn in them and scaled to
  // the target gap; 0 marks a shape parameter drawn uniformly in [0.3, 0.7]
  // (an epoch as a fraction of the time span).
  std::vector<double> scales;
  bool zero_sum = false;      // one parameter per tank (e1..eK), summing to zero
  bool body_lengths = false;  // scales are in units of the dry body's radius of gyration
  bool needs_time = false, needs_spin = false, needs_tanks = false;
  // The MPA observed for `row` (its state, time and spin) with parameters
  // p; `span` is the time span of the data set [t0, t1] (for epochs).
  std::function<Vector3d(const Spacecraft&, const ObsRow&, const std::vector<double>& p, double t0,
                         double t1)>
      predict;
};

const std::vector<OovEffect>& oov_effects();
const OovEffect& oov_effect(const std::string& name);  // throws InputError if unknown
bool oov_applicable(const OovEffect& e, const Spacecraft& sc);
// Parameter names and scales on this spacecraft (zero_sum: one per tank).
std::vector<std::string> oov_param_names(const OovEffect& e, const Spacecraft& sc);
std::vector<double> oov_param_scales(const OovEffect& e, const Spacecraft& sc);

}  // namespace boomtab::diag
