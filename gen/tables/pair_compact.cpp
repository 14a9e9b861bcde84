// Compact pair grids (pair_compact.hpp): sampling, projection, truncation,
// check.
#include "tables/pair_compact.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <thread>

#include "tables/hermite_fit.hpp"

namespace boomtab {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;

SolveOptions pair_solve() {
  SolveOptions o;
  o.tol_rad = 1e-11;  // as the single-break sections: far below the budget
  return o;
}

// Row of the cubic Hermite basis on `knots` at x: columns (y_k, dy_k) per
// knot, the same basis as the library's (bti_seg: t in [0, 1], h the step).
void basis_row(const std::vector<double>& knots, double x, Eigen::MatrixXd& m, Eigen::Index r) {
  auto row = m.row(r);
  row.setZero();
  x = std::clamp(x, knots.front(), knots.back());
  const size_t n = knots.size();
  size_t k = std::upper_bound(knots.begin(), knots.end(), x) - knots.begin();
  k = std::min(k, n - 1) - 1;
  const double h = knots[k + 1] - knots[k], t = (x - knots[k]) / h, t2 = t * t, t3 = t2 * t;
  row(2 * k) = 2 * t3 - 3 * t2 + 1;
  row(2 * k + 1) = (t3 - 2 * t2 + t) * h;
  row(2 * k + 2) = -2 * t3 + 3 * t2;
  row(2 * k + 3) = (t3 - t2) * h;
}

Eigen::MatrixXd basis(const std::vector<double>& knots, const std::vector<double>& xs) {
  Eigen::MatrixXd b(xs.size(), 2 * knots.size());
  for (size_t p = 0; p < xs.size(); ++p) basis_row(knots, xs[p], b, Eigen::Index(p));
  return b;
}

// Fit samples of one axis: `per` evenly spaced points per knot interval,
// the left knot included, and the last knot.
std::vector<double> fit_points(const std::vector<double>& kn, int per) {
  std::vector<double> x;
  for (size_t i = 0; i + 1 < kn.size(); ++i)
    for (int m = 0; m < per; ++m) x.push_back(kn[i] + (kn[i + 1] - kn[i]) * m / per);
  x.push_back(kn.back());
  return x;
}

// Check points of one axis: `interior` holds `per` points per interval
// between the fit samples; `sides` 1 um and 1 mm inside both ends of every
// interval (where they fit), so both sides of every knot and part boundary.
void check_axis(const std::vector<double>& kn, int per, std::vector<double>& interior,
                std::vector<double>& sides) {
  for (size_t i = 0; i + 1 < kn.size(); ++i) {
    const double a = kn[i], b = kn[i + 1];
    for (int m = 0; m < per; ++m) interior.push_back(a + (b - a) * (m + 0.5) / per);
    for (double d : {1e-6, 1e-3})
      if (2 * d < b - a) {
        sides.push_back(a + d);
        sides.push_back(b - d);
      }
  }
}

// Runs f(k) for k in [0, n) on `threads` threads; the first exception is
// rethrown.
template <class F>
void run_parallel(size_t n, int threads, F f) {
  std::atomic<size_t> next{0};
  std::exception_ptr failed;
  std::atomic<bool> any{false};
  auto work = [&] {
    for (size_t k; (k = next++) < n;) try {
        f(k);
      } catch (...) {
        if (!any.exchange(true)) failed = std::current_exception();
      }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const size_t nt = std::min<size_t>(n, threads > 0 ? size_t(threads) : hw);
  std::vector<std::thread> pool;
  for (size_t t = 0; t + 1 < nt; ++t) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  if (failed) std::rethrow_exception(failed);
}

// Single-break tilt of a boom section in OCS (tx, ty) at x in `mode`.
std::array<double, 2> single_tilt(const BoomSection& b, int mode, double x) {
  const double t1 = hermite_eval(b.knots_m, b.mode[mode].q[TQ_TAU1], x);
  const double t2 = hermite_eval(b.knots_m, b.mode[mode].q[TQ_TAU2], x);
  const double r = std::hypot(b.attachment_m[0], b.attachment_m[1]);
  const double ux = b.attachment_m[0] / r, uy = b.attachment_m[1] / r;  // v = Z x u = (-uy, ux)
  return {t1 * ux - t2 * uy, t1 * uy + t2 * ux};
}

double tilt_error_deg(double tx, double ty, const PairVec& m) {
  const Vector3d a(tx, ty, 1), b(m[PQ_TX], m[PQ_TY], 1);
  return std::atan2(a.cross(b).norm(), a.dot(b)) * kDegPerRad;
}

// The truncated terms of one quantity: with B_i = Q_i R_i (and j alike) the
// least-squares tensor coefficients give M = Q_i^T D Q_j; its SVD truncated
// to `rank` is the best rank-`rank` fit in the samples' norm, mapped back by
// R^-1 and split evenly between u and v.  Values rounded to float32 (what
// the table stores).
std::vector<CompactTerm> truncate(const Eigen::HouseholderQR<Eigen::MatrixXd>& qi,
                                  const Eigen::HouseholderQR<Eigen::MatrixXd>& qj,
                                  const Eigen::JacobiSVD<Eigen::MatrixXd>& svd, int rank) {
  const Eigen::Index ni = qi.matrixQR().cols(), nj = qj.matrixQR().cols();
  const auto ri = qi.matrixQR().topLeftCorner(ni, ni).triangularView<Eigen::Upper>();
  const auto rj = qj.matrixQR().topLeftCorner(nj, nj).triangularView<Eigen::Upper>();
  std::vector<CompactTerm> terms;
  for (int k = 0; k < rank; ++k) {
    const double s = std::sqrt(svd.singularValues()(k));
    const Eigen::VectorXd a = ri.solve(svd.matrixU().col(k) * s);
    const Eigen::VectorXd b = rj.solve(svd.matrixV().col(k) * s);
    CompactTerm t;
    for (Eigen::Index c = 0; c < ni / 2; ++c) {
      t.u.push_back(float(a(2 * c)));
      t.du.push_back(float(a(2 * c + 1)));
    }
    for (Eigen::Index c = 0; c < nj / 2; ++c) {
      t.v.push_back(float(b(2 * c)));
      t.dv.push_back(float(b(2 * c + 1)));
    }
    terms.push_back(std::move(t));
  }
  return terms;
}

}  // namespace

static_assert(TQ_JXX - TQ_CMX == 3 && TQ_JYZ - TQ_CMX == 8 && PQ_JXX - PQ_CMX == 3 &&
                  PQ_JYZ - PQ_CMX == 8,
              "put_cm_inertia writes CM then J in the same order for both");

void put_cm_inertia(const MassProps& mp, double* cmx) {
  const Matrix3d& J = mp.inertia;
  for (int c = 0; c < 3; ++c) cmx[c] = mp.cm[c];
  cmx[3] = J(0, 0);
  cmx[4] = J(1, 1);
  cmx[5] = J(2, 2);
  cmx[6] = J(0, 1);
  cmx[7] = J(0, 2);
  cmx[8] = J(1, 2);
}

PairVec pair_vec(const MassProps& mp) {
  PairVec v{};
  v[PQ_TX] = mp.mpa.x() / mp.mpa.z();
  v[PQ_TY] = mp.mpa.y() / mp.mpa.z();
  put_cm_inertia(mp, &v[PQ_CMX]);
  return v;
}

PairVec pair_model(const Spacecraft& sc, double fuel, int i, int mi, double xi, int j, int mj,
                   double xj) {
  State st = intact_state(sc, fuel);
  auto mode = [](int m) { return m == TM_UNDEPLOYED ? BoomMode::Undeployed : BoomMode::Severed; };
  st.booms[i] = {std::clamp(xi / sc.booms[i].parts.length(), 0.0, 1.0), mode(mi)};
  st.booms[j] = {std::clamp(xj / sc.booms[j].parts.length(), 0.0, 1.0), mode(mj)};
  return pair_vec(solve(sc, st, pair_solve()));
}

double compact_term(const CompactPair& p, const std::vector<double>& ki,
                    const std::vector<double>& kj, int q, double xi, double xj) {
  double sum = 0;
  for (const CompactTerm& t : p.q[q]) {
    HermiteCurve u, v;
    u.y = t.u;
    u.dy = t.du;
    v.y = t.v;
    v.dy = t.dv;
    sum += hermite_eval(ki, u, xi) * hermite_eval(kj, v, xj);
  }
  return sum;
}

CompactPair build_compact_pair(const Spacecraft& sc, double fuel, const TableImage& img, int i,
                               int mi, int j, int mj, const CompactPairOptions& opt,
                               CompactPairReport* report) {
  const BoomSection &bi = img.booms[i], &bj = img.booms[j];
  const std::vector<double>&ki = bi.knots_m, &kj = bj.knots_m;
  const double Li = bi.length_m, Lj = bj.length_m;
  CompactPairReport rep;
  const PairVec v0 = pair_vec(solve(sc, intact_state(sc, fuel), pair_solve()));
  // Interaction samples D = v(xi, xj) - v(xi, L) - v(L, xj) + v0.
  const std::vector<double> pi = fit_points(ki, opt.fit_per_interval),
                            pj = fit_points(kj, opt.fit_per_interval);
  const size_t ni = pi.size(), nj = pj.size();
  std::vector<PairVec> row(ni), col(nj), grid(ni * nj);
  run_parallel(ni + nj, opt.threads, [&](size_t k) {
    if (k < ni)
      row[k] = pair_model(sc, fuel, i, mi, pi[k], j, mj, Lj);
    else
      col[k - ni] = pair_model(sc, fuel, i, mi, Li, j, mj, pj[k - ni]);
  });
  run_parallel(ni * nj, opt.threads, [&](size_t k) {
    grid[k] = pair_model(sc, fuel, i, mi, pi[k / nj], j, mj, pj[k % nj]);
  });
  rep.solves += int(ni + nj + ni * nj);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qi(basis(ki, pi)), qj(basis(kj, pj));
  std::array<Eigen::JacobiSVD<Eigen::MatrixXd>, 2> svd;
  for (int q = 0; q < 2; ++q) {
    Eigen::MatrixXd d(ni, nj);
    for (size_t a = 0; a < ni; ++a)
      for (size_t b = 0; b < nj; ++b) d(a, b) = grid[a * nj + b][q] - row[a][q] - col[b][q] + v0[q];
    const Eigen::MatrixXd m = (qi.householderQ().transpose() * d * qj.householderQ())
                                  .topLeftCorner(2 * ki.size(), 2 * kj.size());
    svd[q].compute(m, Eigen::ComputeThinU | Eigen::ComputeThinV);
  }

  // Check points: the tensor of interior points, and each axis's boundary
  // sides against the other's interior points.
  std::vector<double> ci, si, cj, sj;
  check_axis(ki, opt.check_per_interval, ci, si);
  check_axis(kj, opt.check_per_interval, cj, sj);
  std::vector<std::array<double, 2>> pts;
  for (double a : ci)
    for (double b : cj) pts.push_back({a, b});
  for (double a : si)
    for (double b : cj) pts.push_back({a, b});
  for (double a : ci)
    for (double b : sj) pts.push_back({a, b});
  for (double a : si)
    for (double b : sj) pts.push_back({a, b});
  std::vector<PairVec> model(pts.size());
  run_parallel(pts.size(), opt.threads, [&](size_t k) {
    model[k] = pair_model(sc, fuel, i, mi, pts[k][0], j, mj, pts[k][1]);
  });
  rep.solves += int(pts.size());
  std::vector<std::array<double, 2>> base(pts.size());
  for (size_t k = 0; k < pts.size(); ++k) {
    rep.checks.push_back({pts[k][0], pts[k][1], model[k][PQ_TX], model[k][PQ_TY]});
    const auto ti = single_tilt(bi, mi, pts[k][0]), tj = single_tilt(bj, mj, pts[k][1]);
    base[k] = {ti[0] + tj[0] - v0[PQ_TX], ti[1] + tj[1] - v0[PQ_TY]};
  }
  std::vector<CompactPair> fits;
  const int max_rank = std::min(opt.max_rank, std::min(2 * int(ki.size()), 2 * int(kj.size())));
  for (int rank = 0; rank <= max_rank; ++rank) {
    CompactPair p;
    p.boom_i = i;
    p.boom_j = j;
    p.mode_i = mi;
    p.mode_j = mj;
    for (int q = 0; q < 2; ++q) p.q[q] = truncate(qi, qj, svd[q], rank);
    double worst = 0;
    for (size_t k = 0; k < pts.size(); ++k) {
      const double tx = base[k][0] + compact_term(p, ki, kj, 0, pts[k][0], pts[k][1]);
      const double ty = base[k][1] + compact_term(p, ki, kj, 1, pts[k][0], pts[k][1]);
      worst = std::max(worst, tilt_error_deg(tx, ty, model[k]));
    }
    rep.rank_tilt_deg.push_back(worst);
    fits.push_back(std::move(p));
  }
  const double floor = *std::min_element(rep.rank_tilt_deg.begin(), rep.rank_tilt_deg.end()) +
                       1e-3 * opt.tilt_goal_deg;
  size_t r = 0;
  while (!(rep.rank_tilt_deg[r] <= floor)) ++r;
  rep.tilt_deg = rep.rank_tilt_deg[r];
  for (size_t k = 0; k < pts.size(); ++k) {  // where the chosen fit is worst
    const CompactPair& p = fits[r];
    const double tx = base[k][0] + compact_term(p, ki, kj, 0, pts[k][0], pts[k][1]);
    const double ty = base[k][1] + compact_term(p, ki, kj, 1, pts[k][0], pts[k][1]);
    if (tilt_error_deg(tx, ty, model[k]) >= rep.tilt_deg) {
      rep.xi_m = pts[k][0];
      rep.xj_m = pts[k][1];
      break;
    }
  }
  if (report) *report = rep;
  return fits[r];
}

}  // namespace boomtab
