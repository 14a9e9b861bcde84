#include "attitude/changepoint.hpp"

#include <cmath>
#include <limits>

namespace boomtab::att {

namespace {

constexpr int kP = 12;  // mu1 (2), dH1 (2), mu2 (2), dH2 (2), nutation (4)
using Mat = Eigen::Matrix<double, kP, kP>;
using Vec = Eigen::Matrix<double, kP, 1>;

struct Sums {
  Mat N = Mat::Zero();
  Vec r = Vec::Zero();
  double yy = 0;
};

// Adds sample i as a before (after = false) or after sample.
void add(const Prepared& p, size_t i, bool after, const Eigen::Vector3d& H,
         const TangentFrame& frame, const NutationTerm* n, double t_ref, const Eigen::Vector2d& w,
         Sums* s) {
  Block b;
  b.H = H;
  b.frame = frame;
  b.t_ref = p.d->t[i];
  Eigen::Vector2d y;
  Eigen::Matrix2d G;
  sample_track(p, b, i, &y, &G);
  Eigen::Matrix<double, 2, kP> X = Eigen::Matrix<double, 2, kP>::Zero();
  const int o = after ? 4 : 0;
  X(0, o) = X(1, o + 1) = 1;
  X.block<2, 2>(0, o + 2) = G;
  if (after && n) {
    const double dt = p.d->t[i] - t_ref, e = std::exp(-dt / n->tau);
    X(0, 8) = X(1, 9) = e * std::cos(n->lambda * dt);
    X(0, 10) = X(1, 11) = e * std::sin(n->lambda * dt);
  }
  const Eigen::Matrix<double, 2, kP> Xw = w.cwiseSqrt().asDiagonal() * X;
  const Eigen::Vector2d yw = w.cwiseSqrt().cwiseProduct(y);
  s->N += Xw.transpose() * Xw;
  s->r += Xw.transpose() * yw;
  s->yy += yw.squaredNorm();
}

// chi2 of the fit from summed normal equations with the first m
// parameters (4: one steady model, 8: a change without a nutation, 12).
double chi2_of(const Sums& a, const Sums& b, int m) {
  const Eigen::MatrixXd N = (a.N + b.N).topLeftCorner(m, m);
  const Eigen::VectorXd r = (a.r + b.r).head(m);
  Eigen::LDLT<Eigen::MatrixXd> l(N);
  if (l.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  const Eigen::VectorXd th = l.solve(r);
  return a.yy + b.yy - r.dot(th);
}

}  // namespace

ChangePoint locate_onset(const Prepared& p, size_t i_a, size_t i_b, size_t k_lo, size_t k_hi,
                         const Eigen::Vector3d& H1, const Eigen::Vector3d& m1,
                         const Eigen::Vector3d& H2, const Eigen::Vector3d& m2,
                         const NutationTerm* nut, const Eigen::Vector2d& sigma) {
  ChangePoint cp;
  const TangentFrame F1(m1), F2(m2);
  k_lo = std::max(k_lo, i_a + 8);
  k_hi = std::min(k_hi, i_b - 8);
  if (k_lo > k_hi) return cp;
  const Eigen::Vector2d w = sigma.cwiseProduct(sigma).cwiseInverse();
  const double t_ref = p.d->t[k_lo];
  // before[k - k_lo]: samples [i_a, k); after[k - k_lo]: samples [k, i_b).
  const size_t m = k_hi - k_lo + 1;
  std::vector<Sums> before(m), after(m);
  Sums acc;
  for (size_t i = i_a; i < k_lo; ++i) add(p, i, false, H1, F1, nut, t_ref, w, &acc);
  for (size_t k = k_lo; k <= k_hi; ++k) {
    before[k - k_lo] = acc;
    add(p, k, false, H1, F1, nut, t_ref, w, &acc);
  }
  acc = Sums();
  for (size_t i = i_b; i-- > k_hi + 1;) add(p, i, true, H2, F2, nut, t_ref, w, &acc);
  for (size_t k = k_hi + 1; k-- > k_lo;) {
    add(p, k, true, H2, F2, nut, t_ref, w, &acc);
    after[k - k_lo] = acc;
  }
  std::vector<double> c2(m);
  size_t best = 0;
  for (size_t k = 0; k < m; ++k) {
    c2[k] = chi2_of(before[k], after[k], nut ? kP : 8);
    if (c2[k] < c2[best]) best = k;
  }
  if (!std::isfinite(c2[best])) return cp;
  const auto& t = p.d->t;
  cp.k = k_lo + best;
  cp.t = 0.5 * (t[cp.k - 1] + t[cp.k]);
  size_t a = best, b = best;
  while (a > 0 && c2[a - 1] - c2[best] <= 1) --a;
  while (b + 1 < m && c2[b + 1] - c2[best] <= 1) ++b;
  cp.lo = t[k_lo + a - 1];
  cp.hi = t[k_lo + b];
  cp.sigma_t = std::max(0.5 * (cp.hi - cp.lo), (t[cp.k] - t[cp.k - 1]) / std::sqrt(12.0));
  // Against no change at all: one steady model over the whole stretch.
  Sums all = before[0];
  for (size_t i = k_lo; i < i_b; ++i) add(p, i, false, H1, F1, nullptr, t_ref, w, &all);
  cp.gain = chi2_of(all, Sums(), 4) - c2[best];
  cp.ok = true;
  return cp;
}

}  // namespace boomtab::att
