// Two-boom break location (two_boom.hpp): coarse grid of -2 ln L over
// (X_i, X_j), Ceres refinement of its minima, Fisher information at the
// best, and -- when one direction is not constrained -- the consistent set
// traced as a profile curve.
#include "locate/two_boom.hpp"

#include "locate/monte_carlo.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <thread>

namespace boomtab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 6.283185307179586;

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("two-boom locate: " + what);
}

// Coarse nodes along a boom: each part cut into cells (the main wire, the
// first part, into main_cells; the hardware into part_cells).
std::vector<double> nodes(const std::vector<double>& b, int main_cells, int part_cells) {
  std::vector<double> x;
  for (size_t p = 0; p + 1 < b.size(); ++p) {
    const int n = p == 0 ? main_cells : part_cells;
    for (int k = 0; k < n; ++k) x.push_back(b[p] + (b[p + 1] - b[p]) * k / n);
  }
  x.push_back(b.back());
  return x;
}

// Whitened residual for Ceres at a fixed covariance (set from the fuel
// slope at the start point; the fit is repeated once with it updated).
struct PairCost {
  const PairLikelihood* like;
  Eigen::MatrixXd w;  // L^-1, C = L L^T
  bool operator()(double const* const* p, double* r) const {
    Eigen::VectorXd d;
    if (!like->predict(p[0][0], p[0][1], d, nullptr)) return false;
    Eigen::Map<Eigen::VectorXd>(r, d.size()) = w * (like->shift() - d);
    return true;
  }
};

Eigen::MatrixXd whitening(const PairLikelihood& like, double xi, double xj) {
  Eigen::VectorXd d, g;
  if (!like.predict(xi, xj, d, &g)) g = Eigen::VectorXd::Zero(like.size());
  const Eigen::MatrixXd c = like.covariance(g);
  Eigen::LLT<Eigen::MatrixXd> llt(c);
  return llt.matrixL().solve(Eigen::MatrixXd::Identity(c.rows(), c.cols()));
}

Vector2d fit(const PairLikelihood& like, Vector2d x) {
  for (int round = 0; round < 2; ++round) {
    auto* cost = new ceres::DynamicNumericDiffCostFunction<PairCost, ceres::CENTRAL>(
        new PairCost{&like, whitening(like, x(0), x(1))});
    cost->AddParameterBlock(2);
    cost->SetNumResiduals(like.size());
    ceres::Problem problem;
    problem.AddResidualBlock(cost, nullptr, x.data());
    for (int a = 0; a < 2; ++a) {
      problem.SetParameterLowerBound(x.data(), a, 0.0);
      problem.SetParameterUpperBound(x.data(), a, like.length(a));
    }
    ceres::Solver::Options o;
    o.max_num_iterations = 60;
    o.function_tolerance = 1e-14;
    o.parameter_tolerance = 1e-12;
    o.gradient_tolerance = 1e-16;
    o.logging_type = ceres::SILENT;
    ceres::Solver::Summary sum;
    ceres::Solve(o, &problem, &sum);
  }
  return x;
}

// Golden-section minimum of f on [a, b].
template <class F>
double golden(F f, double a, double b, double& fmin) {
  const double r = 0.6180339887498949;
  double x1 = b - r * (b - a), x2 = a + r * (b - a), f1 = f(x1), f2 = f(x2);
  for (int i = 0; i < 48 && b - a > 1e-6; ++i) {
    if (f1 < f2) {
      b = x2;
      x2 = x1;
      f2 = f1;
      x1 = b - r * (b - a);
      f1 = f(x1);
    } else {
      a = x1;
      x1 = x2;
      f1 = f2;
      x2 = a + r * (b - a);
      f2 = f(x2);
    }
  }
  fmin = std::min(f1, f2);
  return f1 < f2 ? x1 : x2;
}

void fisher_summary(PairResult& r, double dchi2, double li, double lj) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(r.fisher);
  r.eigenvalues = es.eigenvalues();
  r.eigenvectors = es.eigenvectors();
  const double lmax = std::max(r.eigenvalues(1), 0.0), lmin = r.eigenvalues(0);
  r.rank = lmax <= 0 ? 0 : (lmin > 1e-12 * lmax ? 2 : 1);
  r.condition = r.rank == 2 ? lmax / lmin : kInf;
  const double len[2] = {li, lj};
  if (r.rank == 2) {
    const Eigen::Matrix2d inv = r.fisher.inverse();
    r.sigma_m = Vector2d(std::sqrt(inv(0, 0)), std::sqrt(inv(1, 1)));
    r.correlation = inv(0, 1) / (r.sigma_m(0) * r.sigma_m(1));
    r.weak_extent_m = std::sqrt(dchi2 / lmin);
    for (int a = 0; a < 2; ++a) {
      const double h = std::sqrt(dchi2 * inv(a, a));
      r.interval_m(a, 0) = std::max(0.0, r.x_m(a) - h);
      r.interval_m(a, 1) = std::min(len[a], r.x_m(a) + h);
    }
  } else {
    r.sigma_m = Vector2d(kInf, kInf);
    r.weak_extent_m = kInf;
    for (int a = 0; a < 2; ++a) r.interval_m.row(a) << 0.0, len[a];
  }
}

}  // namespace

double log_sum_exp(const std::vector<double>& v) {
  double m = -kInf;
  for (double x : v) m = std::max(m, x);
  if (!std::isfinite(m)) return m;
  double s = 0;
  for (double x : v) s += std::exp(x - m);
  return m + std::log(s);
}

std::vector<PairHypothesis> pair_hypotheses(int n_booms, bool sequence, int only_i, int only_j) {
  std::vector<PairHypothesis> hs;
  const BoomMode modes[2] = {BoomMode::Severed, BoomMode::Undeployed};
  for (int i = 0; i < n_booms; ++i)
    for (int j = 0; j < n_booms; ++j) {
      if (i == j || (!sequence && j < i)) continue;
      if (only_i >= 0 &&
          !((i == only_i && j == only_j) || (!sequence && i == only_j && j == only_i)))
        continue;
      for (BoomMode mi : modes)
        for (BoomMode mj : modes) hs.push_back({i, j, mi, mj});
    }
  return hs;
}

Eigen::Vector2d ocs_tilt(const Vector3d& m, const char* what) {
  require(m.allFinite(), std::string(what) + ": not finite");
  const double s = m.cwiseAbs().maxCoeff();
  require(s > 0, std::string(what) + ": zero vector");
  require(m.z() / s > 0, std::string(what) + ": m_z <= 0 (tilt undefined)");
  return Eigen::Vector2d(m.x() / m.z(), m.y() / m.z());
}

namespace {

// The full model: tilts from solve() at the nominal fuel and at fuel +-
// fuel_step, less the intact tilt at each.
class ModelForward : public PairForward {
 public:
  ModelForward(const Spacecraft& sc, const TwoBoomOptions& opt, const PairHypothesis& h)
      : sc_(&sc), opt_(opt), h_(h) {
    require(std::isfinite(opt.fuel_step) && opt.fuel_step > 0 && opt.fuel_step <= 0.2,
            "fuel step must be in (0, 0.2]");
    bounds_[0] = sc.booms[h.first].parts.boundaries();
    bounds_[1] = sc.booms[h.second].parts.boundaries();
    fuel_lo_ = std::max(0.0, opt.fuel - opt.fuel_step);
    fuel_hi_ = std::min(1.0, opt.fuel + opt.fuel_step);
    t0_mid_ = model_tilt(intact_state(sc, opt.fuel));
    t0_lo_ = model_tilt(intact_state(sc, fuel_lo_));
    t0_hi_ = model_tilt(intact_state(sc, fuel_hi_));
  }
  const std::vector<double>& boundaries(int a) const override { return bounds_[a]; }
  void predict(double xi, double xj, Eigen::VectorXd& d, Eigen::VectorXd* g) const override {
    const int n = sequence_ ? 2 : 1;
    d = tilts(xi, xj, opt_.fuel) - t0_mid_.replicate(n, 1);
    if (!g) return;
    if (opt_.fuel_sigma > 0 && fuel_hi_ > fuel_lo_)
      *g = ((tilts(xi, xj, fuel_hi_) - t0_hi_.replicate(n, 1)) -
            (tilts(xi, xj, fuel_lo_) - t0_lo_.replicate(n, 1))) /
           (fuel_hi_ - fuel_lo_);
    else
      *g = Eigen::VectorXd::Zero(2 * n);
  }
  void set_sequence(bool s) { sequence_ = s; }

 private:
  Eigen::Vector2d model_tilt(const State& st) const {
    SolveOptions so;
    so.tol_rad = 1e-11;  // below the noise by 1e-6: smooth enough for differences
    const MassProps p = solve(*sc_, st, so);
    return Eigen::Vector2d(p.mpa.x() / p.mpa.z(), p.mpa.y() / p.mpa.z());
  }
  Eigen::VectorXd tilts(double xi, double xj, double fuel) const {
    State st = intact_state(*sc_, fuel);
    st.booms[h_.first] = {std::clamp(xi / length(0), 0.0, 1.0), h_.mode_first};
    Eigen::VectorXd t(sequence_ ? 4 : 2);
    if (sequence_) t.head<2>() = model_tilt(st);
    st.booms[h_.second] = {std::clamp(xj / length(1), 0.0, 1.0), h_.mode_second};
    t.tail<2>() = model_tilt(st);
    return t;
  }
  const Spacecraft* sc_;
  TwoBoomOptions opt_;
  PairHypothesis h_;
  bool sequence_ = false;
  std::vector<double> bounds_[2];
  double fuel_lo_ = 0, fuel_hi_ = 0;
  Eigen::Vector2d t0_lo_, t0_mid_, t0_hi_;  // intact tilts at the three fuels
};

// The tables through the library: per table, the first event's shift from
// boom `first`'s single-break curves (table_shift, bt_locate's) and both
// booms' from bt_pair_tilt, less the intact tilt; the fuel combined as
// bt_locate and bt_locate_pair do (fuel_blend).  The tables must outlive it.
class TableForward : public PairForward {
 public:
  TableForward(const Loaded& L, const TwoBoomOptions& opt, const PairHypothesis& h, bool sequence)
      : L_(&L), fuel_(opt.fuel), h_(h), sequence_(sequence) {
    bounds_[0] = table_boundaries(L.t[0], h.first);
    bounds_[1] = table_boundaries(L.t[0], h.second);
    for (size_t k = 0; k < L.t.size(); ++k) {
      double tl[2];
      require(bt_pair_tilt(&L.t[k], h.first, static_cast<uint32_t>(h.mode_first), 0.0, h.second,
                           static_cast<uint32_t>(h.mode_second), 0.0, tl) == BT_OK,
              L.files[k] + " holds no pair section for booms " + std::to_string(h.first + 1) +
                  " and " + std::to_string(h.second + 1) + " in these modes");
    }
  }
  const std::vector<double>& boundaries(int a) const override { return bounds_[a]; }
  void predict(double xi, double xj, Eigen::VectorXd& d, Eigen::VectorXd* g) const override {
    const int n = sequence_ ? 4 : 2;
    const double x[2] = {std::clamp(xi, 0.0, length(0)), std::clamp(xj, 0.0, length(1))};
    auto one = [&](const bt_table& t, double* s) {
      if (sequence_) table_shift(t, h_.first, static_cast<int>(h_.mode_first), x[0], s);
      double tl[2];
      const int rc = bt_pair_tilt(&t, h_.first, static_cast<uint32_t>(h_.mode_first), x[0],
                                  h_.second, static_cast<uint32_t>(h_.mode_second), x[1], tl);
      if (rc != BT_OK) throw InputError(std::string("bt_pair_tilt: ") + bt_strerror(rc));
      s[n - 2] = tl[0] - t.intact_tilt[0];
      s[n - 1] = tl[1] - t.intact_tilt[1];
    };
    Eigen::VectorXd gg(n);
    d.resize(n);
    fuel_blend(*L_, fuel_, n, one, d.data(), gg.data());
    if (g) *g = gg;
  }

 private:
  const Loaded* L_;
  double fuel_;
  PairHypothesis h_;
  bool sequence_;
  std::vector<double> bounds_[2];
};

}  // namespace

// The observed shifts and their noise covariance C0 (both shifts of a
// sequence share the "before" observation).
void PairLikelihood::observe(const TwoBoomObservation& obs, const PairHypothesis& h, int n_booms) {
  const TwoBoomOptions& opt = opt_;
  require(h.first >= 0 && h.first < n_booms && h.second >= 0 && h.second < n_booms,
          "boom index outside 1.." + std::to_string(n_booms));
  require(h.first != h.second, "the two booms must differ");
  require(obs.after.size() == 1 || obs.after.size() == 2,
          "after: give one MPA (one event) or two (a sequence)");
  require(std::isfinite(opt.sigma_rad) && opt.sigma_rad > 0, "sigma must be > 0 and finite");
  require(std::isfinite(opt.model_sigma_rad) && opt.model_sigma_rad >= 0,
          "model sigma must be >= 0");
  require(std::isfinite(opt.fuel) && opt.fuel >= 0 && opt.fuel <= 1, "fuel must be in [0, 1]");
  require(std::isfinite(opt.fuel_sigma) && opt.fuel_sigma >= 0, "fuel sigma must be >= 0");
  const Eigen::Vector2d tb = ocs_tilt(obs.before, "before");
  const int n = static_cast<int>(obs.after.size());
  s_.resize(2 * n);
  for (int k = 0; k < n; ++k)
    s_.segment<2>(2 * k) = ocs_tilt(obs.after[k], k ? "second after" : "after") - tb;
  const double v = opt.sigma_rad * opt.sigma_rad,
               s2 = 2 * v + opt.model_sigma_rad * opt.model_sigma_rad;
  c0_ = Eigen::MatrixXd::Identity(2 * n, 2 * n) * s2;
  if (n == 2) {  // both shifts share the "before" observation
    c0_.block<2, 2>(0, 2) = Eigen::Matrix2d::Identity() * v;
    c0_.block<2, 2>(2, 0) = Eigen::Matrix2d::Identity() * v;
  }
  ln_det_c0_ = std::log(c0_.determinant());
}

PairLikelihood::PairLikelihood(const Spacecraft& sc, const TwoBoomObservation& obs,
                               const TwoBoomOptions& opt, const PairHypothesis& h)
    : opt_(opt), h_(h) {
  observe(obs, h, static_cast<int>(sc.booms.size()));
  auto f = std::make_shared<ModelForward>(sc, opt, h);
  f->set_sequence(obs.after.size() == 2);
  fwd_ = f;
}

PairLikelihood::PairLikelihood(const Loaded& L, const TwoBoomObservation& obs,
                               const TwoBoomOptions& opt, const PairHypothesis& h)
    : opt_(opt), h_(h) {
  require(!L.t.empty(), "no tables");
  observe(obs, h, static_cast<int>(L.t[0].boom_count));
  require(opt.fuel >= L.fuel_min() && opt.fuel <= L.fuel_max(),
          "fuel outside the tables' fuel fractions (no extrapolation)");
  fwd_ = std::make_shared<TableForward>(L, opt, h, obs.after.size() == 2);
}

bool PairLikelihood::predict(double xi, double xj, Eigen::VectorXd& d, Eigen::VectorXd* g) const {
  try {
    fwd_->predict(xi, xj, d, g);
  } catch (const std::exception&) {  // ConvergenceError, a library status: no prediction here
    return false;
  }
  return d.allFinite();
}

Eigen::MatrixXd PairLikelihood::covariance(const Eigen::VectorXd& g) const {
  return c0_ + opt_.fuel_sigma * opt_.fuel_sigma * g * g.transpose();
}

double PairLikelihood::neg2ll(double xi, double xj, double* chi2) const {
  Eigen::VectorXd d, g;
  if (!predict(xi, xj, d, &g)) return kInf;
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance(g));
  const Eigen::VectorXd r = s_ - d;
  const double q = r.dot(llt.solve(r));
  const double ln_det = 2 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
  if (chi2) *chi2 = q;
  return q + ln_det - ln_det_c0_;
}

Eigen::MatrixXd PairLikelihood::jacobian(double xi, double xj) const {
  Eigen::MatrixXd J(size(), 2);
  const double x[2] = {xi, xj};
  for (int a = 0; a < 2; ++a) {
    const double h = 1e-3, lo = std::max(0.0, x[a] - h), hi = std::min(length(a), x[a] + h);
    Eigen::VectorXd dp, dm;
    const bool ok = a == 0 ? predict(hi, xj, dp, nullptr) && predict(lo, xj, dm, nullptr)
                           : predict(xi, hi, dp, nullptr) && predict(xi, lo, dm, nullptr);
    J.col(a) = ok ? Eigen::VectorXd((dp - dm) / (hi - lo)) : Eigen::VectorXd::Zero(size());
  }
  return J;
}

Eigen::Matrix2d PairLikelihood::fisher(double xi, double xj) const {
  Eigen::VectorXd d, g;
  if (!predict(xi, xj, d, &g)) g = Eigen::VectorXd::Zero(size());
  const Eigen::MatrixXd J = jacobian(xi, xj);
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance(g));
  return J.transpose() * llt.solve(J);
}

namespace {

// The search state of one hypothesis: the likelihood, its coarse grid and
// the count of likelihood evaluations.
struct Search {
  const PairLikelihood& like;
  const TwoBoomOptions& opt;
  std::vector<double> gi, gj;  // coarse nodes along each boom
  Eigen::MatrixXd grid;        // -2 ln L at the nodes
  int evals = 0;
  double f(double xi, double xj) {
    ++evals;
    return like.neg2ll(xi, xj);
  }
};

// Starts: the grid's local minima (8-neighbourhood), best first, at most
// max_starts.
std::vector<std::pair<double, Vector2d>> grid_starts(const Search& s) {
  const Eigen::MatrixXd& g = s.grid;
  const int ni = static_cast<int>(g.rows()), nj = static_cast<int>(g.cols());
  std::vector<std::pair<double, Vector2d>> starts;
  for (int a = 0; a < ni; ++a)
    for (int b = 0; b < nj; ++b) {
      bool low = std::isfinite(g(a, b));
      for (int da = -1; da <= 1 && low; ++da)
        for (int db = -1; db <= 1 && low; ++db) {
          const int aa = a + da, bb = b + db;
          if ((da || db) && aa >= 0 && aa < ni && bb >= 0 && bb < nj && g(aa, bb) < g(a, b))
            low = false;
        }
      if (low) starts.push_back({g(a, b), Vector2d(s.gi[a], s.gj[b])});
    }
  require(!starts.empty(), "the model did not converge anywhere on the grid");
  std::sort(starts.begin(), starts.end(),
            [](const auto& p, const auto& q) { return p.first < q.first; });
  if (static_cast<int>(starts.size()) > s.opt.max_starts) starts.resize(s.opt.max_starts);
  return starts;
}

// Each start refined by Ceres (kept if the fit does not improve on it);
// distinct minima, best first.
std::vector<PairSolution> refine_starts(Search& s) {
  std::vector<PairSolution> sols;
  for (const auto& st : grid_starts(s)) {
    const Vector2d x = fit(s.like, st.second);
    PairSolution sol;
    sol.x_m = x;
    sol.neg2ll = s.like.neg2ll(x(0), x(1), &sol.chi2);
    ++s.evals;
    if (!(sol.neg2ll <= st.first)) {  // the fit did not improve on its start: keep the start
      sol.x_m = st.second;
      sol.neg2ll = s.like.neg2ll(st.second(0), st.second(1), &sol.chi2);
    }
    bool dup = false;
    for (const auto& o : sols)
      if ((o.x_m - sol.x_m).cwiseAbs().maxCoeff() < 1e-3) dup = true;
    if (!dup) sols.push_back(sol);
  }
  std::sort(sols.begin(), sols.end(),
            [](const auto& p, const auto& q) { return p.neg2ll < q.neg2ll; });
  return sols;
}

void set_best(PairResult& r, const PairSolution& s, const PairLikelihood& like, double dchi2) {
  r.x_m = s.x_m;
  r.neg2ll_min = s.neg2ll;
  r.chi2_min = s.chi2;
  r.f_b = Vector2d(s.x_m(0) / like.length(0), s.x_m(1) / like.length(1));
  r.fisher = like.fisher(s.x_m(0), s.x_m(1));
  fisher_summary(r, dchi2, like.length(0), like.length(1));
}

// The consistent set traced as the profile along the weak axis u: for each
// u, the best w (golden section around the best grid node of the slice).
struct Profile {
  struct Slice {
    CurvePoint p;
    double fisher_w;  // Fisher information across the valley (the w axis)
  };
  Search& s;
  int ua;                         // 0: u is X_i, 1: u is X_j
  const std::vector<double>& ug;  // grid nodes along u
  const std::vector<double>& ws;  // grid nodes along w
  std::vector<Slice> prof;

  Profile(Search& search, int u_axis)
      : s(search),
        ua(u_axis),
        ug(u_axis == 0 ? search.gi : search.gj),
        ws(u_axis == 0 ? search.gj : search.gi) {}
  double u_of(const CurvePoint& p) const { return ua == 0 ? p.xi : p.xj; }
  // The slice at u; `node` >= 0: u is that grid node (its row is known).
  void slice(double u, int node) {
    auto fw = [&](double w) { return ua == 0 ? s.f(u, w) : s.f(w, u); };
    size_t kb = 0;
    double fb = kInf;
    for (size_t k = 0; k < ws.size(); ++k) {
      const double fk = node >= 0 ? (ua == 0 ? s.grid(node, k) : s.grid(k, node)) : fw(ws[k]);
      if (fk < fb) {
        fb = fk;
        kb = k;
      }
    }
    if (!std::isfinite(fb)) return;
    double fm;
    const double w = golden(fw, ws[kb > 0 ? kb - 1 : 0], ws[std::min(kb + 1, ws.size() - 1)], fm);
    CurvePoint p{0, 0, std::min(fm, fb)};
    const double wb = fm < fb ? w : ws[kb];
    p.xi = ua == 0 ? u : wb;
    p.xj = ua == 0 ? wb : u;
    prof.push_back({p, s.like.fisher(p.xi, p.xj)(1 - ua, 1 - ua)});
  }
  double lowest(double fmin) const {
    for (const auto& q : prof) fmin = std::min(fmin, q.p.neg2ll);
    return fmin;
  }
  // Largest extent along either axis of the slices inside the set.
  double span(double fmin_start, double dchi2) const {
    double lo[2] = {kInf, kInf}, hi[2] = {-kInf, -kInf};
    const double fmin = lowest(fmin_start);
    for (const auto& q : prof)
      if (q.p.neg2ll <= fmin + dchi2) {
        lo[0] = std::min(lo[0], q.p.xi);
        hi[0] = std::max(hi[0], q.p.xi);
        lo[1] = std::min(lo[1], q.p.xj);
        hi[1] = std::max(hi[1], q.p.xj);
      }
    return std::max(hi[0] - lo[0], hi[1] - lo[1]);
  }
  // On the grid nodes first, then -- if the set is long or not resolved --
  // between them too; sorted by u.
  void trace(const PairResult& r, double reach) {
    for (size_t k = 0; k < ug.size(); ++k) slice(ug[k], static_cast<int>(k));
    if (span(r.neg2ll_min, s.opt.dchi2) > 2 * reach || !(r.rank == 2 && r.weak_extent_m <= reach))
      for (size_t k = 0; k + 1 < ug.size(); ++k)
        for (int m = 1; m < s.opt.curve_refine; ++m)
          slice(ug[k] + (ug[k + 1] - ug[k]) * m / s.opt.curve_refine, -1);
    std::sort(prof.begin(), prof.end(),
              [&](const Slice& a, const Slice& b) { return u_of(a.p) < u_of(b.p); });
  }
};

// ln (1/(L_i L_j)) int int L: Laplace over the distinct minima inside the
// set when identifiable, else the slices' Laplace terms integrated along u.
double log_evidence(const PairResult& r, const Profile& pr, const PairLikelihood& like,
                    double dchi2) {
  std::vector<double> terms;
  if (r.identifiable) {
    for (const auto& s : r.solutions) {
      if (s.neg2ll > r.neg2ll_min + dchi2) continue;
      const double det = like.fisher(s.x_m(0), s.x_m(1)).determinant();
      if (det > 0) terms.push_back(-0.5 * s.neg2ll + std::log(kTwoPi) - 0.5 * std::log(det));
    }
  } else {  // trapezoid along u
    const auto& prof = pr.prof;
    for (size_t k = 0; k < prof.size(); ++k) {
      const double du_l = k > 0 ? pr.u_of(prof[k].p) - pr.u_of(prof[k - 1].p) : 0.0;
      const double du_r = k + 1 < prof.size() ? pr.u_of(prof[k + 1].p) - pr.u_of(prof[k].p) : 0.0;
      const double width = 0.5 * (du_l + du_r);
      const double fw = prof[k].fisher_w;
      const double sl =
          fw > 0 ? 0.5 * std::log(kTwoPi / fw) : std::log(pr.ws.back() - pr.ws.front());
      if (width > 0) terms.push_back(-0.5 * prof[k].p.neg2ll + sl + std::log(width));
    }
  }
  return log_sum_exp(terms) - std::log(like.length(0) * like.length(1));
}

// One hypothesis searched on its likelihood (probability left 0).
PairResult search_pair(const PairLikelihood& like, const TwoBoomOptions& opt,
                       const PairHypothesis& h) {
  Search s{like,
           opt,
           nodes(like.boundaries(0), opt.main_cells, opt.part_cells),
           nodes(like.boundaries(1), opt.main_cells, opt.part_cells),
           {},
           0};
  s.grid.resize(static_cast<Eigen::Index>(s.gi.size()), static_cast<Eigen::Index>(s.gj.size()));
  for (size_t a = 0; a < s.gi.size(); ++a)
    for (size_t b = 0; b < s.gj.size(); ++b) s.grid(a, b) = s.f(s.gi[a], s.gj[b]);
  PairResult r;
  r.h = h;
  r.solutions = refine_starts(s);
  set_best(r, r.solutions.front(), like, opt.dchi2);
  const double reach = opt.identifiable_extent * std::min(like.length(0), like.length(1));

  // The consistent set, traced as the profile along the weak axis.  Local
  // Fisher information alone misses valleys that bend at the hardware
  // boundaries.
  const Eigen::Vector2d v = r.eigenvectors.col(0);
  r.curve_along_first = std::fabs(v(0)) >= std::fabs(v(1));
  Profile pr(s, r.curve_along_first ? 0 : 1);
  pr.trace(r, reach);
  if (pr.lowest(r.neg2ll_min) < r.neg2ll_min) {  // the profile found a lower point than the starts
    const auto it =
        std::min_element(pr.prof.begin(), pr.prof.end(),
                         [](const auto& p, const auto& q) { return p.p.neg2ll < q.p.neg2ll; });
    PairSolution best{Vector2d(it->p.xi, it->p.xj), it->p.neg2ll, 0};
    like.neg2ll(it->p.xi, it->p.xj, &best.chi2);
    r.solutions.insert(r.solutions.begin(), best);
    set_best(r, best, like, opt.dchi2);
  }
  r.identifiable =
      r.rank == 2 && r.weak_extent_m <= reach && pr.span(r.neg2ll_min, opt.dchi2) <= 2 * reach;
  r.log_evidence = log_evidence(r, pr, like, opt.dchi2);
  for (const auto& sl : pr.prof)
    if (sl.p.neg2ll <= r.neg2ll_min + opt.dchi2) r.curve.push_back(sl.p);
  // keep the minima inside the 3-sigma set only
  r.solutions.erase(
      std::remove_if(r.solutions.begin(), r.solutions.end(),
                     [&](const PairSolution& q) { return q.neg2ll > r.neg2ll_min + opt.dchi2; }),
      r.solutions.end());
  r.evaluations = s.evals;
  return r;
}

void check_search(const TwoBoomOptions& opt) {
  require(
      opt.main_cells >= 2 && opt.part_cells >= 1 && opt.curve_refine >= 1 && opt.max_starts >= 1,
      "grid sizes must be positive");
  require(std::isfinite(opt.dchi2) && opt.dchi2 > 0, "dchi2 must be > 0");
}

// Every hypothesis by `one` (in parallel), probabilities among them, sorted.
template <class One>
std::vector<PairResult> search_all(const TwoBoomOptions& opt,
                                   const std::vector<PairHypothesis>& hyps, One one) {
  require(!hyps.empty(), "no pair hypotheses");
  std::vector<PairResult> out(hyps.size());
  std::vector<std::string> errors(hyps.size());
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const int n = static_cast<int>(hyps.size());
  parallel_for(n, std::min(n, opt.threads > 0 ? opt.threads : static_cast<int>(std::min(hw, 8u))),
               [&](int k) {
                 try {
                   out[k] = one(hyps[k]);
                 } catch (const std::exception& e) {
                   errors[k] = e.what();
                 }
               });
  for (const auto& e : errors)
    if (!e.empty()) throw InputError(e);
  std::vector<double> le;
  for (const auto& r : out) le.push_back(r.log_evidence);
  const double z = log_sum_exp(le);
  for (auto& r : out) r.probability = std::isfinite(z) ? std::exp(r.log_evidence - z) : 0.0;
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& p, const auto& q) { return p.probability > q.probability; });
  return out;
}

}  // namespace

PairResult locate_pair(const Spacecraft& sc, const TwoBoomObservation& obs,
                       const TwoBoomOptions& opt, const PairHypothesis& h) {
  check_search(opt);
  return search_pair(PairLikelihood(sc, obs, opt, h), opt, h);
}

PairResult locate_pair(const Loaded& tables, const TwoBoomObservation& obs,
                       const TwoBoomOptions& opt, const PairHypothesis& h) {
  check_search(opt);
  return search_pair(PairLikelihood(tables, obs, opt, h), opt, h);
}

std::vector<PairResult> locate_pairs(const Spacecraft& sc, const TwoBoomObservation& obs,
                                     const TwoBoomOptions& opt,
                                     const std::vector<PairHypothesis>& hyps) {
  return search_all(opt, hyps,
                    [&](const PairHypothesis& h) { return locate_pair(sc, obs, opt, h); });
}

std::vector<PairResult> locate_pairs(const Loaded& tables, const TwoBoomObservation& obs,
                                     const TwoBoomOptions& opt,
                                     const std::vector<PairHypothesis>& hyps) {
  return search_all(opt, hyps,
                    [&](const PairHypothesis& h) { return locate_pair(tables, obs, opt, h); });
}

}  // namespace boomtab
