#include "model/solver.hpp"

#include "model/kernels.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace boomtab {

namespace {
// Parallel-axis term of Eq. 22: m (r^2 I - r r^T).
Matrix3d shift(double m, const Vector3d& r) {
  return m * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose());
}
}  // namespace

State intact_state(const Spacecraft& sc, double fuel) {
  State st;
  st.fuel = fuel;
  st.booms.assign(sc.booms.size(), BoomState{});
  return st;
}

std::string describe_state(const State& st) {
  std::ostringstream os;
  os.precision(6);
  os << "fuel " << st.fuel << ", booms [";
  for (size_t i = 0; i < st.booms.size(); ++i) {
    os << (i ? "," : "") << st.booms[i].fraction;
    if (st.booms[i].mode == BoomMode::Undeployed && st.booms[i].fraction < 1) os << "u";
  }
  os << "]";
  return os.str();
}

static void check_state(const Spacecraft& sc, const State& st) {
  if (!(st.fuel >= 0 && st.fuel <= 1))
    throw InputError("state: fuel fill fraction must be in [0, 1] (got " + std::to_string(st.fuel) +
                     ")");
  if (st.booms.size() != sc.booms.size())
    throw InputError("state: " + std::to_string(st.booms.size()) +
                     " boom fractions given, the spacecraft has " +
                     std::to_string(sc.booms.size()) + " booms");
  for (size_t i = 0; i < st.booms.size(); ++i)
    if (!(st.booms[i].fraction >= 0 && st.booms[i].fraction <= 1))
      throw InputError("state: boom " + std::to_string(i + 1) +
                       " fraction must be in [0, 1] (got " + std::to_string(st.booms[i].fraction) +
                       ")");
}

std::vector<BoomMass> boom_masses(const Spacecraft& sc, const State& st) {
  std::vector<BoomMass> out;
  for (size_t i = 0; i < sc.booms.size(); ++i) {
    const BoomParts& bp = sc.booms[i].parts;
    out.push_back(bp.kept(st.booms[i].fraction * bp.length(), sc.hardware_cut));
  }
  return out;
}

BodyMass central_body(const Spacecraft& sc, const State& st) {
  struct Piece {
    double m;
    Vector3d c;
    Matrix3d J;
  };
  std::vector<Piece> pcs;
  pcs.push_back({sc.dry_mass_kg, sc.dry_cm_m, sc.dry_inertia});
  for (const Tank& t : sc.tanks) {
    const double m = t.capacity_kg * st.fuel;
    if (m <= 0) continue;
    pcs.push_back({m, t.position_m, 0.4 * m * t.radius_m * t.radius_m * Matrix3d::Identity()});
  }
  // Undeployed wire: the mass missing from the kept portion sits at the
  // spool as a point mass, part of the rigid body (formats README sec. 2).
  for (size_t i = 0; i < sc.booms.size(); ++i) {
    if (st.booms[i].mode != BoomMode::Undeployed) continue;
    const BoomParts& bp = sc.booms[i].parts;
    const double missing =
        bp.total_mass() - bp.kept(st.booms[i].fraction * bp.length(), sc.hardware_cut).mass;
    if (missing > 0) pcs.push_back({missing, sc.booms[i].spool_m, Matrix3d::Zero()});
  }
  BodyMass b;
  Vector3d s1 = Vector3d::Zero();
  for (const Piece& p : pcs) {
    b.mass += p.m;
    s1 += p.m * p.c;
  }
  b.cm = s1 / b.mass;
  for (const Piece& p : pcs) b.inertia += p.J + shift(p.m, p.c - b.cm);
  return b;
}

Assembly assemble(const Spacecraft& sc, const State& st) {
  check_state(sc, st);
  Assembly a;
  a.sc = &sc;
  a.body = central_body(sc, st);
  a.booms = boom_masses(sc, st);
  a.total_mass = a.body.mass;
  for (const BoomMass& b : a.booms) a.total_mass += b.mass;
  return a;
}

InnerResult inner_iteration(const Assembly& a, const Vector3d& spin, const InnerOptions& opt,
                            const Vector3d* warm) {
  const size_t n = a.sc->booms.size();
  InnerResult r;
  Vector3d C = warm ? *warm : a.body.cm;
  kernels::Dirs<double> dirs;
  double prev = 0;
  std::vector<double> ratios;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    kernels::boom_directions(a, spin, C, dirs);                // Eqs. 8-9
    const Vector3d Cn = kernels::cm_from_directions(a, dirs);  // Eq. 4 with Eq. 5
    const double step = (Cn - C).norm();
    C = Cn;
    r.iterations = it;
    if (prev > 1e-12 && step > 1e-13) ratios.push_back(step / prev);
    prev = step;
    if (step <= opt.tol_m) {
      r.converged = true;
      break;
    }
  }
  kernels::boom_directions(a, spin, C, dirs);
  r.boom_dirs.assign(dirs, dirs + n);
  r.cm = C;
  if (!ratios.empty()) {
    std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
    r.contraction = ratios[ratios.size() / 2];
  }
  return r;
}

Matrix3d total_inertia(const Assembly& a, const InnerResult& in) {
  return kernels::total_inertia<double>(a, in.cm, in.boom_dirs.data());
}

Matrix3d boom_inertia_ocs_eq21(const BoomMass& bm, const Vector3d& b) {
  const double th1 = std::atan2(b.y(), b.x());                      // Eq. 17
  const double th2 = std::atan2(-b.z(), std::hypot(b.x(), b.y()));  // Eq. 18
  Matrix3d R2, R1;                                                  // Eq. 19
  R2 << std::cos(th2), 0, -std::sin(th2), 0, 1, 0, std::sin(th2), 0, std::cos(th2);
  R1 << std::cos(th1), std::sin(th1), 0, -std::sin(th1), std::cos(th1), 0, 0, 0, 1;
  const Matrix3d A = (R2 * R1).transpose();  // Eq. 20
  const Matrix3d Jb = Eigen::Vector3d(bm.ja, bm.jt, bm.jt).asDiagonal();
  return A * Jb * A.transpose();  // Eq. 21
}

Principal principal(const Matrix3d& J) {
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(J);
  Principal p;
  p.moments = es.eigenvalues().reverse();
  p.mpa = es.eigenvectors().col(2);
  if (p.mpa.z() < 0) p.mpa = -p.mpa;
  return p;
}

double angle_between(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

Tilt tilt_angles(const Spacecraft& sc, const Vector3d& m, int ref) {
  if (ref < 0 || ref >= (int)sc.booms.size())
    throw InputError("reference boom " + std::to_string(ref + 1) + " does not exist");
  const Vector3d& A = sc.booms[ref].attachment_m;
  const Vector3d u = Vector3d(A.x(), A.y(), 0).normalized();
  const Vector3d v = Vector3d::UnitZ().cross(u);
  const double rad = 180.0 / M_PI;
  return {std::atan2(m.dot(u), m.z()) * rad, std::atan2(m.dot(v), m.z()) * rad};
}

double eq16_factor(const Spacecraft& sc, double fuel) {
  const Assembly a = assemble(sc, intact_state(sc, fuel));
  double md = 0, R = 0;
  for (size_t i = 0; i < sc.booms.size(); ++i) {
    md = std::max(md, a.booms[i].mass * a.booms[i].cm);
    R += std::hypot(sc.booms[i].attachment_m.x(), sc.booms[i].attachment_m.y());
  }
  R /= sc.booms.size();
  return std::pow(2.0, 1.5) * md / (a.total_mass * R);
}

const char* solver_name(Solver s) {
  switch (s) {
    case Solver::Plain:
      return "plain";
    case Solver::Aitken:
      return "aitken";
    case Solver::Fast:
      return "fast";
  }
  return "?";
}

Solver solver_from_name(const std::string& s) {
  if (s == "plain") return Solver::Plain;
  if (s == "aitken") return Solver::Aitken;
  if (s == "fast") return Solver::Fast;
  throw InputError("--solver: must be plain, aitken or fast (got \"" + s + "\")");
}

}  // namespace boomtab
