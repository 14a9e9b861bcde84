// The nested fixed point of the paper: the inner iteration (Eqs. 4-10) finds
// the spacecraft CM and boom directions for a given spin axis; the outer
// iteration moves the spin axis onto the major principal axis (MPA) of the
// inertia tensor (Eqs. 17-26) built from that geometry.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "model/spacecraft.hpp"

namespace boomtab {

enum class BoomMode { Severed, Undeployed };

struct BoomState {
  double fraction = 1.0;  // f_b in [0, 1]
  BoomMode mode = BoomMode::Severed;
};

struct State {
  double fuel = 0.3;             // fill fraction in [0, 1]
  std::vector<BoomState> booms;  // one per boom of the spacecraft
};

State intact_state(const Spacecraft& sc, double fuel);

// The rigid central body for a state: dry body + fuel + undeployed wire at
// the spools (a point mass each).
struct BodyMass {
  double mass = 0;
  Vector3d cm = Vector3d::Zero();
  Matrix3d inertia = Matrix3d::Zero();  // about `cm`
};
BodyMass central_body(const Spacecraft& sc, const State& st);

// Per-boom kept mass properties for the state (BDCS values).
std::vector<BoomMass> boom_masses(const Spacecraft& sc, const State& st);

// Inner iteration result for a given spin axis.
struct InnerResult {
  Vector3d cm = Vector3d::Zero();
  std::vector<Vector3d> boom_dirs;
  int iterations = 0;
  double contraction = 0;  // measured |dC_{n+1}| / |dC_n| (median over the run)
  bool converged = false;
};

struct InnerOptions {
  double tol_m = 1e-14;  // stop when the CM moves less than this
  int max_iterations = 60;
};

// Immutable per-state data: everything that does not depend on the spin axis.
struct Assembly {
  const Spacecraft* sc = nullptr;
  BodyMass body;
  std::vector<BoomMass> booms;
  double total_mass = 0;
};
Assembly assemble(const Spacecraft& sc, const State& st);

// Eqs. 4-10. `warm` (optional) starts from a previous CM instead of the body
// CM (the paper starts from the body CM and the nominal boom directions).
InnerResult inner_iteration(const Assembly& a, const Vector3d& spin, const InnerOptions& opt = {},
                            const Vector3d* warm = nullptr);

// Eqs. 17-26: total inertia about the spacecraft CM.
Matrix3d total_inertia(const Assembly& a, const InnerResult& in);

// Boom inertia in OCS built literally through the BDCS rotation of
// Eqs. 17-21 (the solver uses the equivalent ja b b^T + jt (I - b b^T)).
Matrix3d boom_inertia_ocs_eq21(const BoomMass& bm, const Vector3d& b);

// MPA: unit eigenvector of the largest eigenvalue, sign chosen with z > 0.
struct Principal {
  Vector3d moments;  // descending
  Vector3d mpa;
};
Principal principal(const Matrix3d& J);

enum class Solver { Plain, Aitken, Fast };
const char* solver_name(Solver s);
Solver solver_from_name(const std::string& s);  // throws InputError

struct SolveOptions {
  Solver solver = Solver::Fast;
  double tol_rad = 4.84813681109536e-9;  // 1 milliarcsecond
  int max_outer = 2000;                  // bound on outer iterations
  InnerOptions inner;
};

struct MassProps {
  Vector3d cm = Vector3d::Zero();
  Matrix3d inertia = Matrix3d::Zero();
  Vector3d moments = Vector3d::Zero();
  Vector3d mpa = Vector3d::UnitZ();
  std::vector<Vector3d> boom_dirs;
  double total_mass = 0;
  int outer_iterations = 0;
  int inner_iterations = 0;
  double inner_contraction = 0;   // measured, first outer step
  double error_estimate_rad = 0;  // solver's own estimate of |spin - fixed point|
  bool converged = false;
};

// Raised when a solver does not converge within its bound or breaks down;
// what() names the solver, the state and the reason.
struct ConvergenceError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

MassProps solve(const Spacecraft& sc, const State& st, const SolveOptions& opt = {});

// Jacobian dg/dp of the paper's outer map g: p -> MPA_xy (inner iteration
// converged at every p; p = spin axis x, y) at the solution `fp`: the plain
// iteration's error obeys e_{k+1} = (dg/dp) e_k near the fixed point.
Eigen::Matrix2d outer_map_jacobian(const Spacecraft& sc, const State& st, const MassProps& fp);

// Tilt angles of an MPA direction about reference boom k (0-based).
struct Tilt {
  double phi1_deg, phi2_deg;
};
Tilt tilt_angles(const Spacecraft& sc, const Vector3d& mpa, int ref_boom = 0);
double angle_between(const Vector3d& a, const Vector3d& b);  // rad, robust

// Eq. 16 bound 2^(3/2) m0 d0 / (M R) with the intact booms.
double eq16_factor(const Spacecraft& sc, double fuel);

std::string describe_state(const State& st);

}  // namespace boomtab
