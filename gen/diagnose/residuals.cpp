#include "diagnose/residuals.hpp"

#include <stdexcept>

#include "diagnose/parallel.hpp"

namespace boomtab::diag {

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
    const std::vector<double> s = effect_param_scales(name, sc);
    std::vector<double> free(k);
    for (int i = 0; i < k; ++i) free[i] = (at + i < u.size() ? u[at + i] : 0.0) * s[i];
    out.push_back({name, full_from_free(name, sc, free.data())});
    at += k;
  }
  return out;
}

bool model_physical(const Spacecraft& sc, const std::vector<std::string>& effects,
                    const std::vector<double>& u) {
  for (const Effect& e : model_effects(sc, effects, u))
    if (effect_bounded(e.name))
      for (double p : e.params)
        if (!(p > -0.9)) return false;
  return true;
}

SolveOptions eval_solve_options() {
  SolveOptions o;
  o.tol_rad = 1e-13;
  return o;
}

namespace {

void count(const FitData& d, long n) {
  d.solves += n;
  if (d.progress) d.progress->step(n);
}

}  // namespace

bool models_residuals(const FitData& d, const std::vector<std::vector<std::string>>& effects,
                      const std::vector<std::vector<double>>& u,
                      std::vector<std::vector<Vector2d>>& out) {
  const size_t m = effects.size(), n = d.n();
  std::vector<Applied> applied;
  applied.reserve(m);
  try {
    for (size_t k = 0; k < m; ++k)
      applied.push_back(apply_effects(*d.sc, model_effects(*d.sc, effects[k], u[k])));
  } catch (const InputError&) {
    return false;  // unphysical parameters
  }
  out.assign(m, std::vector<Vector2d>(n, Vector2d::Zero()));
  std::atomic<bool> ok{true};
  const SolveOptions o = eval_solve_options();
  parallel_for(long(m * n), d.threads, [&](long t) {
    const size_t k = size_t(t) / n, i = size_t(t) % n;
    if (!ok) return;
    try {
      out[k][i] = tangent_residual(predict_mpa(applied[k], d.states[i], o), d.obs[i]);
    } catch (const std::runtime_error&) {
      ok = false;  // no convergence
    }
  });
  count(d, long(m * n));
  return ok;
}

bool model_residuals(const FitData& d, const std::vector<std::string>& effects,
                     const std::vector<double>& u, std::vector<Vector2d>& out,
                     const std::vector<int>& rows) {
  if (out.size() != d.n()) out.assign(d.n(), Vector2d::Zero());
  Applied a;
  try {
    a = apply_effects(*d.sc, model_effects(*d.sc, effects, u));
  } catch (const InputError&) {
    return false;
  }
  const long n = rows.empty() ? long(d.n()) : long(rows.size());
  std::atomic<bool> ok{true};
  const SolveOptions o = eval_solve_options();
  parallel_for(n, d.threads, [&](long t) {
    const int i = rows.empty() ? int(t) : rows[t];
    if (!ok) return;
    try {
      out[i] = tangent_residual(predict_mpa(a, d.states[i], o), d.obs[i]);
    } catch (const std::runtime_error&) {
      ok = false;
    }
  });
  count(d, n);
  return ok;
}

double chi2_of(const FitData& d, const std::vector<Vector2d>& r, const std::vector<int>& rows) {
  double s = 0;
  auto add = [&](size_t i) { s += r[i].squaredNorm() / (d.sigma_rad[i] * d.sigma_rad[i]); };
  if (rows.empty())
    for (size_t i = 0; i < d.n(); ++i) add(i);
  else
    for (int i : rows) add(size_t(i));
  return s;
}

Block block_of(const Spacecraft& sc, const std::vector<std::string>& model,
               const std::string& name) {
  int at = 0;
  for (const auto& m : model) {
    const int k = effect_free_dim(m, sc);
    if (m == name) return {at, k};
    at += k;
  }
  return {at, 0};
}

}  // namespace boomtab::diag
