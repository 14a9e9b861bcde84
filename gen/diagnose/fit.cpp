#include "diagnose/fit.hpp"

#include <ceres/ceres.h>
#include <glog/logging.h>

#include <cmath>
#include <mutex>

namespace boomtab::diag {

namespace {

// Ceres's numeric step is relative to |x| (floored at sqrt(eps)), so a
// parameter carried as 0 would be differenced with a 1.5e-8 step, below the
// solver's precision. Free parameters are carried as kOffset + u, which makes
// the step 1e-3 effect scales whatever u is.
constexpr double kOffset = 100.0;
constexpr double kRelStep = 1e-5;

// A failed trial step (unphysical parameters) is routine in these fits, but
// Ceres reports it through glog at ERROR level even with logging SILENT.
void quiet_ceres() {
  static std::once_flag once;
  std::call_once(once, [] { FLAGS_minloglevel = google::GLOG_FATAL; });
}

// Every row's residual, in sigma units; the rows are solved in parallel.
struct Residuals {
  const FitData* d;
  const std::vector<std::string>* effects;
  int dim;
  bool operator()(double const* const* p, double* r) const {
    std::vector<double> u(dim);
    for (int i = 0; i < dim; ++i) u[i] = p[0][i] - kOffset;
    std::vector<Vector2d> res;
    // unphysical parameters or no convergence: Ceres shrinks the step
    if (!model_physical(*d->sc, *effects, u) || !model_residuals(*d, *effects, u, res))
      return false;
    for (size_t i = 0; i < d->n(); ++i) {
      r[2 * i] = res[i].x() / d->sigma_rad[i];
      r[2 * i + 1] = res[i].y() / d->sigma_rad[i];
    }
    return true;
  }
};

}  // namespace

FitResult fit_model(const FitData& d, const std::vector<std::string>& effects,
                    const std::vector<double>& u0) {
  FitResult fr;
  const int dim = model_dim(*d.sc, effects);
  fr.u.assign(dim, 0.0);
  for (int i = 0; i < dim && i < int(u0.size()); ++i) fr.u[i] = u0[i];
  if (dim == 0) {
    std::vector<Vector2d> res;
    fr.ok = model_residuals(d, effects, fr.u, res);
    fr.chi2 = fr.ok ? chi2_of(d, res) : 0;
    return fr;
  }
  quiet_ceres();
  std::vector<double> x(dim);
  for (int i = 0; i < dim; ++i) x[i] = kOffset + fr.u[i];
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = kRelStep;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<Residuals, ceres::CENTRAL>(
      new Residuals{&d, &effects, dim}, ceres::TAKE_OWNERSHIP, nd);
  cost->AddParameterBlock(dim);
  cost->SetNumResiduals(2 * int(d.n()));
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, x.data());
  size_t at = 0;
  for (const auto& name : effects) {
    const int k = effect_free_dim(name, *d.sc);
    const std::vector<double> s = effect_param_scales(name, *d.sc);
    if (effect_bounded(name))
      for (int i = 0; i < k; ++i)
        problem.SetParameterLowerBound(x.data(), int(at) + i, kOffset - 0.9 / s[i]);
    at += k;
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.max_num_iterations = 60;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.num_threads = 1;  // the residual functor is parallel over rows
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  fr.iterations = int(sum.iterations.size());
  fr.ok = sum.IsSolutionUsable();
  for (int i = 0; i < dim; ++i) fr.u[i] = x[i] - kOffset;
  fr.chi2 = 2 * sum.final_cost;
  return fr;
}

}  // namespace boomtab::diag
