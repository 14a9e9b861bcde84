// `boomtab locate` as a computation: the library's single-boom answer
// (bt_locate), the consistency of the shift with each candidate boom
// (consistency.hpp), and -- asked for, for a sequence, or when no single
// boom explains the shift -- the two-boom estimate: on tables with pair
// sections the library's (bt_locate_pair) for one observation and the
// generator's search on the library's tilts for a sequence, else the full
// model's (two_boom.hpp); with everything the answer rests on (provenance: the
// spacecraft, the tables, the fuel used and where it came from, the noise,
// the tool version).  Writers for JSON and text sit beside it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "boomtab.h"
#include "locate/consistency.hpp"
#include "locate/table_set.hpp"
#include "locate/two_boom.hpp"

namespace boomtab {

struct LocateRequest {
  Vector3d before = Vector3d::UnitZ();
  std::vector<Vector3d> after;               // one event, or a sequence of two
  double sigma_rad = 1.7453292519943295e-5;  // MPA 1-sigma per transverse axis per observation
  double model_sigma_rad = -1;               // < 0: the tables' tilt budget
  double fuel = NAN;                         // NaN: the one table's (an error for several)
  double fuel_sigma = 0, prior_no_break = 0.5, prior_two_boom = 0.05;
  double min_probability = 1e-4;  // candidates and pairs listed above this (the best always)
  bool two_boom = false;          // estimate two booms at once too
  int pair_i = -1, pair_j = -1;   // 0-based: only this pair (implies two_boom)
  std::string spacecraft_file;    // as given (empty: none given)
};

struct LocateResult {
  LocateRequest req;
  // Provenance.
  std::string tool_version, library_version, spacecraft_name;
  uint64_t spacecraft_hash = 0;
  std::vector<std::string> table_files;
  std::vector<double> table_fuels;
  double fuel = 0, fuel_sigma = 0;  // used (fuel_sigma 0 with one table: no slope)
  std::string fuel_source;          // "--fuel" or "the one table's"
  double model_sigma_rad = 0;
  // Single boom.
  int status = BT_OK;  // BT_OK or BT_E_NO_FIT
  bt_locate_result single{};
  std::vector<ShiftCheck> checks;  // per candidate of `single`, same order
  bool consistent = true;          // the most probable candidate explains the shift
  // Two booms.
  bool two_boom_run = false, sequence = false;
  std::string two_boom_reason;  // why it ran (or why it could not)
  std::string two_boom_source;  // "library (...)", "library tilts (...)" or "full model"
  std::vector<PairResult> pairs;
  double two_boom_probability = NAN;  // one observation: two booms against the rest
  std::vector<std::string> warnings;
};

// `sc`: the spacecraft for the two-boom model (nullptr: none available);
// when given it must be the tables' (checked).  Throws InputError naming
// the option for bad input.
LocateResult run_locate(const Loaded& L, const Spacecraft* sc, const LocateRequest& req);

nlohmann::json locate_json(const LocateResult& r);
std::string locate_text(const LocateResult& r);

}  // namespace boomtab
