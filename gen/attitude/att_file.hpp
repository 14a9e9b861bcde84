// `boomtab.att/1` attitude telemetry (formats README sec. 7): the reader,
// with every rule of the contract checked and each bad row reported as
// "<file>:<line>: <column>: <rule>", and the writer the simulator uses.
// Samples are held column-wise (a file may have millions of rows).
#pragma once
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace boomtab::att {

struct AttData {
  std::string source;
  bool iso_time = false;              // time column in ISO 8601 (else seconds)
  double epoch = 0;                   // absolute time of the first sample (s; since 1970 for ISO)
  std::vector<double> t;              // seconds since `epoch`, strictly increasing
  std::vector<Eigen::Quaterniond> q;  // unit, OCS -> inertial
  std::vector<int> line;              // 1-based source line of each sample
  // Optional columns; NaN where a row leaves the field empty.
  bool has_sigma = false, has_gyro = false, has_fuel = false;
  std::vector<double> sigma_arcsec;
  std::vector<Eigen::Vector3d> w;  // rad/s, OCS
  std::vector<double> fuel;
  // What the reader did.
  long sign_flips = 0;  // rows whose q is nearer minus the previous row's
  long normalised = 0;  // rows whose |q| was off 1 by more than 1e-12 (and at most 1e-6)
  std::vector<std::string> dropped;  // bad rows skipped (skip_bad_rows), one message each

  size_t size() const { return t.size(); }
};

struct AttReadOptions {
  bool skip_bad_rows = false;  // drop bad rows (reported in `dropped`) instead of failing
  size_t min_rows = 10;
};

// Throws InputError naming `source`, the line, the column and the rule.
// Header problems (missing, duplicate or unknown column; w_x without w_y
// ...) always fail; columns named `x-...` are ignored.
AttData read_att_text(const std::string& text, const std::string& source,
                      const AttReadOptions& opt = {});
AttData read_att_file(const std::string& path, const AttReadOptions& opt = {});

// One row for the writer; NaN leaves an optional field out.
struct AttRow {
  double t = 0;  // seconds (relative to the writer's epoch)
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w = Eigen::Vector3d::Constant(NAN);
  double sigma_arcsec = NAN, fuel = NAN;
};
struct AttWriteOptions {
  bool iso_time = false;  // write ISO 8601 tags: epoch + t
  double epoch = 0;       // s since 1970 (ISO) or added to t (seconds)
  bool gyro = false, sigma = false, fuel = false;
  std::vector<std::string> comment;  // written first, each prefixed "# "
};
std::string write_att_text(const std::vector<AttRow>& rows, const AttWriteOptions& opt);

}  // namespace boomtab::att
