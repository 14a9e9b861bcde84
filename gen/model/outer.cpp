// Outer iteration: spin axis <- MPA until they agree. Three solvers:
//   plain  - the paper's straightforward iteration (Fig. 5);
//   aitken - the paper's accelerated series (Eqs. 27-34, Fig. 6);
//   fast   - ours: exact Newton on the coupled fixed point (CM and spin
//            axis at once), stopping on its estimate of the true error.
#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "model/kernels.hpp"
#include "model/solver.hpp"

namespace boomtab {

namespace {

struct Eval {
  InnerResult inner;
  Matrix3d J;
  Principal pr;
};

// Evaluates the outer map once and counts the inner iterations spent.
struct OuterMap {
  const Assembly& a;
  const SolveOptions& opt;
  int inner_total = 0;
  int evaluations = 0;
  double first_contraction = -1;

  Eval operator()(const Vector3d& spin, const Vector3d* warm) {
    Eval e;
    e.inner = inner_iteration(a, spin, opt.inner, warm);
    if (!e.inner.converged)
      throw ConvergenceError("inner iteration did not converge in " +
                             std::to_string(opt.inner.max_iterations) + " iterations");
    inner_total += e.inner.iterations;
    ++evaluations;
    if (first_contraction < 0) first_contraction = e.inner.contraction;
    e.J = total_inertia(a, e.inner);
    e.pr = principal(e.J);
    return e;
  }
};

Vector3d from_xy(double x, double y) {
  const double r2 = x * x + y * y;
  if (!(r2 < 1)) return Vector3d(NAN, NAN, NAN);
  return Vector3d(x, y, std::sqrt(1 - r2));
}

[[noreturn]] void fail(Solver s, const State& st, const std::string& why) {
  throw ConvergenceError(std::string(solver_name(s)) + " solver failed for state (" +
                         describe_state(st) + "): " + why);
}

struct Outcome {
  Eval ev;
  int outer = 0;
  double error_estimate = 0;
};

Outcome run_plain(OuterMap& g, const State& st, const SolveOptions& opt) {
  Vector3d w = Vector3d::UnitZ();
  double prev_step = 0;
  for (int k = 1; k <= opt.max_outer; ++k) {
    Eval ev = g(w, nullptr);  // the paper restarts the inner iteration each time
    const double step = angle_between(w, ev.pr.mpa);
    if (step < opt.tol_rad) {
      // Geometric tail of a linearly contracting iteration: err ~ step rho / (1 - rho).
      const double rho = (prev_step > 0) ? std::min(step / prev_step, 0.999) : 0.0;
      return {ev, k, step * rho / (1 - rho)};
    }
    prev_step = step;
    w = ev.pr.mpa;
  }
  fail(Solver::Plain, st,
       "no convergence within " + std::to_string(opt.max_outer) + " outer iterations");
}

Outcome run_aitken(OuterMap& g, const State& st, const SolveOptions& opt) {
  int k = 0;
  Vector3d w = Vector3d::UnitZ();
  double last_step = 0;
  // One normal step: returns true when spin axis and MPA agree.
  auto normal = [&](Vector3d& spin, Eval& ev) {
    if (++k > opt.max_outer)
      fail(Solver::Aitken, st,
           "no convergence within " + std::to_string(opt.max_outer) + " outer iterations");
    ev = g(spin, nullptr);
    last_step = angle_between(spin, ev.pr.mpa);
    if (last_step < opt.tol_rad) return true;
    spin = ev.pr.mpa;
    return false;
  };
  Eval ev;
  for (int i = 0; i < 2; ++i)  // a few normal steps to get the process started
    if (normal(w, ev)) return {ev, k, last_step};
  for (;;) {
    const Vector3d w0 = w;  // w_{i-1}
    if (normal(w, ev)) return {ev, k, last_step};
    const Vector3d w1 = w;  // w_i
    if (normal(w, ev)) return {ev, k, last_step};
    const Vector3d w2 = w;  // w_{i+1}
    double xy[2];
    for (int c = 0; c < 2; ++c) {
      const double e1 = w1[c] - w0[c], e2 = w2[c] - w1[c];        // Eq. 27
      const double alpha = e2 / e1;                               // Eq. 30
      const double xinf = (w2[c] - alpha * w1[c]) / (1 - alpha);  // Eq. 33
      if (!std::isfinite(alpha) || !std::isfinite(xinf) || std::fabs(alpha) >= 1) {
        std::ostringstream os;
        os.precision(3);
        os << "Eq. 30 breaks down in the " << (c ? 'y' : 'x') << " component (e_i = " << e1
           << ", e_i+1 = " << e2 << ", alpha = " << alpha << ") after " << k << " steps";
        fail(Solver::Aitken, st, os.str());
      }
      xy[c] = xinf;
    }
    w = from_xy(xy[0], xy[1]);  // Eq. 34
    if (!std::isfinite(w.z()))
      fail(Solver::Aitken, st, "extrapolated spin axis left the unit sphere");
  }
}

// --------------------------------------------------------------- fast
// Newton on the coupled fixed point x = (C, p): C = Phi(C, p) (Eqs. 4, 8-9)
// and p = MPA_xy(C, p) (Eqs. 21-26), p = (wx, wy). A nested Newton that
// converges the inner iteration at every outer step cannot do better than
// one cold inner solve (5-9 iterations) plus the warm ones, which is more
// than 1/10 of the plain method on states where plain needs only a handful
// of outer steps; solving both levels at once spends exactly one inner
// iteration (one pass of Eqs. 4, 8-9) per Newton step. Derivatives are exact:
// forward mode (ceres::Jet) through the same kernels the iterations use,
// and the eigenvector derivative from first-order perturbation theory.
using Jet = ceres::Jet<double, 5>;
using V5 = Eigen::Matrix<double, 5, 1>;
using M5 = Eigen::Matrix<double, 5, 5>;

struct Linearization {
  V5 residual;   // (Phi - C, MPA_xy - p)
  M5 jacobian;   // d residual / d (C, p)
  Principal pr;  // of the inertia at x
};

kernels::Vec3<Jet> spin_of(const Jet& x, const Jet& y) {
  return kernels::Vec3<Jet>(x, y, sqrt(1.0 - x * x - y * y));
}

Linearization linearize(const Assembly& a, const V5& x) {
  kernels::Vec3<Jet> C;
  for (int i = 0; i < 3; ++i) C[i] = Jet(x[i], i);
  const kernels::Vec3<Jet> w = spin_of(Jet(x[3], 3), Jet(x[4], 4));
  kernels::Dirs<Jet> dirs;
  kernels::boom_directions(a, w, C, dirs);
  const kernels::Vec3<Jet> Phi = kernels::cm_from_directions(a, dirs);
  const kernels::Mat3<Jet> J = kernels::total_inertia(a, C, dirs);
  Matrix3d Jv;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) Jv(r, c) = J(r, c).a;
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(Jv);
  const Matrix3d& V = es.eigenvectors();
  const Vector3d& lam = es.eigenvalues();  // ascending: column 2 is the MPA
  Linearization L;
  L.pr.moments = lam.reverse();
  L.pr.mpa = V.col(2);
  if (L.pr.mpa.z() < 0) L.pr.mpa = -L.pr.mpa;
  const Vector3d& v1 = L.pr.mpa;
  // dv1 = sum_{k != 1} v_k (v_k^T dJ v1) / (lambda_1 - lambda_k): the
  // perturbation keeps |v1| = 1 and the sign chosen above.
  Eigen::Matrix<double, 2, 3> W;
  for (int k = 0; k < 2; ++k) W.row(k) = V.col(k).transpose() / (lam[2] - lam[k]);
  for (int d = 0; d < 5; ++d) {
    Matrix3d dJ;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) dJ(r, c) = J(r, c).v[d];
    const Vector3d dv = V.leftCols<2>() * (W * (dJ * v1));
    L.jacobian(3, d) = dv.x();
    L.jacobian(4, d) = dv.y();
    for (int r = 0; r < 3; ++r) L.jacobian(r, d) = Phi[r].v[d];
  }
  for (int r = 0; r < 3; ++r) {
    L.residual[r] = Phi[r].a - x[r];
    L.jacobian(r, r) -= 1;
  }
  L.residual[3] = v1.x() - x[3];
  L.residual[4] = v1.y() - x[4];
  L.jacobian(3, 3) -= 1;
  L.jacobian(4, 4) -= 1;
  return L;
}

// Step size in one unit: spin-axis radians plus the CM move seen from a
// boom attachment (metres over the attachment radius).
struct Scale {
  double inv_radius = 1;
  double operator()(const V5& d) const {
    return d.tail<2>().norm() + inv_radius * d.head<3>().norm();
  }
};

Outcome run_fast(OuterMap& g, const State& st, const SolveOptions& opt) {
  const Assembly& a = g.a;
  Scale norm;
  {
    double R = 0;
    for (const Boom& b : a.sc->booms) R += std::hypot(b.attachment_m.x(), b.attachment_m.y());
    norm.inv_radius = a.sc->booms.size() / std::max(R, 1e-3);
  }
  // Outer iterations are counted as the paper's are: evaluations of the
  // inertia and its MPA (each linearization, and the final check).
  const int bound = std::min(opt.max_outer, 40);
  int evals = 0;
  auto count = [&]() {
    if (++evals > bound)
      fail(Solver::Fast, st,
           "no convergence within " + std::to_string(bound) + " outer iterations");
  };
  auto lin = [&](const V5& x, Linearization& L) {
    if (!(x.tail<2>().squaredNorm() < 1)) return false;  // spin axis off the hemisphere
    count();
    ++g.inner_total;  // one pass of Eqs. 4, 8-9 (with derivatives)
    try {
      L = linearize(a, x);
    } catch (const ConvergenceError&) {
      return false;  // a trial step put the spin axis through an attachment
    }
    return L.residual.allFinite() && L.jacobian.allFinite();
  };
  V5 x;
  x << a.body.cm, 0, 0;  // the paper's start: body CM, spin along Z
  Linearization L;
  if (!lin(x, L)) fail(Solver::Fast, st, "cannot evaluate the model at the start");
  Eigen::PartialPivLU<M5> lu(L.jacobian);
  V5 dx = -lu.solve(L.residual);
  double s = norm(dx), s_prev = -1;
  for (;;) {
    if (!std::isfinite(s)) fail(Solver::Fast, st, "singular Newton system");
    // Error of x + dx: the Newton tail, from the observed contraction.
    const double theta = s_prev > 0 ? std::min(s / s_prev, 0.5) : 0.5;
    const double tail = s * theta / (1 - theta);
    if (tail <= opt.tol_rad) {
      const V5 xf = x + dx;
      count();
      Eval ev;
      const Vector3d w = from_xy(xf[3], xf[4]);
      const Vector3d cf = xf.head<3>();
      kernels::Dirs<double> dirs;
      kernels::boom_directions(a, w, cf, dirs);  // Eqs. 8-9 at the final CM
      ev.inner.cm = cf;
      ev.inner.boom_dirs.assign(dirs, dirs + a.sc->booms.size());
      ev.inner.iterations = g.inner_total;
      ev.inner.converged = true;
      ev.J = total_inertia(a, ev.inner);
      ev.pr = principal(ev.J);
      const double gap = angle_between(w, ev.pr.mpa);
      if (gap < opt.tol_rad) return {ev, evals, tail + gap};
    }
    // Take the step; damp it while the simplified Newton step at the trial
    // point does not contract (the restricted monotonicity test).
    double lambda = 1;
    Linearization Ln;
    V5 xn;
    double theta_t = 0;
    for (;;) {
      xn = x + lambda * dx;
      if (lin(xn, Ln)) {
        theta_t = norm(lu.solve(Ln.residual)) / s;
        if (theta_t < 1 - lambda / 4) break;
      }
      lambda *= 0.5;
      if (lambda < 1.0 / 64) fail(Solver::Fast, st, "Newton step does not reduce the residual");
    }
    x = xn;
    L = Ln;
    lu.compute(L.jacobian);
    dx = -lu.solve(L.residual);
    s_prev = lambda == 1 ? s : -1;
    s = norm(dx);
  }
}

}  // namespace

Eigen::Matrix2d outer_map_jacobian(const Spacecraft& sc, const State& st, const MassProps& fp) {
  const Assembly a = assemble(sc, st);
  V5 x;
  x << fp.cm, fp.mpa.x(), fp.mpa.y();
  const M5 A = linearize(a, x).jacobian;
  // Eliminate the CM (inner iteration converged): dC/dp = -A_CC^-1 A_Cp.
  const Eigen::Matrix<double, 3, 2> dCdp =
      -A.topLeftCorner<3, 3>().partialPivLu().solve(A.topRightCorner<3, 2>());
  return A.bottomRightCorner<2, 2>() + Eigen::Matrix2d::Identity() +
         A.bottomLeftCorner<2, 3>() * dCdp;
}

MassProps solve(const Spacecraft& sc, const State& st, const SolveOptions& opt) {
  const Assembly a = assemble(sc, st);
  OuterMap g{a, opt};
  Outcome o;
  switch (opt.solver) {
    case Solver::Plain:
      o = run_plain(g, st, opt);
      break;
    case Solver::Aitken:
      o = run_aitken(g, st, opt);
      break;
    case Solver::Fast:
      o = run_fast(g, st, opt);
      break;
  }
  MassProps r;
  r.cm = o.ev.inner.cm;
  r.inertia = o.ev.J;
  r.moments = o.ev.pr.moments;
  r.mpa = o.ev.pr.mpa;
  r.boom_dirs = o.ev.inner.boom_dirs;
  r.total_mass = a.total_mass;
  r.outer_iterations = o.outer;
  r.inner_iterations = g.inner_total;
  r.inner_contraction = g.first_contraction;
  r.error_estimate_rad = o.error_estimate;
  r.converged = true;
  return r;
}

}  // namespace boomtab
