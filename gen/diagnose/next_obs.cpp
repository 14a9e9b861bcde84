#include "diagnose/next_obs.hpp"

#include <algorithm>
#include <cmath>

#include "diagnose/regimes.hpp"

namespace boomtab::diag {

namespace {

// What the rows so far know about one model: its parameters and the
// precision of its free parameters, (C + 1e8 N N^T)^-1 for pinv_sym's
// covariance C and null directions N: the rows' Gram matrix on its range,
// 1e-8 on the directions the rows leave free.
struct Known {
  std::vector<std::string> model;
  std::vector<double> u;
  Eigen::MatrixXd prior;
};

Known known(const Linearization& L, unsigned mask, const std::vector<double>& u) {
  Known k;
  k.model = model_of(L, mask);
  k.u = u;
  const std::vector<int> I = lin_columns(L, mask);
  Eigen::MatrixXd G(I.size(), I.size());
  for (size_t i = 0; i < I.size(); ++i)
    for (size_t j = 0; j < I.size(); ++j) G(i, j) = L.Q(I[i], I[j]);
  Eigen::MatrixXd C, N;
  pinv_sym(G, C, N);
  // N spans eigenvectors of G: G less its part there, 1e-8 in its place.
  k.prior = G - N * (N.transpose() * G * N) * N.transpose() + 1e-8 * N * N.transpose();
  return k;
}

// At one probe: the difference of the two models' predictions (sigma
// units) and each model's Jacobian there.
struct Diff {
  Vector2d d;
  Eigen::MatrixXd Ja, Jb;
};

Eigen::MatrixXd jac(const Linearization& Lp, const Eigen::MatrixXd& rows, const Known& k) {
  const std::vector<int> I = lin_columns(Lp, mask_of(Lp, k.model));
  Eigen::MatrixXd J(2, I.size());
  for (size_t j = 0; j < I.size(); ++j) J.col(j) = rows.col(I[j]);
  return J;
}

Diff diff_at(const Linearization& Lp, size_t i, const Known& a, const Known& b) {
  const Eigen::MatrixXd rows = Lp.X.middleRows(2 * i, 2);
  return {rows * (lin_coeffs(Lp, mask_of(Lp, b.model), b.u) -
                  lin_coeffs(Lp, mask_of(Lp, a.model), a.u)),
          jac(Lp, rows, a), jac(Lp, rows, b)};
}

struct Step {
  size_t probe;
  int rows;
};

struct Alt {
  Known k;
  std::string label;
  double now = 0;
};

// Two models of the confused group the plan must tell apart.
struct Pair {
  const Known* a;
  const Known* b;
};

PlanStep step_of(const ProbeSet& P, const Step& s) {
  PlanStep r;
  r.probe = P.probes[s.probe].state;
  r.fuel = r.probe.fuel;
  r.fuel_band = fuel_band(r.fuel, 0.1);
  r.state = P.probes[s.probe].label;
  r.rows = s.rows;
  r.outside_domain = !P.probes[s.probe].observed;
  return r;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (size_t k = 0; k < v.size(); ++k) s += (k ? " + " : "") + v[k];
  return s;
}

// The design's directions: each pair both ways (either model the truth, the
// other refitting), per probe its band's nodes stacked and weighted.
std::vector<DesignDir> design_dirs(const ProbeSet& P, const std::vector<Pair>& pairs) {
  std::vector<DesignDir> dirs;
  for (const Pair& q : pairs)
    for (const bool a : {true, false}) {
      const Known& k = a ? *q.a : *q.b;
      DesignDir dir;
      dir.prior = k.prior;
      const int nk = int(k.prior.rows());
      for (const Probe& pr : P.probes) {
        const int nn = int(pr.nodes.size());
        Eigen::VectorXd D(2 * nn);
        Eigen::MatrixXd J(2 * nn, nk);
        for (int j = 0; j < nn; ++j) {
          const Diff df = diff_at(P.L, pr.nodes[j], *q.a, *q.b);
          const double w = std::sqrt(pr.weights[j]);
          D.segment<2>(2 * j) = w * df.d;
          if (nk) J.middleRows(2 * j, 2) = w * (a ? df.Ja : df.Jb);
        }
        dir.D.push_back(D);
        dir.J.push_back(J);
      }
      dirs.push_back(std::move(dir));
    }
  return dirs;
}

std::vector<Step> plan_rows(const std::vector<DesignDir>& dirs) {
  const std::vector<int> rows = design_rows(dirs, kPlanBic, kMaxFurtherRows, kMaxPlanSteps);
  std::vector<Step> plan;
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i] > 0) plan.push_back({i, rows[i]});
  std::stable_sort(plan.begin(), plan.end(),
                   [](const Step& x, const Step& y) { return x.rows > y.rows; });
  return plan;
}

// Expected |dBIC| between the two models of pair k (directions 2k, 2k + 1
// of design_dirs) with the plan added: the smaller of the two directions
// (either one being the truth), the loss the design maximised.
double separation(const std::vector<DesignDir>& dirs, size_t k, const std::vector<Step>& plan) {
  std::vector<double> m(dirs[2 * k].D.size(), 0.0);
  for (const Step& s : plan) m[s.probe] += s.rows;
  return std::min(design_loss(dirs[2 * k], m), design_loss(dirs[2 * k + 1], m));
}

}  // namespace

// ---- the design of further rows (next_obs.hpp) ----

namespace {

// Per probe of one direction: A = J^T J, b = J^T D, c = D^T D.
struct Pre {
  Eigen::MatrixXd prior;
  std::vector<Eigen::MatrixXd> A;
  std::vector<Eigen::VectorXd> b;
  std::vector<double> c;
};

struct Sums {
  Eigen::MatrixXd A;
  Eigen::VectorXd b;
  double c = 0;
};

Pre pre_of(const DesignDir& q) {
  Pre p;
  p.prior = q.prior;
  for (size_t i = 0; i < q.D.size(); ++i) {
    p.A.push_back(q.J[i].transpose() * q.J[i]);
    p.b.push_back(q.J[i].transpose() * q.D[i]);
    p.c.push_back(q.D[i].squaredNorm());
  }
  return p;
}

Sums sums_of(const Pre& p, const std::vector<double>& m) {
  const int k = int(p.prior.rows());
  Sums s{Eigen::MatrixXd::Zero(k, k), Eigen::VectorXd::Zero(k), 0};
  for (size_t i = 0; i < m.size(); ++i)
    if (m[i] > 0) {
      s.A += m[i] * p.A[i];
      s.b += m[i] * p.b[i];
      s.c += m[i] * p.c[i];
    }
  return s;
}

// min over theta of c - 2 b^T theta + theta^T (prior + A) theta, and its theta.
double value(const Eigen::MatrixXd& prior, const Eigen::MatrixXd& A, const Eigen::VectorXd& b,
             double c, Eigen::VectorXd* theta) {
  if (b.size() == 0) return c;
  const Eigen::MatrixXd M = prior + A;
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  const Eigen::VectorXd t = llt.info() == Eigen::Success
                                ? Eigen::VectorXd(llt.solve(b))
                                : Eigen::VectorXd(M.completeOrthogonalDecomposition().solve(b));
  if (theta) *theta = t;
  return std::max(0.0, c - b.dot(t));
}

// Smallest value over the directions, for totals S scaled by t.
double min_value(const std::vector<Pre>& pre, const std::vector<Sums>& S, double t) {
  double v = INFINITY;
  for (size_t q = 0; q < pre.size(); ++q)
    v = std::min(v, value(pre[q].prior, t * S[q].A, t * S[q].b, t * S[q].c, nullptr));
  return v;
}

double min_value(const std::vector<Pre>& pre, const std::vector<double>& m) {
  std::vector<Sums> S;
  for (const Pre& p : pre) S.push_back(sums_of(p, m));
  return min_value(pre, S, 1.0);
}

// A smooth lower bound of the smallest value (soft-min at temperature tau).
double soft_min(const std::vector<double>& v, double tau) {
  const double lo = *std::min_element(v.begin(), v.end());
  double z = 0;
  for (double x : v) z += std::exp(-(x - lo) / tau);
  return lo - tau * std::log(z);
}

// Frank-Wolfe on the soft-min of the directions' values over allocations of
// B rows to the candidate probes (each value is concave in the rows, so the
// soft-min is too): the vertex of steepest ascent, then a golden-section
// line search towards it. m: the start (summing to B over `cand`), and the result.
void maximise(const std::vector<Pre>& pre, const std::vector<size_t>& cand, double B,
              std::vector<double>& m, int iters) {
  const size_t nq = pre.size();
  for (int it = 0; it < iters; ++it) {
    std::vector<Sums> S(nq);
    std::vector<double> v(nq);
    std::vector<Eigen::VectorXd> th(nq);
    for (size_t q = 0; q < nq; ++q) {
      S[q] = sums_of(pre[q], m);
      v[q] = value(pre[q].prior, S[q].A, S[q].b, S[q].c, &th[q]);
    }
    const double lo = *std::min_element(v.begin(), v.end());
    const double tau = std::max(0.2, 0.02 * lo);
    std::vector<double> w(nq);
    for (size_t q = 0; q < nq; ++q) w[q] = std::exp(-(v[q] - lo) / tau);
    // d value_q / d m_i = |D_i - J_i theta_q|^2 (envelope theorem)
    size_t best = cand[0];
    double gbest = -INFINITY;
    for (size_t i : cand) {
      double g = 0;
      for (size_t q = 0; q < nq; ++q) {
        if (w[q] < 1e-12) continue;
        const Pre& p = pre[q];
        double gi = p.c[i];
        if (th[q].size()) gi += th[q].dot(p.A[i] * th[q]) - 2 * p.b[i].dot(th[q]);
        g += w[q] * gi;
      }
      if (g > gbest) gbest = g, best = i;
    }
    auto along = [&](double gam) {
      std::vector<double> vv(nq);
      for (size_t q = 0; q < nq; ++q) {
        const Pre& p = pre[q];
        const double s = (1 - gam), e = gam * B;
        vv[q] = value(p.prior, s * S[q].A + e * p.A[best], s * S[q].b + e * p.b[best],
                      s * S[q].c + e * p.c[best], nullptr);
      }
      return soft_min(vv, tau);
    };
    // golden section on [0, 1]
    const double gr = 0.5 * (std::sqrt(5.0) - 1);
    double a = 0, b = 1, x1 = b - gr * (b - a), x2 = a + gr * (b - a);
    double f1 = along(x1), f2 = along(x2);
    for (int k = 0; k < 24; ++k) {
      if (f1 < f2) {
        a = x1, x1 = x2, f1 = f2, x2 = a + gr * (b - a), f2 = along(x2);
      } else {
        b = x2, x2 = x1, f2 = f1, x1 = b - gr * (b - a), f1 = along(x1);
      }
    }
    double gam = 0.5 * (a + b);
    const double f0 = soft_min(v, tau), fe = along(1.0);
    if (fe > std::max(f0, along(gam))) gam = 1.0;
    if (!(along(gam) > f0 + 1e-9 * std::max(1.0, std::fabs(f0)))) break;  // no ascent left
    for (size_t i : cand) m[i] *= (1 - gam);
    m[best] += gam * B;
  }
}

// The smallest scale t in (0, tmax] at which allocation m reaches the target
// (tmax if it does not).
double scale_to(const std::vector<Pre>& pre, const std::vector<double>& m, double target,
                double tmax) {
  std::vector<Sums> S;
  for (const Pre& p : pre) S.push_back(sums_of(p, m));
  if (min_value(pre, S, tmax) < target) return tmax;
  double lo = 0, hi = tmax;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    (min_value(pre, S, mid) >= target ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

double design_loss(const DesignDir& q, const std::vector<double>& m) {
  const Pre p = pre_of(q);
  const Sums s = sums_of(p, m);
  return value(p.prior, s.A, s.b, s.c, nullptr);
}

std::vector<int> design_rows(const std::vector<DesignDir>& dirs, double target, int budget,
                             int max_steps) {
  if (dirs.empty() || dirs[0].D.empty() || budget <= 0) return {};
  const size_t np = dirs[0].D.size();
  std::vector<Pre> pre;
  for (const DesignDir& q : dirs) pre.push_back(pre_of(q));
  std::vector<size_t> all(np);
  for (size_t i = 0; i < np; ++i) all[i] = i;
  double B = budget;
  // Start at the best single probe.
  std::vector<double> m(np, 0.0);
  size_t first = 0;
  double fbest = -INFINITY;
  for (size_t i = 0; i < np; ++i) {
    std::vector<double> e(np, 0.0);
    e[i] = B;
    const double f = min_value(pre, e);
    if (f > fbest) fbest = f, first = i;
  }
  m[first] = B;
  maximise(pre, all, B, m, 80);
  // Reachable: shrink the budget to the target and re-optimise there.
  for (int round = 0; round < 3 && min_value(pre, m) >= target; ++round) {
    const double t = scale_to(pre, m, target, 1.0);
    for (double& x : m) x *= t;
    B *= t;
    maximise(pre, all, B, m, 30);
  }
  // A plan of a few states: the largest shares, re-optimised among themselves.
  std::vector<size_t> order(all);
  std::stable_sort(order.begin(), order.end(), [&](size_t x, size_t y) { return m[x] > m[y]; });
  std::vector<size_t> keep;
  for (size_t i : order)
    if (int(keep.size()) < max_steps && m[i] >= 0.02 * B) keep.push_back(i);
  if (keep.empty()) keep.push_back(order[0]);
  std::vector<double> mk(np, 0.0);
  double kept = 0;
  for (size_t i : keep) kept += m[i];
  for (size_t i : keep) mk[i] = m[i] * B / kept;
  maximise(pre, keep, B, mk, 40);
  // The fewest rows reaching the target, or the whole budget.
  const double t = scale_to(pre, mk, target, budget / B);
  std::vector<double> want(np);
  for (size_t i = 0; i < np; ++i) want[i] = mk[i] * t;
  std::vector<int> rows(np, 0);
  int total = 0;
  for (size_t i : keep) total += rows[i] = int(std::ceil(want[i] - 1e-9));
  // Rounding up may pass the budget by a few rows: take them off the
  // largest overshoots.
  while (total > budget) {
    size_t w = keep[0];
    for (size_t i : keep)
      if (rows[i] - want[i] > rows[w] - want[w]) w = i;
    --rows[w];
    --total;
  }
  return rows;
}

NextObservation next_observation(const Selection& S, const ProbeSet& P) {
  NextObservation out;
  if (S.confused_masks.empty() || S.members.empty() || P.probes.empty()) return out;
  out.group.push_back(S.members[0].name);
  const Known a = known(S.at, S.fit.mask, S.fit.u);
  std::vector<Alt> alts;
  for (unsigned m : S.confused_masks) {
    const LinFit f = lin_fit(S.at, m, false);
    alts.push_back({known(S.at, m, f.u), join(model_of(S.at, m)), std::fabs(f.bic - S.fit.bic)});
    for (const auto& e : model_of(S.at, m))
      if (std::find(out.group.begin(), out.group.end(), e) == out.group.end())
        out.group.push_back(e);
  }
  // The truth may be any model of the group, so the rows must tell every
  // two of them apart, not only the verdict from each alternative: a plan
  // aimed at the verdict alone leaves two alternatives as confused as before
  // when one of them is the truth.
  std::vector<Pair> pairs;
  for (const Alt& alt : alts) pairs.push_back({&a, &alt.k});
  for (size_t i = 0; i < alts.size(); ++i)
    for (size_t j = i + 1; j < alts.size(); ++j) pairs.push_back({&alts[i].k, &alts[j].k});
  const std::vector<DesignDir> dirs = design_dirs(P, pairs);
  const std::vector<Step> plan = plan_rows(dirs);
  out.separates_all = true;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double e = separation(dirs, k, plan);
    if (k < alts.size())
      out.against.push_back({alts[k].label, alts[k].now, e});
    else
      out.between.push_back({join(pairs[k].a->model), join(pairs[k].b->model), e});
    out.separates_all = out.separates_all && e >= kPlanBic;
  }
  for (const Step& s : plan) {
    out.plan.push_back(step_of(P, s));
    out.total_rows += s.rows;
  }
  if (!out.separates_all)
    out.note = "not every two of the group are separated by up to " +
               std::to_string(kMaxFurtherRows) + " further rows of the probed states";
  return out;
}

}  // namespace boomtab::diag
