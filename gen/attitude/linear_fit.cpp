#include "attitude/linear_fit.hpp"

#include <cmath>

namespace boomtab::att {

namespace {

// A nutation term stops mattering after 30 e-foldings (1e-13 of its start).
bool active(const NutationTerm& n, size_t i, double t) {
  return n.active(i) && (t - n.onset) < 30 * n.tau;
}

// Local design row pair: up to kMaxLocal columns with their global indices.
constexpr int kMaxLocal = 6 + 4 * 8;
struct Local {
  int idx[kMaxLocal];
  Eigen::Vector2d col[kMaxLocal];
  int m = 0;
  void add(int g, const Eigen::Vector2d& c) {
    if (m < kMaxLocal) idx[m] = g, col[m++] = c;
  }
};

Eigen::Vector2d weights_of(const Prepared& p, const NoiseModel& nm, size_t i) {
  return sample_weights(p, nm, i);
}

// Design of sample i in block b (block index bi): y and the local columns.
void design(const Prepared& p, const ModelSpec& s, const LinearFit& f, int bi, size_t i,
            Eigen::Vector2d* y, Local* L) {
  const Block& b = s.blocks[bi];
  Eigen::Matrix2d G;
  sample_track(p, b, i, y, &G);
  const double t = p.d->t[i];
  L->m = 0;
  L->add(f.mu_index(b.mu), Eigen::Vector2d(1, 0));
  L->add(f.mu_index(b.mu) + 1, Eigen::Vector2d(0, 1));
  const int g = f.block_index(s, bi);
  L->add(g, G.col(0));
  L->add(g + 1, G.col(1));
  if (s.drift) {
    L->add(g + 2, G.col(0) * (t - b.t_ref));
    L->add(g + 3, G.col(1) * (t - b.t_ref));
  }
  for (size_t j = 0; j < s.nut.size(); ++j) {
    const NutationTerm& n = s.nut[j];
    if (!active(n, i, t)) continue;
    const double dt = t - n.onset, e = std::exp(-dt / n.tau);
    const double ph = n.lambda * dt + n.kappa * (1 - std::exp(-2 * dt / n.tau));
    const double c = e * std::cos(ph), sn = e * std::sin(ph);
    const int k = f.nut_index(s, static_cast<int>(j));
    L->add(k, Eigen::Vector2d(c, 0));
    L->add(k + 1, Eigen::Vector2d(0, c));
    L->add(k + 2, Eigen::Vector2d(sn, 0));
    L->add(k + 3, Eigen::Vector2d(0, sn));
  }
}

}  // namespace

Eigen::Vector2d sample_weights(const Prepared& p, const NoiseModel& nm, size_t i) {
  if (nm.use_given && p.sigma_given) {
    const double w = 1.0 / (p.sigma_rad[i] * p.sigma_rad[i]);
    return Eigen::Vector2d(w, w);
  }
  return nm.sigma_axis.cwiseProduct(nm.sigma_axis).cwiseInverse();
}

void h_basis(const Eigen::Vector3d& H, Eigen::Vector3d* f1, Eigen::Vector3d* f2) {
  const TangentFrame t(H);
  *f1 = t.e1;
  *f2 = t.e2;
}

void sample_track(const Prepared& p, const Block& b, size_t i, Eigen::Vector2d* y,
                  Eigen::Matrix2d* G) {
  if (!(b.basis_of == b.H)) {
    h_basis(b.H, &b.f1, &b.f2);
    b.basis_of = b.H;
  }
  const Eigen::Vector3d &f1 = b.f1, &f2 = b.f2;
  const double dt = p.d->t[i] - b.t_ref;
  const Eigen::Vector3d Ht = (b.H + dt * (b.Hdot(0) * f1 + b.Hdot(1) * f2)).normalized();
  const Quaterniond qc = p.d->q[i].conjugate();
  const Eigen::Vector3d v = qc * Ht;
  *y = b.frame.coords(v);
  if (G) {
    const Eigen::Matrix<double, 2, 3> J = b.frame.jacobian(v);
    G->col(0) = J * (qc * f1);
    G->col(1) = J * (qc * f2);
  }
}

Eigen::Vector2d nutation_value(const NutationTerm& n, size_t i, double t, const Eigen::Vector2d& a,
                               const Eigen::Vector2d& b) {
  if (!active(n, i, t)) return Eigen::Vector2d::Zero();
  const double dt = t - n.onset, e = std::exp(-dt / n.tau);
  const double ph = n.lambda * dt + n.kappa * (1 - std::exp(-2 * dt / n.tau));
  return e * (std::cos(ph) * a + std::sin(ph) * b);
}

namespace {

// Gauss-Newton passes on H with the frames fixed (one round of fit_linear).
void gauss_newton(const Prepared& p, ModelSpec& s, const NoiseModel& nm, int max_iterations,
                  LinearFit& f) {
  const int P = f.n_par;
  Eigen::Vector2d y;
  Local L;
  for (int it = 0; it < max_iterations; ++it) {
    f.N = Eigen::MatrixXd::Zero(P, P);
    f.rhs = Eigen::VectorXd::Zero(P);
    f.yWy = 0;
    f.n = 0;
    for (int bi = 0; bi < static_cast<int>(s.blocks.size()); ++bi) {
      for (size_t i = s.blocks[bi].i0; i < s.blocks[bi].i1; ++i) {
        design(p, s, f, bi, i, &y, &L);
        const Eigen::Vector2d w = weights_of(p, nm, i);
        for (int a = 0; a < L.m; ++a) {
          const Eigen::Vector2d wa = w.cwiseProduct(L.col[a]);
          f.rhs(L.idx[a]) += wa.dot(y);
          for (int c = 0; c <= a; ++c) f.N(L.idx[a], L.idx[c]) += wa.dot(L.col[c]);
        }
        f.yWy += w.dot(y.cwiseProduct(y));
        ++f.n;
      }
    }
    // Local columns come in ascending global order, so only the lower
    // triangle was filled: mirror it.
    f.N.triangularView<Eigen::StrictlyUpper>() = f.N.transpose();
    Eigen::LDLT<Eigen::MatrixXd> ldlt(f.N);
    f.theta = ldlt.solve(f.rhs);
    if (ldlt.info() != Eigen::Success || !f.theta.allFinite())
      f.theta = f.N.completeOrthogonalDecomposition().solve(f.rhs);
    f.iterations = it + 1;
    double step = 0;
    for (int bi = 0; bi < static_cast<int>(s.blocks.size()); ++bi) {
      Block& b = s.blocks[bi];
      const int g = f.block_index(s, bi);
      Eigen::Vector3d f1, f2;
      h_basis(b.H, &f1, &f2);
      // y was computed at the current H: its coefficient on G is the
      // current error of H, so the better H is H minus it.
      const Eigen::Vector3d newH = (b.H - f.theta(g) * f1 - f.theta(g + 1) * f2).normalized();
      step = std::max(step, std::hypot(f.theta(g), f.theta(g + 1)));
      if (s.drift) {
        const double span = p.d->t[b.i1 - 1] - p.d->t[b.i0];
        Eigen::Vector3d n1, n2;
        h_basis(newH, &n1, &n2);
        // Re-express the drift in the new basis (the basis turns with H).
        const Eigen::Vector3d drift =
            (b.Hdot(0) - f.theta(g + 2)) * f1 + (b.Hdot(1) - f.theta(g + 3)) * f2;
        b.Hdot = Eigen::Vector2d(drift.dot(n1), drift.dot(n2));
        step = std::max(step, span * std::hypot(f.theta(g + 2), f.theta(g + 3)));
      }
      b.H = newH;
    }
    if (step < 1e-11) break;
  }
}

}  // namespace

const TangentFrame& mu_frame(const ModelSpec& s, int m) {
  for (const auto& b : s.blocks)
    if (b.mu == m) return b.frame;
  return s.blocks.front().frame;
}

LinearFit fit_linear(const Prepared& p, ModelSpec& s, const NoiseModel& nm, int max_iterations) {
  LinearFit f;
  f.n_par = 2 * s.n_mu + 4 * static_cast<int>(s.blocks.size()) + 4 * static_cast<int>(s.nut.size());
  for (int b = 0; b < static_cast<int>(s.blocks.size()); ++b)
    s.blocks[b].frame = mu_frame(s, s.blocks[b].mu);
  for (int round = 0;; ++round) {
    gauss_newton(p, s, nm, max_iterations, f);
    double moved = 0;
    for (int m = 0; m < s.n_mu; ++m)
      moved = std::max(moved, f.theta.segment<2>(f.mu_index(m)).norm());
    if (moved < 1e-7 || round == 3) break;
    for (int m = 0; m < s.n_mu; ++m) {
      const TangentFrame c(mu_frame(s, m).direction(f.theta.segment<2>(f.mu_index(m))));
      for (auto& b : s.blocks)
        if (b.mu == m) b.frame = c;
    }
  }
  Eigen::Vector2d y;
  Local L;
  f.cov = f.N.completeOrthogonalDecomposition().pseudoInverse();
  // Residuals per axis at the final linearisation (the last step is below
  // 1e-11 rad, so the model is y - X theta with theta's H part ~ 0).
  f.rss.setZero();
  f.chi2 = 0;
  for (int bi = 0; bi < static_cast<int>(s.blocks.size()); ++bi) {
    for (size_t i = s.blocks[bi].i0; i < s.blocks[bi].i1; ++i) {
      design(p, s, f, bi, i, &y, &L);
      Eigen::Vector2d r = y;
      for (int a = 0; a < L.m; ++a) r -= L.col[a] * f.theta(L.idx[a]);
      f.rss += r.cwiseProduct(r);
      f.chi2 += weights_of(p, nm, i).dot(r.cwiseProduct(r));
    }
  }
  return f;
}

Residuals residuals(const Prepared& p, const ModelSpec& s, const LinearFit& f) {
  Residuals out;
  out.r.assign(p.n, Eigen::Vector2d::Zero());
  out.nut.assign(p.n, Eigen::Vector2d::Zero());
  Eigen::Vector2d y;
  Local L;
  for (int bi = 0; bi < static_cast<int>(s.blocks.size()); ++bi) {
    for (size_t i = s.blocks[bi].i0; i < s.blocks[bi].i1; ++i) {
      design(p, s, f, bi, i, &y, &L);
      Eigen::Vector2d r = y;
      for (int a = 0; a < L.m; ++a) r -= L.col[a] * f.theta(L.idx[a]);
      out.r[i] = r;
      for (size_t j = 0; j < s.nut.size(); ++j) {
        const int k = f.nut_index(s, static_cast<int>(j));
        out.nut[i] += nutation_value(s.nut[j], i, p.d->t[i], f.theta.segment<2>(k),
                                     f.theta.segment<2>(k + 2));
      }
    }
  }
  return out;
}

}  // namespace boomtab::att

namespace boomtab::att {

void mu_difference(const ModelSpec& s, const LinearFit& f, int a, int b, Eigen::Vector2d* d,
                   Eigen::Matrix2d* C) {
  const TangentFrame& fa = mu_frame(s, a);
  const TangentFrame& fb = mu_frame(s, b);
  const int ia = f.mu_index(a), ib = f.mu_index(b);
  const Eigen::Vector2d mb = f.theta.segment<2>(ib);
  auto in_a = [&](const Eigen::Vector2d& m) { return fa.coords(fb.direction(m)); };
  Eigen::Matrix2d J;
  for (int c = 0; c < 2; ++c) {
    Eigen::Vector2d h = Eigen::Vector2d::Zero();
    h(c) = 1e-7;
    J.col(c) = (in_a(mb + h) - in_a(mb - h)) / 2e-7;
  }
  *d = in_a(mb) - f.theta.segment<2>(ia);
  const Eigen::Matrix2d Caa = f.cov.block<2, 2>(ia, ia), Cbb = f.cov.block<2, 2>(ib, ib),
                        Cab = f.cov.block<2, 2>(ia, ib);
  *C = Caa + J * Cbb * J.transpose() - Cab * J.transpose() - J * Cab.transpose();
}

}  // namespace boomtab::att

namespace boomtab::att {

namespace {

// Columns of one enabled nutation's nonlinear parameters at sample i, in the
// scaled parameters (lambda tau, ln tau, kappa): the derivative of
// e (cos phi a + sin phi b), e = exp(-dt / tau), phi = lambda dt + kappa (1 - exp(-2 dt / tau)).
void nonlinear_columns(const NutationTerm& n, double t, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b, Eigen::Vector2d col[3]) {
  const double dt = t - n.onset, e = std::exp(-dt / n.tau), e2 = std::exp(-2 * dt / n.tau);
  const double ph = n.lambda * dt + n.kappa * (1 - e2);
  const Eigen::Vector2d v = e * (std::cos(ph) * a + std::sin(ph) * b);
  const Eigen::Vector2d dv = e * (-std::sin(ph) * a + std::cos(ph) * b);  // d v / d phi
  col[0] = dv * (dt / n.tau);                                             // d / d (lambda tau)
  col[1] = v * (dt / n.tau) + dv * (n.kappa * (-2 * dt / n.tau) * e2);    // d / d ln tau
  col[2] = dv * (1 - e2);                                                 // d / d kappa
}

}  // namespace

Eigen::MatrixXd fisher_information(const Prepared& p, const ModelSpec& s, const LinearFit& f,
                                   const NoiseModel& nm) {
  const int P = f.n_par, J = static_cast<int>(s.nut.size());
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(P + 3 * J, P + 3 * J);
  Eigen::Vector2d y;
  Local L;
  std::vector<int> idx;
  std::vector<Eigen::Vector2d> col;
  for (int bi = 0; bi < static_cast<int>(s.blocks.size()); ++bi) {
    for (size_t i = s.blocks[bi].i0; i < s.blocks[bi].i1; ++i) {
      design(p, s, f, bi, i, &y, &L);
      idx.assign(L.idx, L.idx + L.m);
      col.assign(L.col, L.col + L.m);
      const double t = p.d->t[i];
      for (int j = 0; j < J; ++j) {
        const NutationTerm& n = s.nut[j];
        if (!active(n, i, t)) continue;
        const int k = f.nut_index(s, j);
        Eigen::Vector2d c[3];
        nonlinear_columns(n, t, f.theta.segment<2>(k), f.theta.segment<2>(k + 2), c);
        for (int q = 0; q < 3; ++q) idx.push_back(P + 3 * j + q), col.push_back(c[q]);
      }
      const Eigen::Vector2d w = sample_weights(p, nm, i);
      for (size_t a = 0; a < idx.size(); ++a) {
        const Eigen::Vector2d wa = w.cwiseProduct(col[a]);
        for (size_t c = 0; c < idx.size(); ++c) F(idx[a], idx[c]) += wa.dot(col[c]);
      }
    }
  }
  // A nutation the fit leaves out (disabled) has no information: its rows
  // stay zero and the pseudo-inverse leaves them out.
  return F;
}

Eigen::MatrixXd bound_covariance(const Eigen::MatrixXd& F) {
  return F.completeOrthogonalDecomposition().pseudoInverse();
}

}  // namespace boomtab::att
