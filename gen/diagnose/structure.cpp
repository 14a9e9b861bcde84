#include "diagnose/structure.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "diagnose/stats.hpp"

namespace boomtab::diag {

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Family {
  std::string axis;
  MatrixXd B;  // 2n x k, zero on rows off the axis
};

double legendre(int k, double x) {
  switch (k) {
    case 0:
      return 1;
    case 1:
      return x;
    case 2:
      return 0.5 * (3 * x * x - 1);
    default:
      return 0.5 * (5 * x * x * x - 3 * x);
  }
}

// x scaled to [-1, 1] over the rows used; false if they span no range.
bool scale(std::vector<double>& x, const std::vector<bool>& use) {
  double lo = INFINITY, hi = -INFINITY;
  int n = 0;
  for (size_t i = 0; i < x.size(); ++i)
    if (use[i]) lo = std::min(lo, x[i]), hi = std::max(hi, x[i]), ++n;
  if (n < 6 || !(hi - lo > 1e-9 * std::max(1.0, std::fabs(hi)))) return false;
  for (double& v : x) v = 2 * (v - lo) / (hi - lo) - 1;
  return true;
}

// Polynomials up to `deg` of x on the rows used, each in both directions.
MatrixXd poly(const std::vector<double>& x, const std::vector<bool>& use, int deg) {
  const size_t n = x.size();
  MatrixXd B = MatrixXd::Zero(2 * n, 2 * (deg + 1));
  for (size_t i = 0; i < n; ++i)
    if (use[i])
      for (int k = 0; k <= deg; ++k) {
        const double v = legendre(k, x[i]);
        B(2 * i, 2 * k) = v;
        B(2 * i + 1, 2 * k + 1) = v;
      }
  return B;
}

// The model's columns with row i weighted by w[i].
MatrixXd weighted(const MatrixXd& Xm, const std::vector<double>& w) {
  MatrixXd B = Xm;
  for (size_t i = 0; i < w.size(); ++i) B.middleRows(2 * i, 2) *= w[i];
  return B;
}

void add_axis(std::vector<Family>& F, const std::string& name, std::vector<double> x,
              const std::vector<bool>& use, const MatrixXd& Xm, std::vector<int> degs) {
  if (!scale(x, use)) return;
  for (int deg : degs)
    F.push_back({name + ", degree <= " + std::to_string(deg), poly(x, use, deg)});
  if (Xm.cols() == 0) return;
  std::vector<double> w(x.size(), 0);
  for (size_t i = 0; i < x.size(); ++i)
    if (use[i]) w[i] = x[i];
  F.push_back({"the model x " + name, weighted(Xm, w)});
}

void add_booms(std::vector<Family>& F, const FitData& d, const MatrixXd& Xm) {
  const size_t n = d.n();
  std::vector<bool> broken(n, false);
  for (size_t i = 0; i < n; ++i)
    for (double f : d.states[i].f) broken[i] = broken[i] || f < 1;
  const long nb = std::count(broken.begin(), broken.end(), true);
  if (nb >= 3 && long(n) - nb >= 3) {
    std::vector<double> ind(n);
    std::vector<bool> all(n, true);
    for (size_t i = 0; i < n; ++i) ind[i] = broken[i] ? 1 : -1;
    F.push_back({"intact or broken", poly(ind, all, 1)});
    if (Xm.cols() > 0) {
      for (double& v : ind) v = v > 0 ? 1 : 0;
      F.push_back({"the model x broken", weighted(Xm, ind)});
    }
  }
  const size_t booms = n ? d.states[0].f.size() : 0;
  for (size_t b = 0; b < booms; ++b) {
    std::vector<double> x(n, 0);
    std::vector<bool> cut(n, false);
    for (size_t i = 0; i < n; ++i)
      if (b < d.states[i].f.size() && d.states[i].f[b] < 1) cut[i] = true, x[i] = d.states[i].f[b];
    if (std::count(cut.begin(), cut.end(), true) < 4) continue;
    if (!scale(x, cut)) std::fill(x.begin(), x.end(), 0.0);
    MatrixXd B = poly(x, cut, 1);
    F.push_back({"boom " + std::to_string(b + 1) + " cut, by cut location", B});
  }
}

// Orthonormal basis of the part of B's span off the model's (U).
MatrixXd off_model(const MatrixXd& B, const MatrixXd& U) {
  const MatrixXd P = U.cols() ? MatrixXd(B - U * (U.transpose() * B)) : B;
  if (P.cols() == 0) return P;
  Eigen::JacobiSVD<MatrixXd> svd(P, Eigen::ComputeThinU);
  const VectorXd& s = svd.singularValues();
  const double thr = 1e-6 * std::max(1.0, B.norm());
  int r = 0;
  while (r < s.size() && s[r] > thr) ++r;
  return svd.matrixU().leftCols(r);
}

// The statistic x with upper tail p for `dof` (bisection on chi2_sf).
double chi2_isf(double p, int dof) {
  double lo = 0, hi = dof + 20.0 * std::sqrt(2.0 * dof) + 200;
  while (chi2_sf(hi, dof) > p) hi *= 2;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (chi2_sf(mid, dof) > p ? lo : hi) = mid;
  }
  return hi;
}

// Family-wise p of the smallest p among the tests: the fraction of noise
// draws whose statistics pass any test's threshold at that p.
double simulated_p(const MatrixXd& Q, const std::vector<int>& off, const StructureScan& S,
                   const StructureInput& in) {
  const int K = int(Q.cols());
  Eigen::SelfAdjointEigenSolver<MatrixXd> es(Q.transpose() * Q);
  const MatrixXd A = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal() *
                     es.eigenvectors().transpose();
  std::vector<double> crit;
  for (const auto& t : S.tests) crit.push_back(chi2_isf(S.tests[size_t(S.worst)].p_value, t.dof));
  std::mt19937_64 rng(in.seed);
  std::normal_distribution<double> N(0, 1);
  int hits = 0;
  VectorXd g(K);
  for (int m = 0; m < in.simulations; ++m) {
    for (int k = 0; k < K; ++k) g[k] = N(rng);
    const VectorXd s = A * g;
    for (size_t j = 0; j < S.tests.size(); ++j)
      if (s.segment(off[j], S.tests[j].dof).squaredNorm() >= crit[j]) {
        ++hits;
        break;
      }
  }
  const double p = (1.0 + hits) / (1.0 + in.simulations);
  // Below the simulation's resolution the Bonferroni bound says more.
  const double bonf = std::min(1.0, S.tests[size_t(S.worst)].p_value * double(S.tests.size()));
  return std::min(p, bonf);
}

}  // namespace

StructureScan structure_scan(const StructureInput& in) {
  const FitData& d = *in.d;
  const Linearization& L = *in.L;
  const size_t n = d.n();
  StructureScan S;
  const std::vector<int> cols = lin_columns(L, in.fit->mask);
  MatrixXd Xm(2 * n, cols.size());
  for (size_t j = 0; j < cols.size(); ++j) Xm.col(Eigen::Index(j)) = L.X.col(cols[j]);
  const VectorXd r = L.X * lin_coeffs(L, in.fit->mask, in.fit->u);
  MatrixXd U(2 * n, 0);
  if (Xm.cols()) U = off_model(Xm, MatrixXd(2 * n, 0));

  std::vector<Family> F;
  std::vector<double> fuel(n);
  std::vector<bool> all(n, true);
  for (size_t i = 0; i < n; ++i) fuel[i] = d.states[i].fuel;
  add_axis(F, "fuel", fuel, all, Xm, {1, 3});
  if (in.has_time.size() == n) add_axis(F, "time", in.t, in.has_time, Xm, {2});
  if (in.has_spin.size() == n) add_axis(F, "spin rate", in.spin, in.has_spin, Xm, {2});
  add_booms(F, d, Xm);

  std::vector<MatrixXd> Qs;
  std::vector<int> off;
  int K = 0;
  for (const Family& f : F) {
    MatrixXd Q = off_model(f.B, U);
    if (Q.cols() == 0) continue;
    StructureTest t{f.axis, int(Q.cols()), (Q.transpose() * r).squaredNorm(), 1};
    t.p_value = chi2_sf(t.chi2, t.dof);
    if (S.worst < 0 || t.p_value < S.tests[size_t(S.worst)].p_value) S.worst = int(S.tests.size());
    S.tests.push_back(t);
    off.push_back(K);
    K += t.dof;
    Qs.push_back(std::move(Q));
  }
  if (S.tests.empty()) return S;
  MatrixXd Q(2 * n, K);
  for (size_t j = 0; j < Qs.size(); ++j) Q.middleCols(off[j], Qs[j].cols()) = Qs[j];
  S.simulations = in.simulations;
  S.p_value = simulated_p(Q, off, S, in);
  return S;
}

}  // namespace boomtab::diag
