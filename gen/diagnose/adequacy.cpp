#include "diagnose/adequacy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "diagnose/regimes.hpp"
#include "diagnose/stats.hpp"
#include "diagnose/structure.hpp"

namespace boomtab::diag {

namespace {

std::string pct(double p) {
  char b[48];
  std::snprintf(b, sizeof b, "p = %.2g", p);
  return b;
}

void test_time(Adequacy& a, double level, std::vector<std::string>& why) {
  const TimeAxis& t = a.remaining_time;
  if (!t.has_time || !(t.p_value() < level)) return;
  const ChangePoint* best = nullptr;
  for (const ChangePoint* c : {&t.step, &t.size, &t.model})
    if (c->found && (!best || c->p_value < best->p_value)) best = c;
  if (!best || t.trend_p < best->p_value) {
    why.push_back("the held-out residuals trend with time (" + pct(t.trend_p) + ")");
    return;
  }
  const char* what = best == &t.model  ? "the fitted parameters differ before and after"
                     : best == &t.size ? "the residuals grow or shrink at"
                                       : "the residuals step at";
  why.push_back(std::string(what) + " " + format_time(best->epoch, t.iso) + " (between " +
                format_time(best->epoch_lo, t.iso) + " and " + format_time(best->epoch_hi, t.iso) +
                ", " + pct(best->p_value) + ")");
}

// Chow test on the linear model at the final fit: the final model's free
// parameters and a constant tilt (mpa_bias's columns) fitted separately on
// the rows below and above each split of `key` (rows with use[i]), against
// one fit for all of them. Parameters that differ along time, fuel or the
// break location are an effect the model does not hold.
ChangePoint model_change(const AdequacyInput& in, const std::vector<double>& key,
                         const std::vector<bool>& use) {
  const Linearization& L = *in.L;
  std::vector<int> cols = lin_columns(L, in.fit->mask);
  for (size_t v = 0; v < L.vocab.size(); ++v)
    if (L.vocab[v] == "mpa_bias" && !(in.fit->mask >> v & 1u))
      for (int i = 0; i < L.ncol[v]; ++i) cols.push_back(L.col0[v] + i);
  std::vector<size_t> idx;
  for (size_t i = 0; i < key.size(); ++i)
    if (use[i]) idx.push_back(i);
  if (cols.empty() || idx.size() < 6) return {};
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return key[a] < key[b]; });
  const Eigen::VectorXd z = lin_coeffs(L, in.fit->mask, in.fit->u);
  const int c = int(cols.size()), n = int(idx.size());
  std::vector<Eigen::MatrixXd> G(n + 1, Eigen::MatrixXd::Zero(c, c));
  std::vector<Eigen::VectorXd> g(n + 1, Eigen::VectorXd::Zero(c));
  std::vector<double> rr(n + 1, 0), ks;
  for (int k = 0; k < n; ++k) {
    const auto rows = L.X.middleRows(2 * idx[k], 2);
    Eigen::MatrixXd J(2, c);
    for (int j = 0; j < c; ++j) J.col(j) = rows.col(cols[j]);
    const Eigen::Vector2d r = rows * z;
    G[k + 1] = G[k] + J.transpose() * J;
    g[k + 1] = g[k] + J.transpose() * r;
    rr[k + 1] = rr[k] + r.squaredNorm();
    ks.push_back(key[idx[k]]);
  }
  auto chi2 = [&](const Eigen::MatrixXd& Gb, const Eigen::VectorXd& gb, double rb) {
    Eigen::MatrixXd inv, null;
    pinv_sym(Gb, inv, null);
    return rb - gb.dot(inv * gb);
  };
  const double all = chi2(G[n], g[n], rr[n]);
  return scan_change(
      ks,
      [&](int k) {
        return all - chi2(G[k], g[k], rr[k]) - chi2(G[n] - G[k], g[n] - g[k], rr[n] - rr[k]);
      },
      c);
}

// Where a row's booms are cut: the smallest boom fraction remaining (the
// deepest cut); intact rows are not on this axis.
void cut_axis(const FitData& d, std::vector<double>& key, std::vector<bool>& use) {
  key.assign(d.n(), 0);
  use.assign(d.n(), false);
  for (size_t i = 0; i < d.n(); ++i)
    for (size_t b = 0; b < d.states[i].f.size(); ++b)
      if (d.states[i].f[b] < 1) {
        const double x = d.states[i].f[b];
        key[i] = use[i] ? std::min(key[i], x) : x;
        use[i] = true;
      }
}

void test_stability(Adequacy& a, double level, std::vector<std::string>& why) {
  int tests = 0;
  double p = 1;
  for (const ChangePoint* c : {&a.fuel_change, &a.cut_change})
    if (c->found) {
      ++tests;
      p = std::min(p, c->p_value);
    }
  if (!tests || !(p * tests < level)) return;
  const bool fuel = a.fuel_change.found && a.fuel_change.p_value == p;
  const ChangePoint& c = fuel ? a.fuel_change : a.cut_change;
  char b[256];
  std::snprintf(b, sizeof b, "the fitted parameters differ %s %.3g (%s)",
                fuel ? "below and above fuel" : "for cuts inboard and outboard of boom fraction",
                c.epoch, pct(c.p_value * tests).c_str());
  why.push_back(b);
}

void test_structure(Adequacy& a, double level, std::vector<std::string>& why) {
  const StructureScan& s = a.structure;
  if (s.worst < 0 || !(s.p_value < level)) return;
  const StructureTest& t = s.tests[size_t(s.worst)];
  char b[320];
  std::snprintf(b, sizeof b,
                "the residuals follow %s (chi2 %.1f for %d dof; %s over %zu structure tests, "
                "from %d simulated noise draws)",
                t.axis.c_str(), t.chi2, t.dof, pct(s.p_value).c_str(), s.tests.size(),
                s.simulations);
  why.push_back(b);
}

}  // namespace

double hidden_gap_95(double x, double dof) {
  // Largest lambda with P(chi2(dof, lambda) <= x) >= 5 %: mean dof + lambda,
  // variance 2 (dof + 2 lambda); z = (x - dof - lambda) / sd = -1.645.
  auto z = [&](double lam) { return (x - dof - lam) / std::sqrt(2 * (dof + 2 * lam)); };
  if (!(dof > 0) || z(0) < -1.645) return 0;
  double lo = 0, hi = std::max(10.0, 4 * (x + dof));
  for (int it = 0; it < 100; ++it) {
    const double mid = 0.5 * (lo + hi);
    (z(mid) > -1.645 ? lo : hi) = mid;
  }
  return lo;
}

Adequacy assess(const AdequacyInput& in, std::vector<double>& row_chi2, std::vector<int>& row_dof) {
  const FitData& d = *in.d;
  const size_t n = d.n();
  const std::vector<RowPrediction> pred = row_predictions(*in.L, *in.fit);
  Adequacy a;
  a.alpha = in.alpha;
  RowTerms terms;
  terms.t = in.t;
  terms.has_time = in.has_time;
  terms.iso = in.iso;
  std::vector<Eigen::Matrix2d> W(n);
  row_chi2.assign(n, 0);
  row_dof.assign(n, 2);
  for (size_t i = 0; i < n; ++i) {
    W[i] = pred[i].W / (d.sigma_rad[i] * d.sigma_rad[i]);
    row_chi2[i] = in.heldout[i].dot(W[i] * in.heldout[i]);
    row_dof[i] = pred[i].dof;
    terms.chi2.push_back(row_chi2[i]);
    terms.dof.push_back(row_dof[i]);
    terms.sq.push_back(in.heldout[i].squaredNorm());
    a.heldout_chi2 += row_chi2[i];
    a.dof += row_dof[i];
    if (row_dof[i] < 2) a.untested_rows.push_back(in.ids[i]);
  }
  a.p_value = a.dof > 0 ? chi2_sf(a.heldout_chi2, a.dof) : 1;
  a.insample_chi2 = chi2_of(d, in.L->rstar);
  a.insample_dof = std::max(1.0, 2.0 * n - in.fit->k);
  a.insample_p = chi2_sf(a.insample_chi2, a.insample_dof);
  a.remaining_by_regime = by_regime(*d.sc, d.states, terms);
  int groups = 0;
  double pmin = 1;
  for (const auto& r : a.remaining_by_regime)
    if (r.dof > 0) {
      ++groups;
      pmin = std::min(pmin, r.p_value);
    }
  a.regime_p = std::min(1.0, pmin * std::max(1, groups));
  a.remaining_time = time_axis(in.t, in.has_time, in.iso, in.heldout, W);
  if (a.remaining_time.has_time) a.remaining_time.model = model_change(in, in.t, in.has_time);
  std::vector<double> fuel(n), cut;
  std::vector<bool> all_rows(n, true), cut_rows;
  for (size_t i = 0; i < n; ++i) fuel[i] = d.states[i].fuel;
  a.fuel_change = model_change(in, fuel, all_rows);
  cut_axis(d, cut, cut_rows);
  a.cut_change = model_change(in, cut, cut_rows);
  StructureInput si{&d, in.L, in.fit, in.t, in.spin, in.has_time, in.has_spin};
  a.structure = structure_scan(si);
  // The families' shares of alpha (Bonferroni; they sum to 1): all rows
  // 1/3, the regimes 1/6, time 1/8, stability 1/8, structure 1/4.
  const double level = in.alpha / 3;
  std::vector<std::string> why;
  if (a.p_value < level)
    why.push_back("the held-out residuals exceed the noise (chi2 " +
                  std::to_string(int(std::lround(a.heldout_chi2))) + " for " +
                  std::to_string(int(std::lround(a.dof))) + " dof, " + pct(a.p_value) + ")");
  if (a.regime_p < in.alpha / 6 && !a.remaining_by_regime.empty()) {
    const RegimeStat* worst = &a.remaining_by_regime[0];
    for (const auto& r : a.remaining_by_regime)
      if (r.dof > 0 && r.p_value < worst->p_value) worst = &r;
    why.push_back("a gap remains in " + worst->regime + " (" + pct(a.regime_p) +
                  " over all regimes)");
  }
  test_time(a, in.alpha / 8, why);
  test_stability(a, in.alpha / 8, why);
  test_structure(a, in.alpha / 4, why);
  a.explained = why.empty();
  for (size_t k = 0; k < why.size(); ++k) a.reason += (k ? "; " : "") + why[k];
  const double excess = in.nominal_chi2 - 2.0 * n;
  a.gap_removed = excess > 0 ? std::min(1.0, 1 - (a.heldout_chi2 - a.dof) / excess) : 0;
  a.hidden_chi2_95 = hidden_gap_95(a.heldout_chi2, a.dof);
  return a;
}

}  // namespace boomtab::diag
