#include "diagnose/linear.hpp"

#include <algorithm>
#include <cmath>

namespace boomtab::diag {

namespace {

// Central-difference step, in effect scales: large against the solver's
// 1e-13 rad tolerance (a scale moves the MPA by about 1e-4 rad), small
// against the curvature of every effect.
constexpr double kStep = 0.02;
// A null direction of a fold fit moving a held-out row's residual by more
// than this (sigma units per effect scale) leaves that row untested along it.
constexpr double kUntested = 1e-3;

// The model with `e` switched on (appended with zero parameters if new) or
// off, and its parameter vector.
Point with_effect(const Spacecraft& sc, const Point& at, const std::string& e, bool on) {
  Point p;
  size_t j = 0;
  for (const auto& m : at.model) {
    const int k = effect_free_dim(m, sc);
    if (m != e || on) {
      p.model.push_back(m);
      for (int i = 0; i < k; ++i) p.u.push_back(at.u[j + i]);
    }
    j += k;
  }
  if (on && std::find(at.model.begin(), at.model.end(), e) == at.model.end()) {
    p.model.push_back(e);
    p.u.resize(p.u.size() + effect_free_dim(e, sc), 0.0);
  }
  return p;
}

void layout(Linearization& L, const Spacecraft& sc) {
  const size_t V = L.vocab.size();
  L.col0.assign(V, 0);
  L.ncol.assign(V, 0);
  L.toggle.assign(V, -1);
  L.in_base.assign(V, false);
  for (size_t v = 0; v < V; ++v) {
    const std::string& e = L.vocab[v];
    L.in_base[v] = std::find(L.at.model.begin(), L.at.model.end(), e) != L.at.model.end();
    const int k = effect_free_dim(e, sc);
    L.col0[v] = L.P;
    L.ncol[v] = k;
    L.P += k;
    if (k == 0) L.toggle[v] = L.F++;
  }
  L.ustar = Eigen::VectorXd::Zero(L.P);
  for (size_t v = 0; v < V; ++v) {
    if (!L.in_base[v]) continue;
    const Block b = block_of(sc, L.at.model, L.vocab[v]);
    for (int i = 0; i < b.k; ++i) L.ustar[L.col0[v] + i] = L.at.u[b.at + i];
  }
}

// Every perturbed model: +h and -h for each parameter column, then each toggle.
std::vector<Point> perturbations(const Linearization& L, const Spacecraft& sc) {
  std::vector<Point> out;
  for (size_t v = 0; v < L.vocab.size(); ++v) {
    const Point base = with_effect(sc, L.at, L.vocab[v], true);
    const Block b = block_of(sc, base.model, L.vocab[v]);
    for (int i = 0; i < L.ncol[v]; ++i)
      for (double s : {+kStep, -kStep}) {
        Point p = base;
        p.u[b.at + i] += s;
        out.push_back(p);
      }
  }
  for (size_t v = 0; v < L.vocab.size(); ++v)
    if (L.toggle[v] >= 0) out.push_back(with_effect(sc, L.at, L.vocab[v], !L.in_base[v]));
  return out;
}

void fill_columns(Linearization& L, const std::vector<std::vector<Vector2d>>& r) {
  const FitData& d = *L.d;
  const size_t n = d.n();
  L.X.resize(2 * n, L.dim());
  size_t p = 0;
  for (size_t v = 0; v < L.vocab.size(); ++v)
    for (int i = 0; i < L.ncol[v]; ++i, p += 2)
      for (size_t row = 0; row < n; ++row) {
        const Vector2d g = (r[p][row] - r[p + 1][row]) / (2 * kStep * d.sigma_rad[row]);
        L.X(2 * row, L.col0[v] + i) = g.x();
        L.X(2 * row + 1, L.col0[v] + i) = g.y();
      }
  for (size_t row = 0; row < n; ++row)
    L.X.block<2, 1>(2 * row, L.P) = L.rstar[row] / d.sigma_rad[row];
  for (size_t v = 0; v < L.vocab.size(); ++v) {
    if (L.toggle[v] < 0) continue;
    const int c = L.P + 1 + L.toggle[v];
    for (size_t row = 0; row < n; ++row) {
      // C is the effect's "on" contribution: on minus off.
      const Vector2d dr = (r[p][row] - L.rstar[row]) / d.sigma_rad[row];
      L.X.block<2, 1>(2 * row, c) = L.in_base[v] ? Vector2d(-dr) : dr;
    }
    ++p;
  }
}

void gram(Linearization& L) {
  L.fold_of.assign(L.d->n(), 0);
  L.Qf.assign(L.folds.size(), Eigen::MatrixXd::Zero(L.dim(), L.dim()));
  for (size_t f = 0; f < L.folds.size(); ++f)
    for (int i : L.folds[f]) {
      L.fold_of[i] = int(f);
      const auto rows = L.X.middleRows(2 * i, 2);
      L.Qf[f].noalias() += rows.transpose() * rows;
    }
  L.Q = Eigen::MatrixXd::Zero(L.dim(), L.dim());
  for (const auto& q : L.Qf) L.Q += q;
}

Eigen::MatrixXd sub(const Eigen::MatrixXd& M, const std::vector<int>& r,
                    const std::vector<int>& c) {
  Eigen::MatrixXd S(r.size(), c.size());
  for (size_t i = 0; i < r.size(); ++i)
    for (size_t j = 0; j < c.size(); ++j) S(i, j) = M(r[i], c[j]);
  return S;
}

// Minimum-norm u of min |X_I (u - u*) + X_fix z_fix|^2 on the Gram matrix Q.
Eigen::VectorXd solve_free(const Eigen::MatrixXd& Q, const std::vector<int>& I,
                           const std::vector<int>& fix, const Eigen::VectorXd& zfix,
                           const Eigen::VectorXd& us, Eigen::MatrixXd* cov, Eigen::MatrixXd* null) {
  const Eigen::MatrixXd G = sub(Q, I, I);
  const Eigen::VectorXd b = sub(Q, I, fix) * zfix;
  Eigen::MatrixXd inv, nl;
  pinv_sym(G, inv, nl);
  if (cov) *cov = inv;
  if (null) *null = nl;
  return inv * (G * us - b);
}

}  // namespace

void pinv_sym(const Eigen::MatrixXd& G, Eigen::MatrixXd& inv, Eigen::MatrixXd& null) {
  const int k = int(G.rows());
  inv = Eigen::MatrixXd::Zero(k, k);
  null.resize(k, 0);
  if (k == 0) return;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  const Eigen::VectorXd& lam = es.eigenvalues();
  const double thr = std::max(1e-6, 1e-12 * std::fabs(lam.maxCoeff()));
  std::vector<int> nulls;
  for (int j = 0; j < k; ++j) {
    const Eigen::VectorXd v = es.eigenvectors().col(j);
    if (lam[j] > thr)
      inv.noalias() += v * v.transpose() / lam[j];
    else
      nulls.push_back(j);
  }
  null.resize(k, Eigen::Index(nulls.size()));
  for (size_t j = 0; j < nulls.size(); ++j)
    null.col(Eigen::Index(j)) = es.eigenvectors().col(nulls[j]);
}

Linearization linearize(const FitData& d, const Point& at, const std::vector<std::string>& vocab,
                        const std::vector<std::vector<int>>& folds,
                        const std::vector<Vector2d>* rstar) {
  Linearization L;
  L.d = &d;
  L.vocab = vocab;
  L.at = at;
  L.folds = folds;
  layout(L, *d.sc);
  std::vector<Point> pts = perturbations(L, *d.sc);
  if (!rstar) pts.push_back(at);
  std::vector<std::vector<std::string>> models;
  std::vector<std::vector<double>> us;
  for (const Point& p : pts) {
    models.push_back(p.model);
    us.push_back(p.u);
  }
  std::vector<std::vector<Vector2d>> r;
  if (!models_residuals(d, models, us, r))
    throw ConvergenceError(
        "diagnose: the model cannot be solved for every observation near " +
        std::string(at.model.empty() ? "the nominal model" : "the fitted model"));
  L.rstar = rstar ? *rstar : r.back();
  fill_columns(L, r);
  gram(L);
  return L;
}

unsigned mask_of(const Linearization& L, const std::vector<std::string>& model) {
  unsigned m = 0;
  for (size_t v = 0; v < L.vocab.size(); ++v)
    if (std::find(model.begin(), model.end(), L.vocab[v]) != model.end()) m |= 1u << v;
  return m;
}

std::vector<std::string> model_of(const Linearization& L, unsigned mask) {
  std::vector<std::string> m;
  for (size_t v = 0; v < L.vocab.size(); ++v)
    if (mask >> v & 1u) m.push_back(L.vocab[v]);
  return m;
}

std::vector<int> lin_columns(const Linearization& L, unsigned mask) {
  std::vector<int> I;
  for (size_t v = 0; v < L.vocab.size(); ++v)
    if (mask >> v & 1u)
      for (int i = 0; i < L.ncol[v]; ++i) I.push_back(L.col0[v] + i);
  return I;
}

Eigen::VectorXd lin_coeffs(const Linearization& L, unsigned mask, const std::vector<double>& u) {
  Eigen::VectorXd z = Eigen::VectorXd::Zero(L.dim());
  z.head(L.P) = -L.ustar;  // parameters outside the model go to zero
  const std::vector<int> I = lin_columns(L, mask);
  for (size_t j = 0; j < I.size(); ++j) z[I[j]] = u[j] - L.ustar[I[j]];
  z[L.P] = 1;
  for (size_t v = 0; v < L.vocab.size(); ++v) {
    if (L.toggle[v] < 0) continue;
    const bool on = mask >> v & 1u;
    z[L.P + 1 + L.toggle[v]] = on && !L.in_base[v] ? 1.0 : !on && L.in_base[v] ? -1.0 : 0.0;
  }
  return z;
}

LinFit lin_fit(const Linearization& L, unsigned mask, bool with_cv) {
  LinFit f;
  f.mask = mask;
  f.model = model_of(L, mask);
  const std::vector<int> I = lin_columns(L, mask);
  f.k = int(I.size());
  std::vector<int> fix;
  for (int c = 0; c < L.dim(); ++c)
    if (std::find(I.begin(), I.end(), c) == I.end()) fix.push_back(c);
  const Eigen::VectorXd z0 = lin_coeffs(L, mask, std::vector<double>(I.size(), 0.0));
  Eigen::VectorXd zfix(fix.size()), us(I.size());
  for (size_t j = 0; j < fix.size(); ++j) zfix[j] = z0[fix[j]];
  for (size_t j = 0; j < I.size(); ++j) us[j] = L.ustar[I[j]];
  const Eigen::VectorXd u = solve_free(L.Q, I, fix, zfix, us, &f.cov, &f.null);
  f.u.assign(u.data(), u.data() + u.size());
  const Eigen::VectorXd z = lin_coeffs(L, mask, f.u);
  f.chi2 = z.dot(L.Q * z);
  f.bic = f.chi2 + f.k * std::log(2.0 * L.d->n());
  f.ok = model_physical(*L.d->sc, f.model, f.u);
  f.with_cv = with_cv;
  if (!with_cv) return f;
  for (size_t fo = 0; fo < L.folds.size(); ++fo) {
    const Eigen::MatrixXd Qt = L.Q - L.Qf[fo];
    const Eigen::VectorXd uf = solve_free(Qt, I, fix, zfix, us, nullptr, nullptr);
    f.fold_u.emplace_back(uf.data(), uf.data() + uf.size());
    const Eigen::VectorXd zf = lin_coeffs(L, mask, f.fold_u.back());
    f.ho_chi2 += zf.dot(L.Qf[fo] * zf);
  }
  return f;
}

std::vector<RowPrediction> row_predictions(const Linearization& L, const LinFit& f) {
  const std::vector<int> I = lin_columns(L, f.mask);
  std::vector<RowPrediction> out(L.d->n());
  for (size_t fo = 0; fo < L.folds.size(); ++fo) {
    Eigen::MatrixXd C, N;
    pinv_sym(sub(L.Q - L.Qf[fo], I, I), C, N);
    const Eigen::VectorXd z = lin_coeffs(L, f.mask, f.fold_u[fo]);
    for (int i : L.folds[fo]) {
      RowPrediction& p = out[i];
      const Eigen::MatrixXd rows = L.X.middleRows(2 * i, 2);
      p.r = rows * z;
      Eigen::MatrixXd J(2, I.size());
      for (size_t j = 0; j < I.size(); ++j) J.col(j) = rows.col(I[j]);
      p.P = Eigen::Matrix2d::Identity() + J * C * J.transpose();
      // Directions a fold leaves free are not tested on its held-out rows.
      Eigen::Matrix2d keep = Eigen::Matrix2d::Identity();
      p.dof = 2;
      if (N.cols() > 0) {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(J * N, Eigen::ComputeFullU);
        for (int s = 0; s < int(svd.singularValues().size()); ++s)
          if (svd.singularValues()[s] > kUntested) {
            const Vector2d e = svd.matrixU().col(s);
            keep -= e * e.transpose();
            --p.dof;
          }
      }
      if (p.dof == 2) {
        p.W = p.P.inverse();
      } else if (p.dof == 1) {
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(keep);
        const Vector2d e = es.eigenvectors().col(1);  // eigenvalue 1
        p.W = e * e.transpose() / e.dot(p.P * e);
      } else {
        p.W.setZero();
      }
    }
  }
  return out;
}

}  // namespace boomtab::diag
