#include "tables/budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace boomtab {
namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
const char* const kClassName[BC_COUNT] = {"tilt", "cm", "inertia", "pair tilt"};
const char* const kClassUnit[BC_COUNT] = {"deg", "m", "rel", "deg"};

}  // namespace

const char* budget_class_name(int c) {
  return kClassName[c];
}
const char* budget_class_unit(int c) {
  return kClassUnit[c];
}

double budget_goal(const BudgetGoals& g, int c) {
  switch (c) {
    case BC_TILT:
      return g.tilt_deg;
    case BC_CM:
      return g.cm_m;
    case BC_INERTIA:
      return g.inertia_rel;
    default:
      return g.pair_tilt_deg;
  }
}

void BudgetPeak::take(double e, int b, int m, double x) {
  if (!(e <= error)) {  // NaN is the worst there is
    error = e;
    boom = b;
    mode = m;
    x_m = x;
  }
}

std::string BudgetPeak::where() const {
  char buf[160];
  if (boom_j >= 0)
    std::snprintf(buf, sizeof buf, "booms %d and %d, X = (%.6f, %.6f) m", boom + 1, boom_j + 1, x_m,
                  xj_m);
  else
    std::snprintf(buf, sizeof buf, "boom %d, %s, X = %.6f m", boom + 1,
                  mode == TM_UNDEPLOYED ? "undeployed" : "severed", x_m);
  return buf;
}

std::vector<std::string> BudgetPeaks::misses(const BudgetGoals& g) const {
  std::vector<std::string> out;
  for (int c = 0; c < BC_COUNT; ++c) {
    const BudgetPeak& p = peak[c];
    if (p.error <= budget_goal(g, c)) continue;
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s %.3g %s > goal %.3g at %s", kClassName[c], p.error,
                  kClassUnit[c], budget_goal(g, c), p.where().c_str());
    out.push_back(buf);
  }
  return out;
}

ErrorBudget BudgetPeaks::budget(uint32_t samples) const {
  ErrorBudget b;
  b.tilt_deg = peak[BC_TILT].error;
  b.cm_m = peak[BC_CM].error;
  b.inertia_rel = peak[BC_INERTIA].error;
  b.pair_tilt_deg = peak[BC_PAIR_TILT].error;
  b.samples = samples;
  return b;
}

std::string budget_text(const BudgetPeaks& p, const BudgetGoals& g, bool pairs) {
  std::string out;
  for (int c = 0; c < BC_COUNT; ++c) {
    if (c == BC_PAIR_TILT && !pairs) continue;
    const BudgetPeak& k = p.peak[c];
    const double goal = budget_goal(g, c);
    char buf[256];
    std::snprintf(buf, sizeof buf, "  %-9s %9.2e %-3s  goal %-7.0e %-6s worst at %s\n",
                  kClassName[c], k.error, kClassUnit[c], goal, k.error <= goal ? "ok" : "MISSED",
                  k.where().c_str());
    out += buf;
  }
  return out;
}

std::vector<double> interval_check_points(double a, double b, int per_interval) {
  std::vector<double> x;
  for (int j = 0; j < per_interval; ++j) x.push_back(a + (b - a) * (j + 0.5) / per_interval);
  for (double d : {1e-6, 1e-3})
    if (2 * d < b - a) {
      x.push_back(a + d);
      x.push_back(b - d);
    }
  std::sort(x.begin(), x.end());
  return x;
}

std::vector<double> check_points(const std::vector<double>& knots, int per_interval) {
  std::vector<double> x{knots.front()};
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    const std::vector<double> in = interval_check_points(knots[i], knots[i + 1], per_interval);
    x.insert(x.end(), in.begin(), in.end());
    x.push_back(knots[i + 1]);
  }
  return x;
}

std::array<double, BC_COUNT> point_errors(const std::function<double(int)>& table,
                                          const std::array<double, TQ_COUNT>& model,
                                          double jscale) {
  std::array<double, BC_COUNT> e{};
  for (int q : {TQ_TAU1, TQ_TAU2})
    e[BC_TILT] =
        std::max(e[BC_TILT], std::fabs(std::atan(table(q)) - std::atan(model[q])) * kDegPerRad);
  e[BC_TILT] = std::max(e[BC_TILT], std::fabs(table(TQ_PHI) - model[TQ_PHI]) * kDegPerRad);
  double d2 = 0;
  for (int q = TQ_CMX; q <= TQ_CMZ; ++q) d2 += std::pow(table(q) - model[q], 2);
  e[BC_CM] = std::sqrt(d2);
  for (int q = TQ_JXX; q <= TQ_JYZ; ++q)
    e[BC_INERTIA] = std::max(e[BC_INERTIA], std::fabs(table(q) - model[q]) / jscale);
  for (double& v : e)
    if (!std::isfinite(v)) v = INFINITY;
  return e;
}

double goal_fraction(const std::array<double, BC_COUNT>& e, const BudgetGoals& g) {
  double f = 0;
  for (int c = 0; c < BC_PAIR_TILT; ++c) f = std::max(f, e[c] / budget_goal(g, c));
  return f;
}

}  // namespace boomtab
