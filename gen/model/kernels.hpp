// The model's arithmetic (Eqs. 4, 8-10 and 21-26) templated on the scalar,
// so the same code runs in double (the iterations) and in ceres::Jet
// (forward-mode derivatives for the fast solver). solver.cpp instantiates it
// with double; keep the expression order there and here identical, since
// the plain and aitken solvers must reproduce the paper's iteration exactly.
#pragma once
#include <Eigen/Dense>
#include <string>

#include "model/solver.hpp"

namespace boomtab::kernels {

template <class T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <class T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

constexpr int kMaxBooms = 8;  // the spacecraft reader's bound

template <class T>
using Dirs = Vec3<T>[kMaxBooms];

// Eqs. 8-10: unit boom directions for spin axis `w` and spacecraft CM `c`.
template <class T>
void boom_directions(const Assembly& a, const Vec3<T>& w, const Vec3<T>& c, Vec3<T>* dirs) {
  const Mat3<T> P = Mat3<T>::Identity() - w * w.transpose();  // Eq. 10
  for (size_t i = 0; i < a.sc->booms.size(); ++i) {
    const Vec3<T> pd = P * (a.sc->booms[i].attachment_m.cast<T>() - c);
    const T len = pd.norm();
    if (!(len > 1e-9))
      throw ConvergenceError("inner iteration: spin axis passes through the attachment of boom " +
                             std::to_string(i + 1));
    dirs[i] = pd / len;
  }
}

// Eq. 4 with Eq. 5: the spacecraft CM implied by the boom directions.
template <class T>
Vec3<T> cm_from_directions(const Assembly& a, const Vec3<T>* dirs) {
  Vec3<T> s1 = (a.body.mass * a.body.cm).cast<T>();
  for (size_t i = 0; i < a.sc->booms.size(); ++i)
    s1 += a.booms[i].mass * (a.sc->booms[i].attachment_m.cast<T>() + a.booms[i].cm * dirs[i]);
  return s1 / a.total_mass;
}

// Parallel-axis term of Eq. 22: m (r^2 I - r r^T).
template <class T>
Mat3<T> shift(double m, const Vec3<T>& r) {
  return m * (r.squaredNorm() * Mat3<T>::Identity() - r * r.transpose());
}

// Eqs. 21-26: total inertia about the spacecraft CM `c`.
template <class T>
Mat3<T> total_inertia(const Assembly& a, const Vec3<T>& c, const Vec3<T>* dirs) {
  Mat3<T> J =
      a.body.inertia.cast<T>() + shift<T>(a.body.mass, a.body.cm.cast<T>() - c);  // Eq. 26, body
  for (size_t i = 0; i < a.sc->booms.size(); ++i) {
    const BoomMass& bm = a.booms[i];
    if (bm.mass <= 0) continue;
    const Vec3<T>& b = dirs[i];
    // Eq. 21 in closed form: A diag(ja, jt, jt) A^T = ja b b^T + jt (I - b b^T).
    const Mat3<T> bbT = b * b.transpose();
    J += bm.ja * bbT + bm.jt * (Mat3<T>::Identity() - bbT);
    J += shift<T>(bm.mass, a.sc->booms[i].attachment_m.cast<T>() + bm.cm * b - c);
  }
  return J;
}

}  // namespace boomtab::kernels
