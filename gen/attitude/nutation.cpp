#include "attitude/nutation.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>

namespace boomtab::att {

namespace {

struct Obs {
  Eigen::Vector2d y, sw;  // data (offset removed) and sqrt of the weights
  Eigen::Matrix2d G;
  double dton = 0, dtref = 0;  // since the onset, since the block's reference time
};

std::vector<Obs> gather(const Prepared& p, const Block& b, size_t i0, size_t i1, double onset,
                        const Eigen::Vector2d& sigma, const std::vector<Eigen::Vector2d>* offset,
                        size_t max_samples) {
  const size_t stride = std::max<size_t>(1, (i1 - i0 + max_samples - 1) / max_samples);
  std::vector<Obs> out;
  for (size_t i = i0; i < i1; i += stride) {
    Obs o;
    sample_track(p, b, i, &o.y, &o.G);
    if (offset) o.y -= (*offset)[i];
    o.sw = sigma.cwiseInverse();
    o.dton = p.d->t[i] - onset;
    o.dtref = p.d->t[i] - b.t_ref;
    out.push_back(o);
  }
  return out;
}

// Design of one observation: 6 columns (mu, dH, drift) and, with the
// nutation, 4 more at (lambda, tau, kappa).
void columns(const Obs& o, const NutationTerm* n, Eigen::Matrix<double, 2, 10>* X) {
  X->setZero();
  (*X)(0, 0) = (*X)(1, 1) = 1;
  X->col(2) = o.G.col(0);
  X->col(3) = o.G.col(1);
  X->col(4) = o.G.col(0) * o.dtref;
  X->col(5) = o.G.col(1) * o.dtref;
  if (!n) return;
  const double e = std::exp(-o.dton / n->tau);
  const double ph = n->lambda * o.dton + n->kappa * (1 - std::exp(-2 * o.dton / n->tau));
  (*X)(0, 6) = (*X)(1, 7) = e * std::cos(ph);
  (*X)(0, 8) = (*X)(1, 9) = e * std::sin(ph);
}

// Weighted linear least squares; returns chi2 and the coefficients.
double linear(const std::vector<Obs>& obs, const NutationTerm* n, Eigen::Matrix<double, 10, 1>* c) {
  const int m = n ? 10 : 6;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(m);
  Eigen::Matrix<double, 2, 10> X;
  for (const Obs& o : obs) {
    columns(o, n, &X);
    const Eigen::MatrixXd Xw = o.sw.asDiagonal() * X.leftCols(m);
    N += Xw.transpose() * Xw;
    r += Xw.transpose() * o.sw.cwiseProduct(o.y);
  }
  const Eigen::VectorXd th = N.completeOrthogonalDecomposition().solve(r);
  c->setZero();
  c->head(m) = th;
  double chi2 = 0;
  for (const Obs& o : obs) {
    columns(o, n, &X);
    chi2 += (o.sw.cwiseProduct(o.y - X * (*c))).squaredNorm();
  }
  return chi2;
}

// What samples at angular rate w see of lambda: its distance from the
// nearest multiple of w (lambda and every |+-lambda + k w| give the same
// samples on a regular grid).
double folded(double lambda, double w) {
  return std::abs(lambda - w * std::round(lambda / w));
}

// Peak of the two-sided periodogram of the residuals z = r1 + i r2, each
// weighted by the decay envelope, over [lo, hi], leaving out every
// frequency the samples (at angular rate w) see as slower than lo: above
// the Nyquist limit a frequency next to a multiple of w is a slow drift of
// the samples, not a nutation.
double periodogram_peak(const std::vector<Obs>& obs, double tau, double lo, double hi, double w) {
  Eigen::Matrix<double, 10, 1> c;
  linear(obs, nullptr, &c);
  Eigen::Matrix<double, 2, 10> X;
  std::vector<std::complex<double>> z;
  std::vector<double> t;
  for (const Obs& o : obs) {
    columns(o, nullptr, &X);
    const Eigen::Vector2d r = o.y - X * c;
    z.emplace_back(r(0) * std::exp(-o.dton / tau), r(1) * std::exp(-o.dton / tau));
    t.push_back(o.dton);
  }
  auto power = [&](double lam) {
    std::complex<double> s1 = 0, s2 = 0;
    for (size_t k = 0; k < z.size(); ++k) {
      const std::complex<double> e = std::polar(1.0, -lam * t[k]);
      s1 += z[k] * e;
      s2 += std::conj(z[k]) * e;
    }
    return std::norm(s1) + std::norm(s2);
  };
  const double span = std::max(t.back() - t.front(), 1e-9);
  const double step = 2 * 3.14159265358979323846 / (8 * span);
  double best = lo, bp = -1;
  for (double lam = lo; lam <= hi; lam += step) {
    if (folded(lam, w) < lo) continue;
    const double pw = power(lam);
    if (pw > bp) bp = pw, best = lam;
  }
  // Golden section inside one grid step either side.
  double a = std::max(lo, best - step), b = std::min(hi, best + step);
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 40; ++it) {
    const double x1 = b - g * (b - a), x2 = a + g * (b - a);
    if (power(x1) > power(x2))
      b = x2;
    else
      a = x1;
  }
  return 0.5 * (a + b);
}

// Mean spacing of the samples outside gaps (the sampling grid's step; the
// median would carry the jitter of the time tags).
double mean_step(const std::vector<Obs>& obs) {
  std::vector<double> d;
  for (size_t k = 1; k < obs.size(); ++k) d.push_back(obs[k].dton - obs[k - 1].dton);
  if (d.empty()) return 1;
  std::vector<double> s(d);
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  const double med = s[s.size() / 2];
  double sum = 0;
  int n = 0;
  for (double x : d)
    if (x < 1.5 * med) sum += x, ++n;
  return sum / std::max(n, 1);
}

struct NutCost {
  Obs o;
  template <typename T>
  bool operator()(const T* lin, const T* nl, T* r) const {
    const T tau = ceres::exp(nl[1]);
    const T e = ceres::exp(-o.dton / tau);
    const T ph = nl[0] * o.dton + nl[2] * (1.0 - ceres::exp(-2.0 * o.dton / tau));
    const T c = e * ceres::cos(ph), s = e * ceres::sin(ph);
    for (int k = 0; k < 2; ++k) {
      const T m = lin[k] + o.G(k, 0) * (lin[2] + o.dtref * lin[4]) +
                  o.G(k, 1) * (lin[3] + o.dtref * lin[5]) + c * lin[6 + k] + s * lin[8 + k];
      r[k] = o.sw(k) * (o.y(k) - m);
    }
    return true;
  }
};

}  // namespace

double tau_from_windows(const std::vector<Window>& ws, size_t w0, size_t w1, double onset,
                        double lo, double hi, double fallback) {
  // Weighted line through ln(excess chi2) against time.
  double S = 0, St = 0, Sy = 0, Stt = 0, Sty = 0;
  int n = 0;
  for (size_t k = w0; k < w1 && k < ws.size(); ++k) {
    const Window& w = ws[k];
    if (!w.usable || !w.nutating) continue;
    const double nu = 2.0 * w.n() - 4, excess = w.z * std::sqrt(2 * nu);
    const double t = 0.5 * (w.t0 + w.t1) - onset, y = std::log(excess);
    S += 1, St += t, Sy += y, Stt += t * t, Sty += t * y;
    ++n;
  }
  if (n < 3) return std::clamp(fallback, lo, hi);
  const double slope = (S * Sty - St * Sy) / (S * Stt - St * St);
  if (!(slope < 0)) return hi;
  return std::clamp(-2.0 / slope, lo, hi);
}

namespace {

// Sampled at dt, lambda and its aliases |+-lambda + 2 pi k / dt| fit the
// samples alike but for the time tags' irregularity: each alias is
// refined over one resolution step either side (golden section on the
// linear fit's chi2).  With the spacecraft model's prediction the alias
// nearest it is kept, unless it is not clearly the nearest (closer than
// half the distance to the next) or the samples reject it (chi2 25 above
// the best); otherwise the best chi2 on the whole block is kept.  Either
// way the chi2 margin to the next best alias is reported.
double pick_lambda(const std::vector<Obs>& obs, double span, double lambda_max, double lambda_model,
                   NutationTerm& n, Eigen::Matrix<double, 10, 1>* lin_out, NutationFit* out) {
  Eigen::Matrix<double, 10, 1>& lin = *lin_out;
  auto chi2_at = [&](double lam) {
    NutationTerm c = n;
    c.lambda = lam;
    return linear(obs, &c, &lin);
  };
  auto refine = [&](double lam) {
    double a = lam - 2 * kPi / span, b = lam + 2 * kPi / span;
    const double g = 0.5 * (std::sqrt(5.0) - 1);
    for (int it = 0; it < 30; ++it) {
      const double x1 = b - g * (b - a), x2 = a + g * (b - a);
      if (chi2_at(x1) < chi2_at(x2))
        b = x2;
      else
        a = x1;
    }
    return 0.5 * (a + b);
  };
  const double base = n.lambda, w = 2 * kPi / mean_step(obs);
  std::vector<std::pair<double, double>> cand{{chi2_at(base), base}};  // (chi2, lambda)
  std::vector<double> seen{base};  // each alias once: |l - k w| = |-l + k w|
  for (int k = -3; k <= 3; ++k)
    for (double sgn : {-1.0, 1.0}) {
      double lam = std::abs(sgn * base + k * w);
      bool dup = false;
      for (double x : seen) dup = dup || std::abs(lam - x) < 1e-6 * w;
      if (dup || lam < 4 * kPi / span || lam > 1.2 * lambda_max) continue;
      seen.push_back(lam);
      lam = refine(lam);
      cand.emplace_back(chi2_at(lam), lam);
    }
  std::sort(cand.begin(), cand.end());
  size_t pick = 0;
  if (std::isfinite(lambda_model) && cand.size() > 1) {
    std::vector<std::pair<double, size_t>> near;  // (distance to the model, candidate)
    for (size_t k = 0; k < cand.size(); ++k)
      near.emplace_back(std::abs(cand[k].second - lambda_model), k);
    std::sort(near.begin(), near.end());
    if (near[0].first < 0.5 * near[1].first && cand[near[0].second].first < cand[0].first + 25) {
      pick = near[0].second;
      out->alias_by_model = true;
    }
  }
  n.lambda = cand[pick].second;
  out->aliases = static_cast<int>(cand.size());
  double next = INFINITY;
  for (size_t k = 0; k < cand.size(); ++k)
    if (k != pick) next = std::min(next, cand[k].first);
  out->alias_dchi2 = cand.size() > 1 ? next - cand[pick].first : NAN;
  return cand[pick].first;
}

// Covariance of (lambda, ln tau) from the Jacobian at the solution,
// J^T J inverted in full (the parameters differ in scale by orders of
// magnitude, so no eigenvalue may be dropped as "null space").
void nutation_sigmas(ceres::Problem& problem, Eigen::Matrix<double, 10, 1>& lin, double* nl,
                     size_t n_obs, NutationFit* out_ptr) {
  NutationFit& out = *out_ptr;
  ceres::CRSMatrix J;
  double cost = 0;
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = {lin.data(), nl};
  problem.Evaluate(eo, &cost, nullptr, nullptr, &J);
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(J.num_cols, J.num_cols);
  for (int r = 0; r < J.num_rows; ++r)
    for (int a = J.rows[r]; a < J.rows[r + 1]; ++a)
      for (int b = J.rows[r]; b < J.rows[r + 1]; ++b)
        F(J.cols[a], J.cols[b]) += J.values[a] * J.values[b];
  // Equilibrated first: the columns differ in scale by many orders.
  const Eigen::VectorXd d = F.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
  const Eigen::MatrixXd Fs = d.asDiagonal() * F * d.asDiagonal();
  const Eigen::MatrixXd C = d.asDiagonal() *
                            Fs.ldlt().solve(Eigen::MatrixXd::Identity(F.rows(), F.cols())) *
                            d.asDiagonal();
  const double s2 = 2 * cost / std::max(1.0, 2.0 * n_obs - 13);
  out.sigma_lambda = std::sqrt(std::max(0.0, C(10, 10) * s2));
  out.sigma_tau = out.tau * std::sqrt(std::max(0.0, C(11, 11) * s2));
}

}  // namespace

NutationFit fit_nutation(const Prepared& p, const Block& b, size_t i0, size_t i1,
                         const NutationTerm& start, double lambda_max, const Eigen::Vector2d& sigma,
                         const std::vector<Eigen::Vector2d>* offset, size_t max_samples) {
  NutationFit out;
  const std::vector<Obs> obs = gather(p, b, i0, i1, start.onset, sigma, offset, max_samples);
  out.used = static_cast<int>(obs.size());
  if (obs.size() < 20) return out;
  NutationTerm n = start;
  const double span = obs.back().dton - obs.front().dton;
  const double w = 2 * kPi / mean_step(obs), lo = 4 * kPi / span;
  // A start the samples see as a slow drift is no nutation: search afresh.
  if (!(n.lambda > 0) || folded(n.lambda, w) < lo) {
    // The periodogram looks at the start of the nutation, at most 2000 samples.
    const double t_p = std::min({span, 2 * n.tau, 2000.0});
    std::vector<Obs> head;
    for (const Obs& o : obs)
      if (o.dton <= obs.front().dton + t_p) head.push_back(o);
    std::vector<Obs> sub;
    const size_t st = std::max<size_t>(1, head.size() / 2000);
    for (size_t k = 0; k < head.size(); k += st) sub.push_back(head[k]);
    n.lambda = periodogram_peak(sub, n.tau, 4 * kPi / t_p, lambda_max, w);
  }
  Eigen::Matrix<double, 10, 1> lin;
  pick_lambda(obs, span, lambda_max, p.lambda_model, n, &lin, &out);
  const double chi2_none = linear(obs, nullptr, &lin);
  linear(obs, &n, &lin);
  double nl[3] = {n.lambda, std::log(n.tau), n.kappa};
  ceres::Problem problem;
  for (const Obs& o : obs)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<NutCost, 2, 10, 3>(new NutCost{o}),
                             nullptr, lin.data(), nl);
  const double tau_lo = std::max(2 * p.median_dt, 1.0), tau_hi = 1e3 * std::max(span, 1.0);
  // lambda stays between the multiples of the sampling rate either side of
  // the chosen alias: next to one the samples would see a slow drift.
  const double cell = std::floor(n.lambda / w) * w, guard = std::min(0.5 * lo, 0.25 * w);
  problem.SetParameterLowerBound(nl, 0, std::max(1e-3 * lambda_max, cell + guard));
  problem.SetParameterUpperBound(nl, 0, std::min(1.2 * lambda_max, cell + w - guard));
  problem.SetParameterLowerBound(nl, 1, std::log(tau_lo));
  problem.SetParameterUpperBound(nl, 1, std::log(tau_hi));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 60;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  out.lambda = nl[0];
  out.tau = std::exp(nl[1]);
  out.kappa = nl[2];
  out.chi2_gain = chi2_none - 2 * sum.final_cost;
  out.ok = sum.IsSolutionUsable() && std::isfinite(out.lambda) && std::isfinite(out.tau);
  if (out.ok) nutation_sigmas(problem, lin, nl, obs.size(), &out);
  return out;
}

}  // namespace boomtab::att
