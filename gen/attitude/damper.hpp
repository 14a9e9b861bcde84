// The spacecraft as the simulator sees it: a rigid body of (locked) inertia
// I carrying a viscous wheel nutation damper — a rotor of axial inertia J_d
// about the body-fixed axis n, coupled to the body by the viscous torque
// -c s (s: rotor rate relative to the body).  Angular momentum (body frame)
// h = I w + J_d s n; the equations
//   (I - J_d n n^T) dw/dt = -w x h + c s n,     ds/dt = -(c / J_d) s - n . dw/dt
// conserve the inertial angular momentum exactly and dissipate energy at
// the rate c s^2, so the body settles spinning about the major principal
// axis of I (where s = 0 and w x I w = 0).  The damper's inertia is part of
// I: the model's inertia tensor is the locked one.
//
// The nutation decay time constant tau is a chosen number.  Linearising
// about the steady spin w = W a (I a = C a) gives the 4 x 4 system
//   E dx/dt = A x,  x = (dw, s),  E = [I - J_d n n^T, 0; n^T, 1],
//   A = [W [a]x (C 1 - I),  -W J_d (a x n) + c n;  0,  -c / J_d],
// whose eigenvalues are 0 (a spin-rate change), the nutation pair
// -1/tau +- i lambda and the damper's own real mode.  design_damper()
// solves it numerically (Eigen's EigenSolver): the rotor is sized so that
// the best damping any c can give is 4/tau, and c is then the root of
// -Re(nutation eigenvalue) = 1/tau on the stiff side of that optimum (the
// damper's own mode then decays faster than a nutation period).
#pragma once
#include <Eigen/Dense>
#include <string>

namespace boomtab::att {

struct Damper {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // n, body frame (OCS), unit
  double inertia = 0;                               // J_d, kg m^2
  double c = 0;                                     // viscous coefficient, N m s
};

// Linearised modes about the steady spin at rate `spin` (rad/s) about the
// MPA of `I`.
struct Modes {
  double tau_s = 0;            // nutation decay time constant (amplitude e-folding)
  double nutation_rad_s = 0;   // body-frame nutation frequency lambda
  double damper_rate_1_s = 0;  // decay rate of the damper's own mode
  double undamped_rad_s = 0;   // lambda of the rigid body without the damper
  Eigen::Vector3d mpa = Eigen::Vector3d::UnitZ();
};
Modes linear_modes(const Eigen::Matrix3d& I, const Damper& d, double spin);

// Damper giving nutation decay time constant `tau_s` for inertia I spinning
// at `spin` rad/s.  Axis: halfway between the two transverse principal axes
// of I (so that it couples to both components of an elliptic nutation).
// Throws std::invalid_argument when tau_s is not positive and finite or is
// shorter than a rotor of a fifth of the smallest moment can give.
Damper design_damper(const Eigen::Matrix3d& I, double spin, double tau_s);

}  // namespace boomtab::att
