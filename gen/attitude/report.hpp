// Writers for an attitude Estimate: JSON (`boomtab.attitude/1`), a text
// report for the operator, and boomtab.obs/1 rows (one per segment whose
// boom state is known) that `boomtab diagnose` reads unchanged.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "attitude/estimate.hpp"
#include "model/solver.hpp"

namespace boomtab::att {

nlohmann::json estimate_json(const Estimate& e);
std::string estimate_text(const Estimate& e);

// Time tag of t (s since the epoch) as the file wrote its times.
std::string time_tag(const Estimate& e, double t);

// The boom state of each segment: segment 0 has `first`; after each event
// k the state is `after[k]` when given.  Segments without a known state
// get no row (listed in `skipped`).  `fuel` (NaN: from the file's
// fuel_fraction column) fills fuel_fraction.
struct ObsRowsOptions {
  std::string id_prefix = "att";
  double fuel = NAN;
  State first;
  std::vector<State> after;
};
std::string obs_rows_text(const Estimate& e, size_t n_booms, const ObsRowsOptions& o,
                          std::vector<std::string>* skipped);

// One scalar 1-sigma per transverse axis for an obs row: the square root
// of the larger eigenvalue of the segment's total covariance (random part
// plus the alignment floor), deg: conservative in every direction.
double obs_sigma_deg(const Segment& s, double alignment_sigma_deg);

}  // namespace boomtab::att
