#include "attitude/nutation_kink.hpp"

#include <cmath>

namespace boomtab::att {

namespace {

struct Phase {
  double t, psi, w;  // chunk mid-time, phase against the fitted term, weight 1 / sigma^2
};

// The phase of chunk [a, b): y = c f1 + s f2 + offset (per axis) by least
// squares, psi = atan2(s, c); its sigma from the chunk's own residual
// scatter, so that the scan does not rely on a noise estimate.
bool chunk_phase(const std::vector<double>& t, const std::vector<Eigen::Vector2d>& y,
                 const std::vector<Eigen::Vector2d>& f1, const std::vector<Eigen::Vector2d>& f2,
                 size_t a, size_t b, Phase* out) {
  Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
  Eigen::Vector4d r = Eigen::Vector4d::Zero();
  double yy = 0;
  for (size_t i = a; i < b; ++i) {
    Eigen::Matrix<double, 2, 4> X;
    X << f1[i](0), f2[i](0), 1, 0, f1[i](1), f2[i](1), 0, 1;
    N += X.transpose() * X;
    r += X.transpose() * y[i];
    yy += y[i].squaredNorm();
  }
  Eigen::LDLT<Eigen::Matrix4d> l(N);
  if (l.info() != Eigen::Success) return false;
  const Eigen::Vector4d th = l.solve(r);
  const double dof = 2.0 * static_cast<double>(b - a) - 4;
  const double s2 = std::max(yy - r.dot(th), 0.0) / dof;
  const Eigen::Matrix4d C = l.solve(Eigen::Matrix4d::Identity()) * s2;
  const double amp2 = th(0) * th(0) + th(1) * th(1);
  if (!(amp2 > 0) || !std::isfinite(C(0, 0) + C(1, 1))) return false;
  // The fitted term itself must be large enough in the chunk to give a
  // phase: at its own amplitude (c^2 + s^2 = 1) the phase's variance is
  // about (C_cc + C_ss) / 2.  Without this, chunks long after the term
  // has decayed into the noise pass the test below by chance (a fitted
  // amplitude of noise is above 2 sigma in 13.5 % of them) with random
  // phases, and a bend is found in them.
  if (!(0.5 * (C(0, 0) + C(1, 1)) <= 0.25)) return false;
  // sigma of atan2(s, c) (propagated through the 2 x 2 covariance of c, s).
  const Eigen::Vector2d g(-th(1) / amp2, th(0) / amp2);
  const double var = g.dot(C.topLeftCorner<2, 2>() * g);
  if (!(var > 0) || var > 0.25) return false;
  out->t = 0.5 * (t[a] + t[b - 1]);
  out->psi = std::atan2(th(1), th(0));
  out->w = 1 / var;
  return true;
}

// Weighted least-squares chi2 of psi on the columns 1, t - t0, the fitted
// term's own phase chirp 1 - exp(-2 (t - onset) / tau) (its kappa, which
// would otherwise take up part of a bend) and, with `bend`, a step and a
// change of slope at tb: the nutation after an event cones about the new
// MPA, so its phase (and amplitude) jump there as well as its frequency.
double line_chi2(const std::vector<Phase>& ph, double t0, double onset, double tau, bool bend,
                 double tb) {
  using Vec5 = Eigen::Matrix<double, 5, 1>;
  const int m = bend ? 5 : 3;
  Eigen::Matrix<double, 5, 5> N = Eigen::Matrix<double, 5, 5>::Zero();
  Vec5 r = Vec5::Zero();
  double yy = 0;
  for (const Phase& q : ph) {
    const bool after = bend && q.t > tb;
    Vec5 x;
    x << 1, q.t - t0, 1 - std::exp(-2 * (q.t - onset) / tau), after ? 1.0 : 0.0,
        after ? q.t - tb : 0.0;
    N += q.w * x * x.transpose();
    r += q.w * q.psi * x;
    yy += q.w * q.psi * q.psi;
  }
  const Eigen::MatrixXd Nm = N.topLeftCorner(m, m);
  Eigen::LDLT<Eigen::MatrixXd> l(Nm);
  if (l.info() != Eigen::Success) return NAN;
  return yy - r.head(m).dot(l.solve(r.head(m)));
}

}  // namespace

NutationKink find_nutation_kink(const std::vector<double>& t, const std::vector<Eigen::Vector2d>& y,
                                const std::vector<Eigen::Vector2d>& f1,
                                const std::vector<Eigen::Vector2d>& f2, size_t i0, size_t i1,
                                double onset, double tau, double chunk_s, double threshold) {
  NutationKink k;
  std::vector<Phase> ph;
  for (size_t a = i0; a < i1;) {
    size_t b = a + 1;
    while (b < i1 && (t[b] - t[a] < chunk_s || b - a < 12)) ++b;
    Phase q;
    if (b - a >= 12 && chunk_phase(t, y, f1, f2, a, b, &q)) {
      // Unwrapped against the chunk before (the drift over a chunk is well
      // below half a cycle for any bend the scan can see).
      if (!ph.empty()) q.psi += 2 * M_PI * std::round((ph.back().psi - q.psi) / (2 * M_PI));
      ph.push_back(q);
    }
    a = b;
  }
  k.chunks = static_cast<int>(ph.size());
  if (ph.size() < 8) return k;
  const double t0 = ph.front().t;
  const double c0 = line_chi2(ph, t0, onset, tau, false, 0);
  const size_t m = ph.size();
  double best_c = c0, best_t = 0;
  // Bends from the third chunk to the third from the end, eight per chunk.
  for (size_t j = 2; j + 3 < m; ++j)
    for (int s = 0; s < 8; ++s) {
      const double tb = ph[j].t + (ph[j + 1].t - ph[j].t) * s / 8.0;
      const double c = line_chi2(ph, t0, onset, tau, true, tb);
      if (c < best_c) best_c = c, best_t = tb;
    }
  if (!(best_c < c0)) return k;
  const double scatter = std::max(1.0, best_c / static_cast<double>(m - 5));
  k.stat = (c0 - best_c) / scatter;
  k.t = best_t;
  k.found = k.stat > threshold;
  return k;
}

}  // namespace boomtab::att
