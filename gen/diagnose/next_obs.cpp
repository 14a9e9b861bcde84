#include "diagnose/next_obs.hpp"

#include <algorithm>
#include <cmath>

#include "diagnose/regimes.hpp"

namespace boomtab::diag {

namespace {

// What the rows so far know about one model: its parameters, the
// covariance of its free parameters and the directions they leave free.
struct Known {
  std::vector<std::string> model;
  std::vector<double> u;
  Eigen::MatrixXd C, N;
};

Known known(const Linearization& L, unsigned mask, const std::vector<double>& u) {
  Known k;
  k.model = model_of(L, mask);
  k.u = u;
  const std::vector<int> I = lin_columns(L, mask);
  Eigen::MatrixXd G(I.size(), I.size());
  for (size_t i = 0; i < I.size(); ++i)
    for (size_t j = 0; j < I.size(); ++j) G(i, j) = L.Q(I[i], I[j]);
  pinv_sym(G, k.C, k.N);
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

// One probe's share of a plan: the difference at one of its band's nodes
// and the rows that fall near that node.
struct Term {
  Diff d;
  double rows;
};

// Expected chi2 the refitting model k loses with the plan's rows, if the
// other one is the truth: D^T (diag(I / m) + J C J^T)^-1 D over the plan's
// terms (each step's rows spread over its band's nodes by their weights).
double lost(const std::vector<Term>& ts, const Known& k, bool a) {
  const int p = int(ts.size()), nk = int(k.C.rows());
  Eigen::VectorXd D(2 * p);
  Eigen::MatrixXd J(2 * p, nk), K = Eigen::MatrixXd::Zero(2 * p, 2 * p);
  for (int s = 0; s < p; ++s) {
    D.segment<2>(2 * s) = ts[s].d.d;
    if (nk) J.middleRows(2 * s, 2) = a ? ts[s].d.Ja : ts[s].d.Jb;
    K.block<2, 2>(2 * s, 2 * s) = Eigen::Matrix2d::Identity() / ts[s].rows;
  }
  if (nk) {
    K += J * k.C * J.transpose();
    if (k.N.cols() > 0) K += 1e8 * (J * k.N) * (J * k.N).transpose();
  }
  return D.dot(K.completeOrthogonalDecomposition().solve(D));
}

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

// Expected |dBIC| between two models with the plan added: the smaller of
// the two directions (either one being the truth).
double separation(const ProbeSet& P, const Pair& q, const std::vector<Step>& plan) {
  if (plan.empty()) return 0;
  std::vector<Term> ts;
  for (const Step& s : plan) {
    const Probe& pr = P.probes[s.probe];
    for (size_t j = 0; j < pr.nodes.size(); ++j)
      ts.push_back({diff_at(P.L, pr.nodes[j], *q.a, *q.b), s.rows * pr.weights[j]});
  }
  return std::min(lost(ts, *q.a, true), lost(ts, *q.b, false));
}

// The fewest rows at `probe`, on top of the plan, that bring the pair to
// kPlanBic (budget + 1 if none).
int rows_at(const ProbeSet& P, const Pair& q, std::vector<Step> plan, size_t probe, int budget) {
  plan.push_back({probe, budget});
  if (separation(P, q, plan) < kPlanBic) return budget + 1;
  int lo = 0, hi = budget;
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    plan.back().rows = mid;
    (separation(P, q, plan) >= kPlanBic ? hi : lo) = mid;
  }
  return hi;
}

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

// Greedy: the pair least separated so far gets the probe needing the
// fewest further rows, until all are separated or the budget is spent.
std::vector<Step> plan_rows(const ProbeSet& P, const std::vector<Pair>& pairs) {
  std::vector<Step> plan;
  int used = 0;
  for (int it = 0; it < 8; ++it) {
    size_t worst = 0;
    double ws = INFINITY;
    for (size_t k = 0; k < pairs.size(); ++k) {
      const double s = separation(P, pairs[k], plan);
      if (s < ws) ws = s, worst = k;
    }
    if (ws >= kPlanBic) break;
    const int budget = kMaxFurtherRows - used;
    size_t best = 0;
    int need = budget + 1;
    for (size_t i = 0; i < P.probes.size(); ++i) {
      const int m = rows_at(P, pairs[worst], plan, i, std::min(budget, need));
      if (m < need) need = m, best = i;
    }
    if (need > budget) {
      // Out of reach: the most the remaining rows can do for it.
      double top = separation(P, pairs[worst], plan) + 1;
      bool any = false;
      for (size_t i = 0; i < P.probes.size() && budget > 0; ++i) {
        std::vector<Step> with = plan;
        with.push_back({i, budget});
        const double sep = separation(P, pairs[worst], with);
        if (sep > top) top = sep, best = i, any = true;
      }
      if (any) plan.push_back({best, budget});
      break;
    }
    plan.push_back({best, need});
    used += need;
  }
  return plan;
}

}  // namespace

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
  const std::vector<Step> plan = plan_rows(P, pairs);
  out.separates_all = true;
  for (size_t k = 0; k < pairs.size(); ++k) {
    const double e = separation(P, pairs[k], plan);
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
