#include "tables/hermite_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

namespace boomtab {

namespace {

template <typename T>
T hermite_t(double h, double t, const T& y0, const T& y1, const T& d0, const T& d1) {
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * y0 + (t3 - 2 * t2 + t) * h * d0 + (-2 * t3 + 3 * t2) * y1 +
         (t3 - t2) * h * d1;
}

size_t interval(const std::vector<double>& k, double x) {
  const auto it = std::upper_bound(k.begin(), k.end(), x);
  size_t i = it == k.begin() ? 0 : size_t(it - k.begin()) - 1;
  return std::min(i, k.size() - 2);
}

// Monotone parameterisation -> (y, dy), anchored at the last knot (so that
// PHI can be pinned to 0 at X = L): a = y[n-1]; p = [u_0..u_{n-2},
// v_0..v_{n-1}]; increments u^2 >= 0; slopes a fraction 0.5 + 0.5 tanh(v/2)
// of 3 x the smaller neighbouring secant (tanh: no inf * 0 for large v).
template <typename T>
void monotone_curve(const std::vector<double>& k, int sign, const T& a, const T* p,
                    std::vector<T>& y, std::vector<T>& d) {
  using std::tanh;
  const size_t n = k.size();
  y.resize(n);
  d.resize(n);
  std::vector<T> sec(n - 1);
  y[n - 1] = a;
  for (size_t i = n - 1; i-- > 0;) {
    const T delta = p[i] * p[i];
    y[i] = y[i + 1] - double(sign) * delta;
    sec[i] = delta / (k[i + 1] - k[i]);
  }
  for (size_t i = 0; i < n; ++i) {
    const T lim =
        i == 0 ? sec[0] : (i + 1 == n ? sec[n - 2] : (sec[i - 1] < sec[i] ? sec[i - 1] : sec[i]));
    const T frac = 0.5 + 0.5 * tanh(0.5 * p[n - 1 + i]);
    d[i] = double(sign) * 3.0 * lim * frac;
  }
}

struct MonotoneCost {
  const std::vector<double>* k;
  const FitSamples* s;
  int sign;
  double scale;
  template <typename T>
  bool operator()(T const* const* params, T* r) const {
    std::vector<T> y, d;
    monotone_curve(*k, sign, params[0][0], params[1], y, d);
    for (size_t j = 0; j < s->x.size(); ++j) {
      const size_t i = interval(*k, s->x[j]);
      const double h = (*k)[i + 1] - (*k)[i];
      r[j] =
          (hermite_t(h, (s->x[j] - (*k)[i]) / h, y[i], y[i + 1], d[i], d[i + 1]) - s->y[j]) / scale;
    }
    return true;
  }
};

// Free curve: one residual per sample, linear in (y, d) of its interval.
struct SampleCost {
  double h, t, y, scale;
  template <typename T>
  bool operator()(const T* y0, const T* y1, const T* d0, const T* d1, T* r) const {
    r[0] = (hermite_t(h, t, y0[0], y1[0], d0[0], d1[0]) - y) / scale;
    return true;
  }
};

ceres::Solver::Options options() {
  ceres::Solver::Options o;
  o.max_num_iterations = 200;
  o.num_threads = 1;  // deterministic tables
  o.function_tolerance = 1e-16;
  o.gradient_tolerance = 1e-20;
  o.parameter_tolerance = 1e-14;
  o.linear_solver_type = ceres::DENSE_QR;
  o.logging_type = ceres::SILENT;
  return o;
}

}  // namespace

double hermite_eval(const std::vector<double>& knots, const HermiteCurve& c, double x,
                    double* dydx) {
  x = std::clamp(x, knots.front(), knots.back());
  const size_t i = interval(knots, x);
  const double h = knots[i + 1] - knots[i], t = (x - knots[i]) / h;
  if (dydx) {
    const double t2 = t * t;
    *dydx = (6 * t2 - 6 * t) / h * c.y[i] + (3 * t2 - 4 * t + 1) * c.dy[i] +
            (-6 * t2 + 6 * t) / h * c.y[i + 1] + (3 * t2 - 2 * t) * c.dy[i + 1];
  }
  return hermite_t(h, t, c.y[i], c.y[i + 1], c.dy[i], c.dy[i + 1]);
}

HermiteCurve hermite_start(const std::vector<double>& knots, const FitSamples& s) {
  HermiteCurve c;
  const size_t n = knots.size();
  c.y.resize(n);
  c.dy.resize(n);
  for (size_t i = 0; i < n; ++i) {
    size_t j = size_t(std::lower_bound(s.x.begin(), s.x.end(), knots[i]) - s.x.begin());
    j = std::min(j, s.x.size() - 1);
    c.y[i] = s.y[j];
    // One-sided difference into the interval that starts (or ends) here.
    const size_t a = (i + 1 < n) ? j : (j > 0 ? j - 1 : j);
    const size_t b = std::min(a + 1, s.x.size() - 1);
    c.dy[i] = b > a ? (s.y[b] - s.y[a]) / (s.x[b] - s.x[a]) : 0.0;
  }
  return c;
}

HermiteCurve fit_hermite(const std::vector<double>& knots, const FitSamples& s, int monotone,
                         double scale, const HermiteCurve& init, bool pin_last) {
  const size_t n = knots.size();
  HermiteCurve out;
  out.monotone = monotone;
  ceres::Problem problem;
  if (monotone != 0) {
    double anchor = init.y[n - 1];
    std::vector<double> p(2 * n - 1);
    std::vector<double> sec(n - 1);
    for (size_t i = 0; i + 1 < n; ++i) {
      const double delta = std::max(monotone * (init.y[i + 1] - init.y[i]), 0.0);
      p[i] = std::sqrt(delta);
      sec[i] = delta / (knots[i + 1] - knots[i]);
    }
    for (size_t i = 0; i < n; ++i) {
      const double lim = i == 0 ? sec[0] : (i + 1 == n ? sec[n - 2] : std::min(sec[i - 1], sec[i]));
      const double frac = lim > 0 ? std::clamp(monotone * init.dy[i] / (3 * lim), 0.02, 0.98) : 0.5;
      p[n - 1 + i] = 2 * std::atanh(2 * frac - 1);
    }
    auto* cost = new ceres::DynamicAutoDiffCostFunction<MonotoneCost, 8>(
        new MonotoneCost{&knots, &s, monotone, scale});
    cost->AddParameterBlock(1);
    cost->AddParameterBlock(int(2 * n - 1));
    cost->SetNumResiduals(int(s.x.size()));
    problem.AddResidualBlock(cost, nullptr, {&anchor, p.data()});
    if (pin_last) problem.SetParameterBlockConstant(&anchor);
    ceres::Solver::Summary sum;
    ceres::Solve(options(), &problem, &sum);
    std::vector<double> y, d;
    monotone_curve(knots, monotone, anchor, p.data(), y, d);
    out.y = y;
    out.dy = d;
    return out;
  }
  out.y = init.y;
  out.dy = init.dy;
  for (size_t j = 0; j < s.x.size(); ++j) {
    const size_t i = interval(knots, s.x[j]);
    const double h = knots[i + 1] - knots[i];
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SampleCost, 1, 1, 1, 1, 1>(
                                 new SampleCost{h, (s.x[j] - knots[i]) / h, s.y[j], scale}),
                             nullptr, &out.y[i], &out.y[i + 1], &out.dy[i], &out.dy[i + 1]);
  }
  ceres::Solver::Summary sum;
  ceres::Solve(options(), &problem, &sum);
  return out;
}

}  // namespace boomtab
