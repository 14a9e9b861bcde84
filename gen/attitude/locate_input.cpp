#include "attitude/locate_input.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "attitude/att_file.hpp"
#include "attitude/geometry.hpp"
#include "model/spacecraft.hpp"

namespace boomtab::att {

namespace {

// The located set of "no detectable MPA shift" (locate_input.hpp).
LocateInput no_event_input(const Estimate& e) {
  const Segment& g = e.segments[0];
  LocateInput in;
  in.event_seen = false;
  in.before = g.mpa;
  in.after.push_back(g.mpa);
  in.fuel = g.fuel;
  in.sigma_deg = std::sqrt(2.0) * std::max(g.sigma_random_deg[0], g.sigma_random_deg[1]);
  char b[320];
  std::snprintf(b, sizeof b,
                "no event (MPA jump) seen in the telemetry: any break in it moved the MPA by less "
                "than about %.2g deg (5 sigma of a shift between the file's halves); located as "
                "an observed shift of 0 with %.3g deg per axis per observation",
                10 * in.sigma_deg / std::sqrt(2.0), in.sigma_deg);
  in.note = e.source + ": " + b;
  return in;
}

}  // namespace

LocateInput locate_input(const Estimate& e) {
  if (e.segments.empty()) throw InputError(e.source + ": no segment to locate a break from");
  if (e.events.empty() || e.segments.size() < 2) return no_event_input(e);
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
