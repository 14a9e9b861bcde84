#include "attitude/locate_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "attitude/att_file.hpp"
#include "attitude/geometry.hpp"
#include "model/spacecraft.hpp"

namespace boomtab::att {

LocateInput locate_input(const Estimate& e) {
  if (e.events.empty() || e.segments.size() < 2) {
    // What an undetected break can still be: one whose MPA shift is below
    // the step scan's limit, 5 sigma of the shift between two halves of
    // the file (each half's sigma sqrt 2 times the whole file's, so the
    // shift's is 2 sigma per axis).  Stated, not located: break location
    // from a shift of zero would need the detection probability of every
    // candidate, which bt_locate does not model.
    double s = 0;
    for (const auto& g : e.segments)
      s = std::max({s, g.sigma_random_deg[0], g.sigma_random_deg[1]});
    char b[96];
    std::snprintf(b, sizeof b, "%.2g deg", 10 * s);
    throw InputError(e.source +
                     ": no event (MPA jump) in the telemetry, so there is no break to locate: "
                     "any break in it moved the MPA by less than about " +
                     b +
                     " (5 sigma of a shift between the file's halves), which leaves the boom "
                     "tips and no break consistent; `boomtab attitude --att` shows the segments "
                     "and any nutation without an MPA change");
  }
  LocateInput in;
  in.before = e.segments[0].mpa;
  in.fuel = e.segments[0].fuel;
  double s2 = 0;
  for (size_t k = 1; k < e.segments.size(); ++k) {
    in.after.push_back(e.segments[k].mpa);
    in.event_time_s.push_back(e.events[k - 1].time_s);
    for (int a = 0; a < 2; ++a)
      s2 = std::max(s2,
                    0.5 * (e.segments[0].sigma_random_deg[a] * e.segments[0].sigma_random_deg[a] +
                           e.segments[k].sigma_random_deg[a] * e.segments[k].sigma_random_deg[a]));
  }
  in.sigma_deg = std::sqrt(s2);
  return in;
}

LocateInput locate_input_from_file(const std::string& path, const EstimateOptions& opt,
                                   Estimate* est) {
  const AttData d = read_att_file(path);
  Estimate e = estimate_attitude(d, opt);
  LocateInput in = locate_input(e);
  if (est) *est = std::move(e);
  return in;
}

std::string vec_text(const Eigen::Vector3d& v) {
  char b[128];
  std::snprintf(b, sizeof b, "%.17g,%.17g,%.17g", v.x(), v.y(), v.z());
  return b;
}

}  // namespace boomtab::att
