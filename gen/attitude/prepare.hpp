// First look at a telemetry file: sampling, gaps, the spin rate and a
// reference direction near the spin axis (the estimator's tangent frame).
#pragma once
#include <utility>
#include <vector>

#include "attitude/att_file.hpp"
#include "attitude/geometry.hpp"

namespace boomtab::att {

struct Prepared {
  const AttData* d = nullptr;
  size_t n = 0;
  double median_dt = 0;
  std::vector<size_t> gap_after;  // i: a gap between samples i and i + 1
  double spin = 0;                // rad/s, median over consecutive samples
  double spin_period = 0;         // s
  TangentFrame tf;                // about a direction near the spin axis
  bool sigma_given = false;       // every row has sigma_arcsec
  std::vector<double> sigma_rad;  // per row when given
  bool gyro_spin = false;         // the spin rate came from the gyro
  // Body-frame nutation rate the spacecraft model predicts at this spin,
  // rad/s (NAN: no spacecraft given); chooses among a nutation's aliases.
  double lambda_model = NAN;
};

// Spin rate from the relative rotation of consecutive samples, taken as a
// positive rotation about the axis nearer +Z (so Omega dt up to 2 pi is
// read right; the formats README: spin about +Z), or from the gyro when
// the file has one.  Sampling locked to the spin (every sample at the same
// spin phase, so the axis cannot be seen) shows later as windows without
// spread of the spin phase.
Prepared prepare(const AttData& d);

// A gap is a time step more than this many times the median.
constexpr double kGapFactor = 5.0;

}  // namespace boomtab::att
