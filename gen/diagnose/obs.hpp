// `boomtab.obs/1` observation files (formats README sec. 4): reader with
// file + line + rule errors, and writer. Also reads the state files of
// `synth --states` (the same columns without mpa_* and sigma_deg).
#pragma once
#include <string>
#include <vector>

#include "diagnose/effects.hpp"

namespace boomtab::diag {

struct ObsRow {
  std::string id;
  int line = 0;  // 1-based line in the source file
  ObsState state;
  Vector3d mpa = Vector3d::UnitZ();
  double sigma_deg = 0;
  bool has_spin = false;
  double spin_rate_rpm = 0;
  std::string time;
};

struct ObsSet {
  std::string source;
  std::vector<ObsRow> rows;
  std::vector<std::string> dropped;  // one message per row dropped by skip_bad_rows
  bool has_time = false, has_spin = false, has_undeployed = false;
};

struct ReadOptions {
  bool require_mpa = true;     // false: a state file (synth --states)
  bool skip_bad_rows = false;  // drop bad rows (reported in `dropped`) instead of failing
};

// Throws InputError naming `source`, the line and the rule. Header problems
// (missing, duplicate or unknown column, boom count mismatch) always fail.
ObsSet read_obs_text(const std::string& text, const std::string& source, size_t n_booms,
                     const ReadOptions& opt = {});
ObsSet read_obs_file(const std::string& path, size_t n_booms, const ReadOptions& opt = {});

// Full-precision text; `comment` lines are written first, each prefixed "# ".
std::string write_obs_text(const std::vector<ObsRow>& rows, size_t n_booms,
                           const std::vector<std::string>& comment = {}, bool with_mpa = true);

}  // namespace boomtab::diag
