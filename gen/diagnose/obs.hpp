// `boomtab.obs/1` observation files (formats README sec. 4): reader with
// file + line + column + rule errors, and writer. Also reads the state files
// of `synth --states` (the same columns without mpa_* and sigma_deg).
//
// Beyond the formats README (documented in the project README's format
// notes): a UTF-8 byte-order mark is skipped; a comment line
// `# spacecraft_hash: 0x<1-16 hex digits>` declares the spacecraft the
// observations belong to (at most once); `time` is a number or ISO 8601
// (date, optional time, optional Z or +hh:mm), all rows of a file alike.
#pragma once
#include <cstdint>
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
  std::string time;  // as written ("" when the row has none)
  double t = 0;      // `time` as a number: seconds since 1970 for ISO 8601 (valid if !time.empty())
};

struct ObsSet {
  std::string source;
  std::vector<ObsRow> rows;
  std::vector<std::string> dropped;  // one message per row dropped by skip_bad_rows
  bool has_time = false, has_spin = false, has_undeployed = false;
  bool time_iso = false;  // the time tags are ISO 8601 (else numbers)
  bool declares_hash = false;
  uint64_t declared_hash = 0;
  int hash_line = 0;
};

struct ReadOptions {
  bool require_mpa = true;     // false: a state file (synth --states)
  bool skip_bad_rows = false;  // drop bad rows (reported in `dropped`) instead of failing
  // When set, a `# spacecraft_hash:` line that differs is an error naming
  // the file, the line and both spacecraft.
  bool check_hash = false;
  uint64_t expect_hash = 0;
  std::string expect_name;
};

// Throws InputError naming `source`, the line (and column for a field) and
// the rule. Header problems (missing, duplicate or unknown column, boom
// count mismatch) always fail.
ObsSet read_obs_text(const std::string& text, const std::string& source, size_t n_booms,
                     const ReadOptions& opt = {});
// Bounded read (io/files.hpp: regular files only, at most kMaxObsBytes).
ObsSet read_obs_file(const std::string& path, size_t n_booms, const ReadOptions& opt = {});
constexpr std::uint64_t kMaxObsBytes = 512ull << 20;

// Full-precision text; `comment` lines are written first, each prefixed "# ".
std::string write_obs_text(const std::vector<ObsRow>& rows, size_t n_booms,
                           const std::vector<std::string>& comment = {}, bool with_mpa = true);

// The declaration line the reader understands ("spacecraft_hash: 0x...").
std::string hash_comment(uint64_t hash);
std::string hex_hash(uint64_t hash);  // "0x" and 16 hex digits

// A time tag as a number: a decimal number as is, ISO 8601 as seconds since
// 1970-01-01T00:00:00Z. False if it is neither.
bool parse_time_tag(const std::string& s, double* t, bool* iso);

}  // namespace boomtab::diag
