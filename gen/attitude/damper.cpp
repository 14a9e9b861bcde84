#include "attitude/damper.hpp"

#include <cmath>
#include <complex>
#include <stdexcept>

namespace boomtab::att {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

struct Principal3 {
  Eigen::Vector3d moments;  // ascending
  Eigen::Matrix3d axes;     // columns
};

Principal3 principal3(const Eigen::Matrix3d& I) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  return {es.eigenvalues(), es.eigenvectors()};
}

// Eigenvalues of E^-1 A (header comment) for damper d.
Eigen::VectorXcd linear_eigenvalues(const Eigen::Matrix3d& I, const Damper& d, double spin,
                                    const Eigen::Vector3d& a, double C) {
  const Eigen::Vector3d& n = d.axis;
  Eigen::Matrix4d E = Eigen::Matrix4d::Zero(), A = Eigen::Matrix4d::Zero();
  E.topLeftCorner<3, 3>() = I - d.inertia * n * n.transpose();
  E.block<1, 3>(3, 0) = n.transpose();
  E(3, 3) = 1;
  A.topLeftCorner<3, 3>() = spin * skew(a) * (C * Eigen::Matrix3d::Identity() - I);
  A.block<3, 1>(0, 3) = -spin * d.inertia * a.cross(n) + d.c * n;
  A(3, 3) = d.inertia > 0 ? -d.c / d.inertia : 0;
  Eigen::EigenSolver<Eigen::Matrix4d> es(E.inverse() * A, false);
  return es.eigenvalues();
}

// Decay rate of the nutation pair (the complex eigenvalues), 1/s.
double nutation_rate(const Eigen::Matrix3d& I, const Damper& d, double spin,
                     const Eigen::Vector3d& a, double C, double* freq = nullptr,
                     double* damper_rate = nullptr) {
  const Eigen::VectorXcd ev = linear_eigenvalues(I, d, spin, a, C);
  double best_im = 0, rate = 0, drate = 0;
  for (int k = 0; k < 4; ++k) {
    const std::complex<double> z = ev(k);
    if (std::abs(z.imag()) > best_im) {
      best_im = std::abs(z.imag());
      rate = -z.real();
    } else if (std::abs(z.imag()) <= 1e-12 * spin && -z.real() > drate) {
      drate = -z.real();
    }
  }
  if (freq) *freq = best_im;
  if (damper_rate) *damper_rate = drate;
  return rate;
}

}  // namespace

Modes linear_modes(const Eigen::Matrix3d& I, const Damper& d, double spin) {
  const Principal3 p = principal3(I);
  Modes m;
  m.mpa = p.axes.col(2);
  if (m.mpa.z() < 0) m.mpa = -m.mpa;
  const double C = p.moments(2);
  m.tau_s = 1.0 / nutation_rate(I, d, spin, m.mpa, C, &m.nutation_rad_s, &m.damper_rate_1_s);
  Damper none = d;
  none.c = 0;
  none.inertia = 0;
  nutation_rate(I, none, spin, m.mpa, C, &m.undamped_rad_s);
  return m;
}

Damper design_damper(const Eigen::Matrix3d& I, double spin, double tau_s) {
  if (!(tau_s > 0) || !std::isfinite(tau_s))
    throw std::invalid_argument("damper: the nutation time constant must be positive and finite");
  const Principal3 p = principal3(I);
  Eigen::Vector3d a = p.axes.col(2);
  if (a.z() < 0) a = -a;
  const double C = p.moments(2), Amin = p.moments(0);
  Damper d;
  d.axis = (p.axes.col(0) + p.axes.col(1)).normalized();
  double lambda0 = 0;
  {
    Damper none;
    none.axis = d.axis;
    nutation_rate(I, none, spin, a, C, &lambda0);
  }
  if (!(lambda0 > 0)) throw std::invalid_argument("damper: the body has no nutation mode");
  const double target = 1.0 / tau_s;
  // Best rate over c for rotor inertia J: golden section on ln c.
  auto best = [&](double J, double* c_opt) {
    Damper t = d;
    t.inertia = J;
    auto rate = [&](double lc) {
      t.c = std::exp(lc);
      return nutation_rate(I, t, spin, a, C);
    };
    double lo = std::log(J * lambda0 * 1e-3), hi = std::log(J * lambda0 * 1e3);
    const double g = 0.5 * (std::sqrt(5.0) - 1);
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = rate(x1), f2 = rate(x2);
    for (int it = 0; it < 80; ++it) {
      if (f1 > f2) {
        hi = x2, x2 = x1, f2 = f1, x1 = hi - g * (hi - lo), f1 = rate(x1);
      } else {
        lo = x1, x1 = x2, f1 = f2, x2 = lo + g * (hi - lo), f2 = rate(x2);
      }
    }
    *c_opt = std::exp(0.5 * (lo + hi));
    return std::max(f1, f2);
  };
  // The best rate grows about linearly with J for a small rotor.
  double J = 0.01 * Amin, c_opt = 0;
  for (int it = 0; it < 30; ++it) {
    const double r = best(J, &c_opt);
    const double want = 4 * target;
    if (std::abs(r / want - 1) < 1e-6) break;
    J = std::min(J * want / r, 0.2 * Amin);
    if (J == 0.2 * Amin && best(J, &c_opt) < 1.01 * target)
      throw std::invalid_argument(
          "damper: a nutation time constant of " + std::to_string(tau_s) +
          " s is shorter than a rotor of a fifth of the smallest moment can give");
  }
  d.inertia = J;
  // Root of rate(c) = target on the stiff side (c > c_opt): bisection on ln c.
  auto rate_at = [&](double lc) {
    Damper t = d;
    t.c = std::exp(lc);
    return nutation_rate(I, t, spin, a, C);
  };
  double lo = std::log(c_opt), hi = lo + 1;
  for (int it = 0; it < 200 && rate_at(hi) > target; ++it) hi += 1;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (rate_at(mid) > target ? lo : hi) = mid;
  }
  d.c = std::exp(0.5 * (lo + hi));
  return d;
}

}  // namespace boomtab::att
