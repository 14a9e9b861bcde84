// From a telemetry file to break location: the MPAs before and after the
// file's event(s) and the sigma `boomtab locate` / bt_locate take.
//
// bt_locate uses 2 sigma^2 per axis for the shift between two observations.
// The star tracker's alignment error is common to both MPAs of one file and
// cancels in the shift, so the sigma handed on is the random parts only:
// sigma^2 = max over the two transverse axes of (sigma_before^2 +
// sigma_after^2) / 2 (conservative in the other axis).  Several events give
// a sequence (after the first, after the second).
//
// No event seen.  The answer is then the located set of "no detectable MPA
// shift": the observed shift is zero, before = after = the one segment's
// MPA.  Its sigma is that of a shift the file could have hidden: a break at
// an unknown time splits the segment in two, and the split that measures a
// shift best, at the halves, gives each side sqrt 2 times the whole
// segment's random sigma (a shift sigma of 2 sigma per axis; the step scan
// asks 5 of those, chi^2 > 25, to call it an event).  bt_locate then gives
// every break consistent with that zero (the tip hardware, short cuts) and
// no break, with their probabilities.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "attitude/estimate.hpp"

namespace boomtab::att {

struct LocateInput {
  Eigen::Vector3d before = Eigen::Vector3d::UnitZ();
  std::vector<Eigen::Vector3d> after;  // one per event, in order
  double sigma_deg = 0;                // per axis per observation (see above)
  double fuel = NAN;                   // mean of the file's fuel_fraction before the first event
  std::vector<double> event_time_s;
  bool event_seen = true;  // false: no event, after[0] = before (see above)
  std::string note;        // for the user when no event was seen
};

// Throws InputError naming the file when it holds no segment.
LocateInput locate_input(const Estimate& e);

// Reads and estimates `path` and returns its locate input; `what` names
// the caller in messages.  Also returns the estimate when `est` is given.
LocateInput locate_input_from_file(const std::string& path, const EstimateOptions& opt,
                                   Estimate* est = nullptr);

// "x,y,z" at full precision, as `locate --before/--after` read them.
std::string vec_text(const Eigen::Vector3d& v);

}  // namespace boomtab::att
