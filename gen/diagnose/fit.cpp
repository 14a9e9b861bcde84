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

SolveOptions fit_solve_options() {
  SolveOptions o;
  o.tol_rad = 1e-13;  // smooth derivatives: far below any step's effect
  return o;
}

struct Residuals {
  const FitData* d;
  const std::vector<std::string>* effects;
  const std::vector<int>* rows;
  int dim;
  bool operator()(double const* const* p, double* r) const {
    std::vector<double> u(dim);
    for (int i = 0; i < dim; ++i) u[i] = p[0][i] - kOffset;
    try {
      const Applied a = apply_effects(*d->sc, model_effects(*d->sc, *effects, u));
      const SolveOptions o = fit_solve_options();
      for (size_t k = 0; k < rows->size(); ++k) {
        const int i = (*rows)[k];
        const Vector2d e =
            tangent_residual(predict_mpa(a, d->states[i], o), d->obs[i]) / d->sigma_rad[i];
        r[2 * k] = e.x();
        r[2 * k + 1] = e.y();
      }
    } catch (const std::runtime_error&) {
      return false;  // unphysical parameters or no convergence: Ceres shrinks the step
    }
    return true;
  }
};

}  // namespace

int model_dim(const Spacecraft& sc, const std::vector<std::string>& effects) {
  int n = 0;
  for (const auto& e : effects) n += effect_free_dim(e, sc);
  return n;
}

std::vector<Effect> model_effects(const Spacecraft& sc, const std::vector<std::string>& effects,
                                  const std::vector<double>& u) {
  std::vector<Effect> out;
  size_t at = 0;
  for (const auto& name : effects) {
    const int k = effect_free_dim(name, sc);
    const std::vector<double> sc_ = effect_param_scales(name, sc);
    std::vector<double> free(k);
    for (int i = 0; i < k; ++i) free[i] = (at + i < u.size() ? u[at + i] : 0.0) * sc_[i];
    out.push_back({name, full_from_free(name, sc, free.data())});
    at += k;
  }
  return out;
}

bool model_residuals(const FitData& d, const std::vector<std::string>& effects,
                     const std::vector<double>& u, std::vector<Vector2d>& out) {
  out.assign(d.states.size(), Vector2d::Zero());
  try {
    const Applied a = apply_effects(*d.sc, model_effects(*d.sc, effects, u));
    const SolveOptions o = fit_solve_options();
    for (size_t i = 0; i < d.states.size(); ++i)
      out[i] = tangent_residual(predict_mpa(a, d.states[i], o), d.obs[i]);
  } catch (const std::runtime_error&) {
    return false;
  }
  return true;
}

FitResult fit_model(const FitData& d, const std::vector<std::string>& effects,
                    const std::vector<int>& rows, const std::vector<double>& u0, bool covariance,
                    bool loose) {
  FitResult fr;
  const int dim = model_dim(*d.sc, effects);
  fr.u.assign(dim, 0.0);
  for (int i = 0; i < dim && i < (int)u0.size(); ++i) fr.u[i] = u0[i];
  std::vector<Vector2d> res;
  if (dim == 0) {
    fr.ok = model_residuals(d, effects, fr.u, res);
    for (int i : rows) fr.chi2 += res[i].squaredNorm() / (d.sigma_rad[i] * d.sigma_rad[i]);
    fr.effects = model_effects(*d.sc, effects, fr.u);
    for (const auto& e : fr.effects) fr.sigma.emplace_back(e.params.size(), 0.0);
    return fr;
  }
  quiet_ceres();
  std::vector<double> x(dim);
  for (int i = 0; i < dim; ++i) x[i] = kOffset + fr.u[i];

  ceres::NumericDiffOptions nd;
  nd.relative_step_size = kRelStep;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<Residuals, ceres::CENTRAL>(
      new Residuals{&d, &effects, &rows, dim}, ceres::TAKE_OWNERSHIP, nd);
  cost->AddParameterBlock(dim);
  cost->SetNumResiduals(2 * (int)rows.size());
  ceres::Problem problem;
  problem.AddResidualBlock(cost, nullptr, x.data());
  // Mass scales and tank fractions stay physical (> -1) with a margin.
  {
    size_t at = 0;
    for (const auto& name : effects) {
      const int k = effect_free_dim(name, *d.sc);
      const std::vector<double> s = effect_param_scales(name, *d.sc);
      if (name == "boom_density_scale" || name == "tip_mass_scale" || name == "fuel_asymmetry")
        for (int i = 0; i < k; ++i)
          problem.SetParameterLowerBound(x.data(), (int)at + i, kOffset - 0.9 / s[i]);
      at += k;
    }
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  so.max_num_iterations = 60;
  so.function_tolerance = loose ? 1e-9 : 1e-12;
  so.parameter_tolerance = loose ? 1e-9 : 1e-12;
  so.gradient_tolerance = 1e-14;
  so.num_threads = 1;
  ceres::Solver::Summary sum;
  ceres::Solve(so, &problem, &sum);
  fr.iterations = (int)sum.iterations.size();
  fr.ok = sum.IsSolutionUsable();
  for (int i = 0; i < dim; ++i) fr.u[i] = x[i] - kOffset;
  fr.chi2 = 2 * sum.final_cost;
  fr.effects = model_effects(*d.sc, effects, fr.u);

  // Covariance of u (residuals are in sigma units, so no rescaling), then
  // physical units, then through full_from_free for fuel_asymmetry's dK.
  Eigen::MatrixXd Cu = Eigen::MatrixXd::Constant(dim, dim, NAN);
  if (covariance && fr.ok) {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;  // pseudo-inverse: unobservable directions do not abort
    co.min_reciprocal_condition_number = 1e-14;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks{{x.data(), x.data()}};
    if (cov.Compute(blocks, &problem)) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(dim, dim);
      cov.GetCovarianceBlock(x.data(), x.data(), m.data());
      Cu = m;
    }
  }
  fr.corr = Eigen::MatrixXd::Zero(dim, dim);
  for (int i = 0; i < dim; ++i)
    for (int j = 0; j < dim; ++j) fr.corr(i, j) = Cu(i, j) / std::sqrt(Cu(i, i) * Cu(j, j));
  size_t at = 0;
  for (const auto& name : effects) {
    const int k = effect_free_dim(name, *d.sc);
    const std::vector<double> s = effect_param_scales(name, *d.sc);
    Eigen::MatrixXd C(k, k);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) C(i, j) = Cu(at + i, at + j) * s[i] * s[j];
    const Eigen::MatrixXd T = full_from_free_jacobian(name, *d.sc);
    const Eigen::MatrixXd F = T * C * T.transpose();
    std::vector<double> sg(F.rows());
    for (int i = 0; i < F.rows(); ++i) sg[i] = std::sqrt(std::max(0.0, F(i, i)));
    if (!covariance) sg.assign(F.rows(), NAN);
    fr.sigma.push_back(sg);
    at += k;
  }
  return fr;
}

}  // namespace boomtab::diag
