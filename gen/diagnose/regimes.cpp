#include "diagnose/regimes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>

#include "diagnose/stats.hpp"

namespace boomtab::diag {

namespace {

constexpr double kRadDeg = 180.0 / M_PI;
// A change point leaves at least this many timed rows on each side.
constexpr int kMinSide = 3;

struct Acc {
  std::string dim;
  int n = 0;
  double sq = 0, chi2 = 0, dof = 0;
};

void civil_from_days(long z, long* y, unsigned* m, unsigned* d) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const unsigned doe = unsigned(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  *d = doy - (153 * mp + 2) / 5 + 1;
  *m = mp < 10 ? mp + 3 : mp - 9;
  *y = long(yoe) + era * 400 + (*m <= 2);
}

// Keys of one row: every dimension it belongs to.
std::vector<std::pair<std::string, std::string>> keys_of(const Spacecraft& sc, const ObsState& s) {
  std::vector<std::pair<std::string, std::string>> keys;
  const std::string cls = state_class(sc, s);
  keys.push_back({"fuel", fuel_band(s.fuel)});
  keys.push_back({"state", cls == "intact" ? "intact" : "broken"});
  for (size_t b = 0; b < s.f.size() && b < sc.booms.size(); ++b)
    if (s.f[b] < 1) {
      const BoomParts& bp = sc.booms[b].parts;
      keys.push_back({"boom", "boom " + std::to_string(b + 1) + " broken"});
      keys.push_back({"region", "boom " + std::to_string(b + 1) + " cut in " +
                                    bp.region_name(s.f[b] * bp.length())});
    }
  keys.push_back({"cell", cls + ", " + fuel_band(s.fuel)});
  return keys;
}

// Time quarters of the timed rows: labels per row ("" when untimed).
std::vector<std::string> time_quarters(const RowTerms& t) {
  std::vector<double> ts;
  for (size_t i = 0; i < t.t.size(); ++i)
    if (t.has_time[i]) ts.push_back(t.t[i]);
  std::vector<std::string> out(t.t.size());
  if (ts.size() < 8) return out;
  std::sort(ts.begin(), ts.end());
  double edge[5];
  for (int q = 0; q <= 4; ++q) edge[q] = ts[std::min(ts.size() - 1, q * ts.size() / 4)];
  edge[4] = ts.back();
  for (size_t i = 0; i < t.t.size(); ++i) {
    if (!t.has_time[i]) continue;
    int q = 0;
    while (q < 3 && t.t[i] >= edge[q + 1]) ++q;
    out[i] = "time " + std::to_string(q + 1) + "/4 (" + format_time(edge[q], t.iso) + " to " +
             format_time(edge[q + 1], t.iso) + ")";
  }
  return out;
}

// Weighted mean of a block from prefix sums: chi2 of the best constant.
struct Sums {
  Eigen::Matrix2d S0 = Eigen::Matrix2d::Zero();
  Vector2d S1 = Vector2d::Zero();
  double S2 = 0;
  void add(const Vector2d& r, const Eigen::Matrix2d& W) {
    S0 += W;
    S1 += W * r;
    S2 += r.dot(W * r);
  }
  Sums minus(const Sums& o) const {
    Sums s;
    s.S0 = S0 - o.S0;
    s.S1 = S1 - o.S1;
    s.S2 = S2 - o.S2;
    return s;
  }
  Vector2d mean() const { return S0.completeOrthogonalDecomposition().solve(S1); }
  double chi2() const { return S2 - S1.dot(mean()); }
};

void trend(const std::vector<size_t>& idx, const std::vector<double>& t,
           const std::vector<Vector2d>& r, const std::vector<Eigen::Matrix2d>& W, TimeAxis& ax) {
  double tm = 0;
  for (size_t i : idx) tm += t[i] / idx.size();
  Eigen::Matrix4d N = Eigen::Matrix4d::Zero();
  Eigen::Vector4d b = Eigen::Vector4d::Zero();
  Sums all;
  for (size_t i : idx) {
    Eigen::Matrix<double, 2, 4> A;
    A << Eigen::Matrix2d::Identity(), (t[i] - tm) * Eigen::Matrix2d::Identity();
    N += A.transpose() * W[i] * A;
    b += A.transpose() * W[i] * r[i];
    all.add(r[i], W[i]);
  }
  const auto dec = N.completeOrthogonalDecomposition();
  const Eigen::Vector4d x = dec.solve(b);
  const Eigen::Matrix4d C = dec.pseudoInverse();
  double chi2 = all.S2 - x.dot(b);
  ax.trend_chi2 = std::max(0.0, all.chi2() - chi2);
  ax.trend_p = chi2_sf(ax.trend_chi2, 2);
  ax.slope_deg = x.tail<2>() * kRadDeg;
  ax.slope_sigma_deg =
      Vector2d(std::sqrt(std::max(0.0, C(2, 2))), std::sqrt(std::max(0.0, C(3, 3)))) * kRadDeg;
}

int rank2(const Eigen::Matrix2d& W) {
  const Vector2d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(W).eigenvalues();
  const double top = std::max(ev[0], ev[1]);
  return top <= 0 ? 0 : (ev[0] > 1e-12 * top) + (ev[1] > 1e-12 * top);
}

// A step in the mean residual (2 dof).
void step_change(const std::vector<size_t>& idx, const std::vector<double>& ts,
                 const std::vector<Vector2d>& r, const std::vector<Eigen::Matrix2d>& W,
                 TimeAxis& ax) {
  const int n = int(idx.size());
  std::vector<Sums> pre(n + 1);
  for (int k = 0; k < n; ++k) {
    pre[k + 1] = pre[k];
    pre[k + 1].add(r[idx[k]], W[idx[k]]);
  }
  const double all = pre[n].chi2();
  ax.step = scan_change(
      ts, [&](int k) { return all - pre[k].chi2() - pre[n].minus(pre[k]).chi2(); }, 2);
  if (!ax.step.found) return;
  const int k = ax.step.n_before;
  ax.step.shift_deg = (pre[n].minus(pre[k]).mean() - pre[k].mean()) * kRadDeg;
}

// A step in the residuals' size, whatever their direction (1 dof): each
// side's chi2 scaled by its own factor, a likelihood ratio of scales.
void size_change(const std::vector<size_t>& idx, const std::vector<double>& ts,
                 const std::vector<Vector2d>& r, const std::vector<Eigen::Matrix2d>& W,
                 TimeAxis& ax) {
  const int n = int(idx.size());
  std::vector<double> c(n + 1, 0), dof(n + 1, 0), sq(n + 1, 0);
  for (int k = 0; k < n; ++k) {
    const size_t i = idx[k];
    c[k + 1] = c[k] + r[i].dot(W[i] * r[i]);
    dof[k + 1] = dof[k] + rank2(W[i]);
    sq[k + 1] = sq[k] + r[i].squaredNorm();
  }
  auto ll = [](double C, double D) { return D > 0 && C > 0 ? D * std::log(C / D) : 0.0; };
  const double all = ll(c[n], dof[n]);
  ax.size = scan_change(
      ts, [&](int k) { return all - ll(c[k], dof[k]) - ll(c[n] - c[k], dof[n] - dof[k]); }, 1);
  if (!ax.size.found) return;
  const int k = ax.size.n_before;
  ax.size.rms_before_deg = std::sqrt(sq[k] / k) * kRadDeg;
  ax.size.rms_after_deg = std::sqrt((sq[n] - sq[k]) / (n - k)) * kRadDeg;
}

}  // namespace

std::string fuel_band(double f, double width) {
  const int nb = int(std::lround(1.0 / width));
  const int b = std::max(0, std::min(nb - 1, int(std::floor(f / width))));
  char buf[48];
  if (width >= 0.2 - 1e-12)
    std::snprintf(buf, sizeof buf, "fuel %.1f-%.1f", width * b, width * (b + 1));
  else
    std::snprintf(buf, sizeof buf, "fuel %.2f-%.2f", width * b, width * (b + 1));
  return buf;
}

std::string state_class(const Spacecraft& sc, const ObsState& s) {
  std::string out;
  for (size_t b = 0; b < s.f.size() && b < sc.booms.size(); ++b) {
    if (s.f[b] >= 1) continue;
    const BoomParts& bp = sc.booms[b].parts;
    const bool und =
        std::find(s.undeployed.begin(), s.undeployed.end(), int(b)) != s.undeployed.end();
    out += (out.empty() ? "" : " & ") + std::string("boom ") + std::to_string(b + 1) + " cut in " +
           bp.region_name(s.f[b] * bp.length()) + (und ? " (undeployed)" : "");
  }
  return out.empty() ? "intact" : out;
}

std::string format_time(double t, bool iso) {
  char b[64];
  if (!iso) {
    std::snprintf(b, sizeof b, "%.6g", t);
    return b;
  }
  const double day = std::floor(t / 86400.0);
  long y;
  unsigned m, d;
  civil_from_days(long(day), &y, &m, &d);
  const long s = long(std::floor(t - day * 86400.0));
  std::snprintf(b, sizeof b, "%04ld-%02u-%02uT%02ld:%02ld:%02ldZ", y, m, d, s / 3600, s / 60 % 60,
                s % 60);
  return b;
}

std::vector<RegimeStat> by_regime(const Spacecraft& sc, const std::vector<ObsState>& states,
                                  const RowTerms& terms) {
  std::map<std::string, Acc> reg;
  const std::vector<std::string> quarter = time_quarters(terms);
  double total_excess = 0;
  for (size_t i = 0; i < states.size(); ++i) {
    total_excess += terms.chi2[i] - terms.dof[i];
    auto keys = keys_of(sc, states[i]);
    if (!quarter[i].empty()) keys.push_back({"time", quarter[i]});
    for (const auto& [dim, k] : keys) {
      Acc& a = reg[k];
      if (a.dim.empty())
        a.dim = dim;
      else if (a.dim != dim && dim == "cell")
        continue;  // "intact, fuel .." never equals another key
      a.n++;
      a.sq += terms.sq[i];
      a.chi2 += terms.chi2[i];
      a.dof += terms.dof[i];
    }
  }
  std::vector<RegimeStat> out;
  for (const auto& [k, a] : reg) {
    RegimeStat r;
    r.dimension = a.dim;
    r.regime = k;
    r.n = a.n;
    r.rms_deg = std::sqrt(a.sq / a.n) * kRadDeg;
    r.chi2 = a.chi2;
    r.dof = a.dof;
    r.chi2_per_dof = a.dof > 0 ? a.chi2 / a.dof : 0;
    r.gap_share = total_excess > 0 ? (a.chi2 - a.dof) / total_excess : 0;
    r.p_value = a.dof > 0 ? chi2_sf(a.chi2, a.dof) : 1;
    out.push_back(r);
  }
  std::stable_sort(out.begin(), out.end(), [](const RegimeStat& a, const RegimeStat& b) {
    return a.chi2 - a.dof > b.chi2 - b.dof;
  });
  return out;
}

TimeAxis time_axis(const std::vector<double>& t, const std::vector<bool>& has_time, bool iso,
                   const std::vector<Vector2d>& r, const std::vector<Eigen::Matrix2d>& W) {
  TimeAxis ax;
  ax.iso = iso;
  std::vector<size_t> idx;
  for (size_t i = 0; i < t.size(); ++i)
    if (has_time[i]) idx.push_back(i);
  ax.n = int(idx.size());
  if (idx.size() < 2 * kMinSide) return ax;
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return t[a] < t[b]; });
  ax.has_time = true;
  ax.first = t[idx.front()];
  ax.last = t[idx.back()];
  if (!(ax.last > ax.first)) return ax;
  // Slopes per day for ISO 8601 tags (seconds would give unreadable numbers).
  std::vector<double> ts = t;
  if (iso)
    for (double& x : ts) x /= 86400.0;
  trend(idx, ts, r, W, ax);
  std::vector<double> sorted;
  for (size_t i : idx) sorted.push_back(t[i]);
  step_change(idx, sorted, r, W, ax);
  size_change(idx, sorted, r, W, ax);
  return ax;
}

double TimeAxis::p_value() const {
  double p = trend_p;
  int tests = 1;
  for (const ChangePoint* c : {&step, &size, &model})
    if (c->found) {
      p = std::min(p, c->p_value);
      ++tests;
    }
  return std::min(1.0, p * tests);
}

ChangePoint scan_change(const std::vector<double>& t, const std::function<double(int)>& gain,
                        int dof) {
  ChangePoint cp;
  const int n = int(t.size());
  std::vector<int> split;  // k: rows [0, k) before, [k, n) after
  std::vector<double> g;
  for (int k = kMinSide; k <= n - kMinSide; ++k) {
    if (t[k] == t[k - 1]) continue;  // an epoch lies between distinct times
    split.push_back(k);
    g.push_back(gain(k));
  }
  if (split.empty()) return cp;
  const size_t best = size_t(std::max_element(g.begin(), g.end()) - g.begin());
  const int k = split[best];
  cp.found = true;
  cp.dof = dof;
  cp.chi2 = std::max(0.0, g[best]);
  cp.p_value = std::min(1.0, double(split.size()) * chi2_sf(cp.chi2, dof));
  cp.epoch = 0.5 * (t[k - 1] + t[k]);
  cp.n_before = k;
  cp.n_after = n - k;
  // Every epoch whose likelihood is within chi2 4 of the best: the interval
  // runs from the last row before the earliest such epoch to the first
  // row after the latest.
  int lo = k, hi = k;
  for (size_t j = 0; j < split.size(); ++j)
    if (g[j] >= g[best] - 4) {
      lo = std::min(lo, split[j]);
      hi = std::max(hi, split[j]);
    }
  cp.epoch_lo = t[lo - 1];
  cp.epoch_hi = t[hi];
  return cp;
}

}  // namespace boomtab::diag
