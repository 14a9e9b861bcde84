#include "attitude/onset_tie.hpp"

#include <cmath>

namespace boomtab::att {

OnsetTie onset_tie(const Matrix3d& inertia, const TangentFrame& frame, double spin) {
  OnsetTie out;
  if (!inertia.allFinite() || !(spin > 0)) return out;
  const Eigen::SelfAdjointEigenSolver<Matrix3d> es(0.5 * (inertia + inertia.transpose()));
  const Eigen::Vector3d m = es.eigenvalues();  // ascending: A <= B <= C
  if (!(m(0) > 0)) return out;
  Vector3d ec = es.eigenvectors().col(2);
  if (ec.dot(frame.ref) < 0) ec = -ec;  // the body spins about +ref
  if (ec.dot(frame.ref) < std::cos(10.0 / kDegPerRad)) return out;
  const Vector3d ea = es.eigenvectors().col(0), eb = ec.cross(ea);  // right-handed (a, b, c)
  const double A = m(0), B = eb.dot(inertia * eb), C = m(2);
  // Principal transverse axes -> the frame's tangent coordinates.
  Matrix2d P;
  P << frame.e1.dot(ea), frame.e1.dot(eb), frame.e2.dot(ea), frame.e2.dot(eb);
  const Matrix2d Pi = P.inverse();
  out.lambda = spin * std::sqrt((C - A) * (C - B) / (A * B));
  if (!(out.lambda > 0)) return out;
  Matrix2d M;
  M << 0, -spin * (C - B) / B, spin * (C - A) / A, 0;
  out.shape = P * (M / out.lambda) * Pi;
  out.K[0] = P * Eigen::Vector2d(A / C, B / C).asDiagonal() * Pi;
  out.K[1] = Matrix2d::Identity();
  out.ok = true;
  return out;
}

}  // namespace boomtab::att
