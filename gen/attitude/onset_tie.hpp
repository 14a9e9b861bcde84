// The nutation an event starts, from the physics of the event.
//
// At an event the attitude is continuous.  A severed piece leaves with its
// own momentum and the body rates are continuous: the body, spinning at
// rate W about the old MPA m1, has h_b = I2 w = W (C m2 + T d) (d = m1 - m2
// in the new principal frame, T = diag(A, B)), so the spin axis starts at
// u0 = diag(A/C, B/C) d from the new MPA.  A boom that stops deploying keeps
// its wire on board: H is continuous, h_b stays on m1 and u0 = d.  From
// there the spin axis cones about the new MPA as the torque-free body's
// linearised motion du/dt = M u, M = W [[0, -(C-B)/B], [(C-A)/A, 0]] in the
// principal axes (rate lambda = W sqrt((C-A)(C-B)/(AB))), decaying with the
// damper's time constant: u(t) = e^{-dt/tau} [cos(lambda dt) u0 +
// sin(lambda dt) (M / lambda) u0].  So the nutation's amplitude and phase
// at the event follow from the MPA shift, and the phase it has later tells
// when the event was: a step too small to show its nutation on its own is
// placed by it (event_time.hpp).
#pragma once
#include <Eigen/Dense>

#include "attitude/geometry.hpp"

namespace boomtab::att {

struct OnsetTie {
  bool ok = false;
  // u0 = K[h] d for the two kinds of event: 0 severed (rates continuous),
  // 1 stopped deploying (momentum continuous), in the tangent frame's
  // gnomonic coordinates.
  Matrix2d K[2] = {Matrix2d::Identity(), Matrix2d::Identity()};
  Matrix2d shape = Matrix2d::Zero();  // M / lambda: v0 = shape u0
  double lambda = 0;                  // torque-free nutation rate, rad/s
};

// The tie for a body of inertia `inertia` (kg m^2, body frame) spinning at
// `spin` rad/s about the spin axis of tangent frame `frame` (its ref, the
// new MPA's estimate).  Not ok when the inertia is not finite and positive
// definite, or its major axis is not within 10 deg of the frame's ref.
OnsetTie onset_tie(const Matrix3d& inertia, const TangentFrame& frame, double spin);

}  // namespace boomtab::att
