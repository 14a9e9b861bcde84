#include "attitude/windows.hpp"

#include <algorithm>
#include <cmath>

namespace boomtab::att {

SteadyFit steady_fit(const Prepared& p, size_t i0, size_t i1) {
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (size_t i = i0; i < i1; ++i) S += p.d->q[i].toRotationMatrix();
  S /= static_cast<double>(std::max<size_t>(1, i1 - i0));
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  SteadyFit f;
  f.m = svd.matrixV().col(0);
  f.H = svd.matrixU().col(0);
  if (f.m.dot(p.tf.ref) < 0) f.m = -f.m, f.H = -f.H;
  f.s2 = svd.singularValues()(0) > 0 ? svd.singularValues()(1) / svd.singularValues()(0) : 1;
  return f;
}

std::vector<Window> make_windows(const Prepared& p) {
  const AttData& d = *p.d;
  const double want = std::max(p.spin_period, 8 * p.median_dt);
  const double len = p.spin_period * std::ceil(want / p.spin_period - 1e-9);
  const int expected = static_cast<int>(len / p.median_dt);
  std::vector<Window> out;
  size_t i = 0;
  const double t_end = d.t.back();
  for (double t0 = d.t.front(); t0 <= t_end; t0 += len) {
    Window w;
    w.t0 = t0;
    w.t1 = t0 + len;
    w.i0 = i;
    while (i < p.n && d.t[i] < w.t1) ++i;
    w.i1 = i;
    if (w.n() >= std::max(6, expected / 2)) {
      const SteadyFit f = steady_fit(p, w.i0, w.i1);
      w.m = f.m;
      w.H = f.H;
      w.mu = p.tf.coords(f.m);
      w.usable = f.s2 < 0.5;
      for (size_t k = w.i0; k < w.i1 && w.usable; ++k) {
        const Eigen::Vector2d r = p.tf.coords(d.q[k].conjugate() * w.H) - w.mu;
        w.ss += r.cwiseProduct(r);
      }
    }
    out.push_back(w);
  }
  return out;
}

void score_windows(std::vector<Window>& ws, const Eigen::Vector2d& sigma, double z_threshold) {
  for (auto& w : ws) {
    if (!w.usable) continue;
    const double chi2 = w.ss(0) / (sigma(0) * sigma(0)) + w.ss(1) / (sigma(1) * sigma(1));
    const double nu = 2.0 * w.n() - 4;
    w.z = (chi2 - nu) / std::sqrt(2 * nu);
    w.nutating = w.z > z_threshold;
  }
}

Eigen::Vector2d noise_from_windows(const std::vector<Window>& ws) {
  std::vector<double> v0, v1;
  double nu_sum = 0;
  for (const auto& w : ws) {
    if (!w.usable) continue;
    const double nu = w.n() - 2.0;
    v0.push_back(w.ss(0) / nu);
    v1.push_back(w.ss(1) / nu);
    nu_sum += nu;
  }
  if (v0.empty()) return Eigen::Vector2d::Constant(NAN);
  const double nu = nu_sum / v0.size();
  // The 10th percentile, not the median: after an event the nutation can
  // outlast half the file (a long decay time), and a median would then
  // take nutation for noise and hide the nutation from the detector.  The
  // 10th percentile of chi2_nu / nu is about (1 - 2 / (9 nu) - 1.2816
  // sqrt(2 / (9 nu)))^3 (Wilson-Hilferty).
  const double c = 2 / (9 * nu);
  const double q_factor = std::pow(std::max(1 - c - 1.2816 * std::sqrt(c), 0.05), 3);
  auto q10 = [](std::vector<double>& v) {
    const size_t k = v.size() / 10;
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return v[k];
  };
  return Eigen::Vector2d(std::sqrt(q10(v0) / q_factor), std::sqrt(q10(v1) / q_factor));
}

}  // namespace boomtab::att
