#include "attitude/prepare.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "locate/monte_carlo.hpp"
#include "model/spacecraft.hpp"

namespace boomtab::att {

namespace {}  // namespace

Prepared prepare(const AttData& d) {
  Prepared p;
  p.d = &d;
  p.n = d.size();
  std::vector<double> dt(p.n - 1);
  for (size_t i = 0; i + 1 < p.n; ++i) dt[i] = d.t[i + 1] - d.t[i];
  p.median_dt = median(dt);
  for (size_t i = 0; i + 1 < p.n; ++i)
    if (dt[i] > kGapFactor * p.median_dt) p.gap_after.push_back(i);

  // Consecutive relative rotations (body frame): axis and rate.
  std::vector<double> rate, ax, ay, az;
  rate.reserve(p.n);
  for (size_t i = 0; i + 1 < p.n; ++i) {
    if (dt[i] > kGapFactor * p.median_dt) continue;
    const Quaterniond r = d.q[i].conjugate() * d.q[i + 1];
    Eigen::Vector3d v = r.vec();
    double w = r.w();
    if (w < 0) v = -v, w = -w;
    const double s = v.norm();
    if (s < 1e-15) continue;
    double angle = 2 * std::atan2(s, w);
    Eigen::Vector3d axis = v / s;
    if (axis.z() < 0) axis = -axis, angle = 2 * kPi - angle;
    rate.push_back(angle / dt[i]);
    ax.push_back(axis.x());
    ay.push_back(axis.y());
    az.push_back(axis.z());
  }
  if (rate.size() < 5)
    throw InputError(d.source + ": fewer than 5 pairs of consecutive samples outside gaps");
  p.spin = median(rate);
  if (d.has_gyro) {
    std::vector<double> g;
    for (const auto& w : d.w)
      if (!std::isnan(w.x())) g.push_back(w.norm());
    if (g.size() >= 5) {
      p.spin = median(g);
      p.gyro_spin = true;
    }
  }
  if (!(p.spin > 0))
    throw InputError(d.source +
                     ": the attitude does not turn between samples: no spin to "
                     "find the axis of");
  p.spin_period = 2 * kPi / p.spin;
  p.tf = TangentFrame(Eigen::Vector3d(median(ax), median(ay), median(az)));
  if (d.has_sigma) {
    p.sigma_given = true;
    p.sigma_rad.resize(p.n);
    for (size_t i = 0; i < p.n; ++i) {
      if (std::isnan(d.sigma_arcsec[i])) p.sigma_given = false;
      p.sigma_rad[i] = d.sigma_arcsec[i] / kArcsecPerRad;
    }
    if (!p.sigma_given) p.sigma_rad.clear();
  }
  return p;
}

}  // namespace boomtab::att
