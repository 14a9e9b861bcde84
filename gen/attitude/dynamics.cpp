#include "attitude/dynamics.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <stdexcept>
#include <string>

namespace boomtab::att {

Eigen::Vector3d momentum_body(const Phase& p, const BodyState& x) {
  return p.inertia * x.w + p.damper.inertia * x.s * p.damper.axis;
}

Eigen::Vector3d momentum_inertial(const Phase& p, const BodyState& x) {
  return x.q.normalized() * momentum_body(p, x);
}

double energy(const Phase& p, const BodyState& x) {
  const Eigen::Vector3d& n = p.damper.axis;
  const double J = p.damper.inertia, wn = n.dot(x.w);
  return 0.5 * x.w.dot(p.inertia * x.w) - 0.5 * J * wn * wn + 0.5 * J * (wn + x.s) * (wn + x.s);
}

namespace {

struct OdeParams {
  Eigen::Matrix3d I, Minv;  // locked inertia, (I - J n n^T)^-1
  Eigen::Vector3d n;
  double J = 0, c = 0;
};

// y = (q_w, q_x, q_y, q_z, w_x, w_y, w_z, s); dq/dt = q (0, w) / 2.
int rhs(double /*t*/, const double y[], double dy[], void* params) {
  const auto& p = *static_cast<const OdeParams*>(params);
  const Eigen::Vector3d w(y[4], y[5], y[6]);
  const double s = y[7];
  dy[0] = -0.5 * (y[1] * w.x() + y[2] * w.y() + y[3] * w.z());
  dy[1] = 0.5 * (y[0] * w.x() + y[2] * w.z() - y[3] * w.y());
  dy[2] = 0.5 * (y[0] * w.y() + y[3] * w.x() - y[1] * w.z());
  dy[3] = 0.5 * (y[0] * w.z() + y[1] * w.y() - y[2] * w.x());
  const Eigen::Vector3d h = p.I * w + p.J * s * p.n;
  const Eigen::Vector3d wdot = p.Minv * (-w.cross(h) + p.c * s * p.n);
  dy[4] = wdot.x();
  dy[5] = wdot.y();
  dy[6] = wdot.z();
  dy[7] = p.J > 0 ? -(p.c / p.J) * s - p.n.dot(wdot) : 0.0;
  return GSL_SUCCESS;
}

}  // namespace

struct Integrator::Impl {
  OdeParams p;
  gsl_odeiv2_system sys{};
  gsl_odeiv2_driver* drv = nullptr;
};

Integrator::Integrator(const Phase& ph, double tol) : phase_(ph), impl_(std::make_unique<Impl>()) {
  auto& p = impl_->p;
  p.I = ph.inertia;
  p.n = ph.damper.axis;
  p.J = ph.damper.inertia;
  p.c = ph.damper.c;
  p.Minv = (p.I - p.J * p.n * p.n.transpose()).inverse();
  impl_->sys = gsl_odeiv2_system{rhs, nullptr, 8, &impl_->p};
  impl_->drv = gsl_odeiv2_driver_alloc_y_new(&impl_->sys, gsl_odeiv2_step_rk8pd, 1e-3, tol, tol);
  if (!impl_->drv) throw std::runtime_error("simulate-attitude: GSL could not allocate the driver");
  gsl_odeiv2_driver_set_nmax(impl_->drv, 0);
}

Integrator::~Integrator() {
  if (impl_ && impl_->drv) gsl_odeiv2_driver_free(impl_->drv);
}

void Integrator::advance(BodyState& x, double t0, double t1) {
  if (t1 <= t0) return;
  double y[8] = {x.q.w(), x.q.x(), x.q.y(), x.q.z(), x.w.x(), x.w.y(), x.w.z(), x.s};
  double t = t0;
  const int rc = gsl_odeiv2_driver_apply(impl_->drv, &t, t1, y);
  if (rc != GSL_SUCCESS)
    throw std::runtime_error("simulate-attitude: GSL odeiv2 failed at t = " + std::to_string(t) +
                             " s (" + gsl_strerror(rc) + ")");
  x.q = Eigen::Quaterniond(y[0], y[1], y[2], y[3]);
  x.w = Eigen::Vector3d(y[4], y[5], y[6]);
  x.s = y[7];
}

}  // namespace boomtab::att
