// Small geometry the attitude layer shares: the tangent plane about a
// reference direction (gnomonic coordinates, in which the estimator works),
// rotations from small rotation vectors, and angles in the units of the
// telemetry (arcseconds) and of the reports (degrees).
#pragma once
#include <Eigen/Dense>
#include <cmath>

namespace boomtab::att {

using Eigen::Matrix2d;
using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;
constexpr double kArcsecPerRad = 180.0 * 3600.0 / kPi;

// Orthonormal basis (e1, e2) of the plane perpendicular to `ref`: e1 is the
// projection of OCS X (or Y when `ref` is near X), so that for ref near +Z
// the gnomonic coordinates are close to the tilts m_x / m_z, m_y / m_z.
struct TangentFrame {
  Vector3d ref = Vector3d::UnitZ(), e1 = Vector3d::UnitX(), e2 = Vector3d::UnitY();

  TangentFrame() = default;
  explicit TangentFrame(const Vector3d& r) : ref(r.normalized()) {
    const Vector3d seed = std::abs(ref.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
    e1 = (seed - seed.dot(ref) * ref).normalized();
    e2 = ref.cross(e1);
  }
  // Gnomonic coordinates of direction v (v . ref > 0).
  Vector2d coords(const Vector3d& v) const {
    const double z = v.dot(ref);
    return Vector2d(v.dot(e1) / z, v.dot(e2) / z);
  }
  // d coords / d v at v (2 x 3), for linearising.
  Eigen::Matrix<double, 2, 3> jacobian(const Vector3d& v) const {
    const double z = v.dot(ref);
    Eigen::Matrix<double, 2, 3> J;
    J.row(0) = (e1.transpose() - (v.dot(e1) / z) * ref.transpose()) / z;
    J.row(1) = (e2.transpose() - (v.dot(e2) / z) * ref.transpose()) / z;
    return J;
  }
  // Unit direction at gnomonic coordinates c.
  Vector3d direction(const Vector2d& c) const {
    return (ref + c.x() * e1 + c.y() * e2).normalized();
  }
};

// Rotation by the rotation vector w (axis w / |w|, angle |w|).
inline Quaterniond quat_from_rotvec(const Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-300) return Quaterniond::Identity();
  return Quaterniond(Eigen::AngleAxisd(a, w / a));
}

// Angle between two directions, robust for small angles (rad).
inline double angle_rad(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace boomtab::att
