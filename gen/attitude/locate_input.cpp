#include "attitude/locate_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "attitude/att_file.hpp"
#include "attitude/geometry.hpp"
#include "model/spacecraft.hpp"

namespace boomtab::att {

LocateInput locate_input(const Estimate& e) {
  if (e.events.empty() || e.segments.size() < 2)
    throw InputError(e.source +
                     ": no event (MPA jump) in the telemetry, so there is no break to locate; "
                     "`boomtab attitude --att` shows the segments and any nutation without an MPA "
                     "change");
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
