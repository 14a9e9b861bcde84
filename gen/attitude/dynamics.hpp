// Torque-free rigid body with a viscous wheel nutation damper (damper.hpp),
// integrated with GSL's odeiv2 (8th-order Runge-Kutta Prince-Dormand, error
// control on every component).  State: the attitude quaternion q (rotates
// body vectors into the inertial frame, v_I = q v_B q*), the body rate w
// and the rotor rate s relative to the body.
#pragma once
#include <Eigen/Dense>
#include <memory>

#include "attitude/damper.hpp"

namespace boomtab::att {

struct Phase {  // one mass configuration of the spacecraft
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Identity();  // locked, about the CM, OCS
  Damper damper;
};

struct BodyState {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  // rad/s, body frame
  double s = 0;                                 // rotor rate relative to the body, rad/s
};

Eigen::Vector3d momentum_body(const Phase& p, const BodyState& x);      // h, body frame
Eigen::Vector3d momentum_inertial(const Phase& p, const BodyState& x);  // q h q*
double energy(const Phase& p, const BodyState& x);                      // kinetic, J

// Adaptive integration of one phase; advance() may be called repeatedly
// with increasing times and keeps its step size between calls.
class Integrator {
 public:
  // `tol`: absolute and relative error bound per step.
  Integrator(const Phase& p, double tol = 1e-13);
  ~Integrator();
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;
  // From time t0 to t1 >= t0.  Throws std::runtime_error on a GSL failure.
  void advance(BodyState& x, double t0, double t1);
  const Phase& phase() const { return phase_; }

  struct Impl;

 private:
  Phase phase_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace boomtab::att
