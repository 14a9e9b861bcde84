// Outer iteration: spin axis <- MPA until they agree. Three solvers:
//   plain  - the paper's straightforward iteration (Fig. 5);
//   aitken - the paper's accelerated series (Eqs. 27-34, Fig. 6);
//   fast   - ours: Newton-Broyden on the 2-D fixed point p = g(p), with a
//            finite-difference start Jacobian and warm-started inner
//            iterations, stopping on its estimate of the true error.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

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
      throw ConvergenceError("inner iteration did not converge in " + std::to_string(opt.inner.max_iterations) +
                             " iterations");
    inner_total += e.inner.iterations;
    if (std::getenv("BT_TRACE")) std::fprintf(stderr, "eval %d: %d inner\n", evaluations, e.inner.iterations);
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
  throw ConvergenceError(std::string(solver_name(s)) + " solver failed for state (" + describe_state(st) + "): " + why);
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
  fail(Solver::Plain, st, "no convergence within " + std::to_string(opt.max_outer) + " outer iterations");
}

Outcome run_aitken(OuterMap& g, const State& st, const SolveOptions& opt) {
  int k = 0;
  Vector3d w = Vector3d::UnitZ();
  double last_step = 0;
  // One normal step: returns true when spin axis and MPA agree.
  auto normal = [&](Vector3d& spin, Eval& ev) {
    if (++k > opt.max_outer)
      fail(Solver::Aitken, st, "no convergence within " + std::to_string(opt.max_outer) + " outer iterations");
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
      const double e1 = w1[c] - w0[c], e2 = w2[c] - w1[c];  // Eq. 27
      const double alpha = e2 / e1;                          // Eq. 30
      const double xinf = (w2[c] - alpha * w1[c]) / (1 - alpha);  // Eq. 33
      if (!std::isfinite(alpha) || !std::isfinite(xinf) || std::fabs(alpha) >= 1) {
        std::ostringstream os;
        os.precision(3);
        os << "Eq. 30 breaks down in the " << (c ? 'y' : 'x') << " component (e_i = " << e1 << ", e_i+1 = " << e2
           << ", alpha = " << alpha << ") after " << k << " steps";
        fail(Solver::Aitken, st, os.str());
      }
      xy[c] = xinf;
    }
    w = from_xy(xy[0], xy[1]);  // Eq. 34
    if (!std::isfinite(w.z())) fail(Solver::Aitken, st, "extrapolated spin axis left the unit sphere");
  }
}

Outcome run_fast(OuterMap& g, const State& st, const SolveOptions& opt) {
  // Unknown p = (wx, wy); residual F(p) = MPA_xy(p) - p. Newton's method
  // with a forward-difference Jacobian at the start and Broyden updates
  // after. Two things keep the inner iterations few: every inner iteration
  // is warm-started from a linear prediction C(p) ~ C_k + Dc (p - p_k) of
  // the CM (also learned from the differences and updated by Broyden), and
  // the difference evaluations need only enough precision for a Jacobian.
  using V2 = Eigen::Vector2d;
  using M2 = Eigen::Matrix2d;
  using M32 = Eigen::Matrix<double, 3, 2>;
  auto F = [](const Eval& e, const V2& p) { return V2(e.pr.mpa.x() - p.x(), e.pr.mpa.y() - p.y()); };
  V2 p(0, 0);
  Eval ev = g(Vector3d::UnitZ(), nullptr);
  V2 f = F(ev, p);
  int outer = 1;
  M2 Jf;
  M32 Dc = M32::Zero();
  auto fd_jacobian = [&]() {
    const double h = 1e-5;
    SolveOptions loose = opt;
    loose.inner.tol_m = std::max(opt.inner.tol_m, 1e-11);
    OuterMap gl{g.a, loose};
    for (int c = 0; c < 2; ++c) {
      V2 q = p;
      q[c] += h;
      const Vector3d warm = ev.inner.cm + Dc.col(c) * h;
      const Eval e = gl(from_xy(q.x(), q.y()), &warm);
      Jf.col(c) = (F(e, q) - f) / h;
      Dc.col(c) = (e.inner.cm - ev.inner.cm) / h;
    }
    g.inner_total += gl.inner_total;
    outer += 2;
  };
  fd_jacobian();
  int resets = 0;
  const int bound = std::min(opt.max_outer, 60);
  while (outer <= bound) {
    const V2 step = -Jf.partialPivLu().solve(f);
    const double est = step.norm();  // Newton step ~ distance to the fixed point
    if (!std::isfinite(est)) fail(Solver::Fast, st, "singular Jacobian");
    if (est < 0.5 * opt.tol_rad) return {ev, outer, est};
    const V2 pn = p + step;
    const Vector3d wn = from_xy(pn.x(), pn.y());
    if (!std::isfinite(wn.z())) fail(Solver::Fast, st, "step left the unit sphere");
    const Vector3d warm = ev.inner.cm + Dc * step;
    Eval en = g(wn, &warm);
    ++outer;
    const V2 fn = F(en, pn);
    const V2 df = fn - f;
    const Vector3d dC = en.inner.cm - ev.inner.cm;
    const double before = f.norm();
    p = pn;
    f = fn;
    ev = en;
    if (fn.norm() > 0.9 * before && resets < 3) {
      ++resets;  // no progress: the secant model is off, rebuild it here
      fd_jacobian();
    } else {
      const double s2 = step.squaredNorm();
      Jf += (df - Jf * step) * step.transpose() / s2;  // Broyden's good update
      Dc += (dC - Dc * step) * step.transpose() / s2;
    }
  }
  fail(Solver::Fast, st, "no convergence within " + std::to_string(bound) + " outer evaluations");
}

}  // namespace

MassProps solve(const Spacecraft& sc, const State& st, const SolveOptions& opt) {
  const Assembly a = assemble(sc, st);
  OuterMap g{a, opt};
  Outcome o;
  switch (opt.solver) {
    case Solver::Plain: o = run_plain(g, st, opt); break;
    case Solver::Aitken: o = run_aitken(g, st, opt); break;
    case Solver::Fast: o = run_fast(g, st, opt); break;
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
