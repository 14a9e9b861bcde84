// Physics invariants of the model (gen/model): boom parts against
// independent quadrature, symmetry and conservation laws, the three outer
// solvers, Table 1.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>

#include "calibrate/calibrate.hpp"
#include "model/sample_states.hpp"
#include "model/solver.hpp"

// cmocka (through bt_test.h) after the C++ headers: its fail() macro would
// clash with iostreams.
#include "bt_test.h"

using namespace boomtab;

static constexpr double kMas = 4.84813681109536e-9;

// ---------------------------------------------------------------- quadrature
// Composite Gauss-Legendre (5 points a panel) on [a, b] with n panels.
template <class F>
static double gl(F f, double a, double b, int n) {
  static const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                              0.9061798459386640};
  static const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                              0.4786286704993665, 0.2369268850561891};
  double s = 0, h = (b - a) / n;
  for (int i = 0; i < n; ++i) {
    const double c = a + (i + 0.5) * h;
    for (int k = 0; k < 5; ++k) s += w[k] * f(c + 0.5 * h * x[k]) * 0.5 * h;
  }
  return s;
}

// Composite Simpson on [a, b] with n (even) intervals: its h^4 error makes
// the refinement visible on the sphere cap, whose moments are quartic and
// quintic in the axial coordinate.
template <class F>
static double simpson(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(a + i * h);
  return s * h / 3;
}

// Mass properties of the kept portion [0, X] by integrating the density of
// each part directly (nested quadrature over the solid), independently of
// the closed forms in boom.cpp.
struct Moments {
  double m = 0, s1 = 0, axial = 0, trans_origin = 0;
};  // trans about the attachment

static Moments integrate_boom(const BoomParts& bp, double X, int n) {
  Moments M;
  for (size_t i = 0; i < bp.parts.size(); ++i) {
    const Part& p = bp.parts[i];
    const double s0 = bp.part_start(i), s1 = std::min(X, s0 + p.length_m);
    if (s1 <= s0) continue;
    if (p.kind == PartKind::Rod) {
      M.m += gl([&](double) { return p.linear_density; }, s0, s1, n);
      M.s1 += gl([&](double s) { return p.linear_density * s; }, s0, s1, n);
      M.trans_origin += gl([&](double s) { return p.linear_density * s * s; }, s0, s1, n);
      continue;
    }
    // Solids of revolution: at axial position s the cross-section is a disk
    // of radius rad(s); integrate over the disk in polar coordinates.
    const double rho = p.kind == PartKind::Cylinder
                           ? p.mass_kg / (M_PI * p.radius_m * p.radius_m * p.length_m)
                           : p.mass_kg / (4.0 / 3.0 * M_PI * std::pow(p.radius_m, 3));
    auto rad = [&](double s) {
      if (p.kind == PartKind::Cylinder) return p.radius_m;
      const double t = s - (s0 + p.radius_m);
      return std::sqrt(std::max(0.0, p.radius_m * p.radius_m - t * t));
    };
    auto disk = [&](double s, int what) {
      const double R = rad(s);
      // integral over r in [0, R], theta in [0, 2 pi) of rho * g * r dr dtheta
      // theta by the trapezoid rule, exact for the trigonometric integrand.
      return gl(
          [&](double r) {
            double acc = 0;
            for (int k = 0; k < 8; ++k) {
              const double y = r * std::cos(2 * M_PI * k / 8);
              double g = 1;
              if (what == 1) g = s;
              if (what == 2) g = r * r;          // axial: distance^2 from the boom axis
              if (what == 3) g = s * s + y * y;  // transverse about the attachment
              acc += rho * g * r * (2 * M_PI / 8);
            }
            return acc;
          },
          0, R, 2);
    };
    M.m += simpson([&](double s) { return disk(s, 0); }, s0, s1, n);
    M.s1 += simpson([&](double s) { return disk(s, 1); }, s0, s1, n);
    M.axial += simpson([&](double s) { return disk(s, 2); }, s0, s1, n);
    M.trans_origin += simpson([&](double s) { return disk(s, 3); }, s0, s1, n);
  }
  return M;
}

static double rel(double a, double b) {
  return std::fabs(a - b) / std::max(std::fabs(b), 1e-300);
}

static void test_boom_parts_against_quadrature(void**) {
  const Spacecraft sc = default_spacecraft();
  const BoomParts& bp = sc.booms[0].parts;
  const double L = bp.length();
  // Cuts in every part, at part boundaries and inside the preamplifier and sphere.
  const double cuts[] = {0.3, 28.5, 57.0, 57.02, 57.071, 58.0, 58.821, 58.83, 58.861, 58.895, L};
  for (double X : cuts) {
    const BoomMass k = bp.kept(X);
    double prev_err = INFINITY;
    for (int n : {8, 32, 128, 512}) {
      const Moments M = integrate_boom(bp, X, n);
      const double cm = M.s1 / M.m;
      const double jt = M.trans_origin - M.m * cm * cm;  // parallel axis back to the boom CM
      const double err = std::max({rel(k.mass, M.m), rel(k.cm, cm), rel(k.jt, jt),
                                   k.ja > 0 ? rel(k.ja, M.axial) : std::fabs(M.axial)});
      if (X == 58.861)
        print_message("sphere cap at its centre, %3d intervals: relative error %.2e\n", n, err);
      if (n == 512) {
        if (!(err < 1e-8)) fail_msg("cut X = %.4f: relative error %.3g", X, err);
      }
      // The quadrature converges towards the closed form as it is refined
      // (or is already at round-off).
      if (!(err <= prev_err * 1.01 || err < 1e-12))
        fail_msg("cut X = %.4f: no convergence (%.3g after %.3g)", X, err, prev_err);
      prev_err = err;
    }
  }
}

static void test_eq21_rotation_matches_closed_form(void**) {
  const Spacecraft sc = default_spacecraft();
  State st = intact_state(sc, 0.3);
  st.booms[1].fraction = 0.4;
  const MassProps mp = solve(sc, st);
  const Assembly a = assemble(sc, st);
  for (size_t i = 0; i < sc.booms.size(); ++i) {
    const Vector3d& b = mp.boom_dirs[i];
    const Matrix3d closed = a.booms[i].ja * b * b.transpose() +
                            a.booms[i].jt * (Matrix3d::Identity() - b * b.transpose());
    const Matrix3d eq21 = boom_inertia_ocs_eq21(a.booms[i], b);
    assert_near((closed - eq21).cwiseAbs().maxCoeff(), 0.0, 1e-9 * std::max(1.0, a.booms[i].jt));
  }
}

static void test_inertia_spd_and_triangle(void**) {
  const Spacecraft sc = default_spacecraft();
  for (const State& st : random_boom_states(sc, 100, 7)) {
    const MassProps mp = solve(sc, st);
    assert_near((mp.inertia - mp.inertia.transpose()).cwiseAbs().maxCoeff(), 0.0, 1e-9);
    const Vector3d ev = mp.moments;
    assert_true(ev[2] > 0);
    assert_true(ev[0] >= ev[1] && ev[1] >= ev[2]);
    assert_true(ev[0] <= ev[1] + ev[2]);
    assert_near(mp.mpa.norm(), 1.0, 1e-14);
    assert_true(mp.mpa.z() > 0);
    // The spin axis is the MPA: J m = lambda_max m.
    assert_near((mp.inertia * mp.mpa - ev[0] * mp.mpa).norm() / ev[0], 0.0, 5 * kMas);
    // Booms are radial: perpendicular to the spin axis.
    for (const Vector3d& b : mp.boom_dirs) assert_near(b.dot(mp.mpa), 0.0, 5 * kMas);
  }
}

static void test_mass_conservation_between_modes(void**) {
  const Spacecraft sc = default_spacecraft();
  const double intact = assemble(sc, intact_state(sc, 0.5)).total_mass;
  for (double f : {0.0, 0.3, 0.97, 0.9995}) {
    State sev = intact_state(sc, 0.5), und = sev;
    sev.booms[2].fraction = und.booms[2].fraction = f;
    und.booms[2].mode = BoomMode::Undeployed;
    const Assembly as = assemble(sc, sev), au = assemble(sc, und);
    assert_near(au.total_mass, intact, 1e-12 * intact);
    const BoomParts& bp = sc.booms[2].parts;
    const double lost = bp.total_mass() - bp.kept(f * bp.length()).mass;
    assert_near(as.total_mass, intact - lost, 1e-12 * intact);
    // Same deployed boom in both modes; the difference is at the spool.
    assert_near(as.booms[2].mass, au.booms[2].mass, 0.0);
    assert_near(au.body.mass - as.body.mass, lost, 1e-12);
  }
}

static Matrix3d rot(const Vector3d& axis, double ang) {
  return Eigen::AngleAxisd(ang, axis.normalized()).toRotationMatrix();
}

static Spacecraft rotated(Spacecraft sc, const Matrix3d& R) {
  sc.dry_cm_m = R * sc.dry_cm_m;
  sc.dry_inertia = R * sc.dry_inertia * R.transpose();
  for (Tank& t : sc.tanks) t.position_m = R * t.position_m;
  for (Boom& b : sc.booms) {
    b.attachment_m = R * b.attachment_m;
    b.spool_m = R * b.spool_m;
  }
  return sc;
}

static void test_rotation_covariance(void**) {
  const Spacecraft sc = default_spacecraft();
  State st = intact_state(sc, 0.3);
  st.booms[0].fraction = 0.6;
  st.booms[3].fraction = 0.2;
  st.booms[3].mode = BoomMode::Undeployed;
  SolveOptions o;
  o.tol_rad = 1e-12;
  const MassProps a = solve(sc, st, o);
  const std::vector<Matrix3d> rots = {rot(Vector3d::UnitZ(), 0.7),
                                      rot(Vector3d(1, 2, 0), 0.03) * rot(Vector3d::UnitZ(), -2.0)};
  for (const Matrix3d& R : rots) {
    const MassProps b = solve(rotated(sc, R), st, o);
    assert_near(angle_between(b.mpa, R * a.mpa), 0.0, 1e-10);
    assert_near((b.cm - R * a.cm).norm(), 0.0, 1e-11);
    assert_near((b.inertia - R * a.inertia * R.transpose()).cwiseAbs().maxCoeff(), 0.0, 1e-7);
  }
}

// An axially symmetric spacecraft: body CM on Z, Jxx = Jyy, four booms 90
// degrees apart, tanks symmetric.
static Spacecraft symmetric_spacecraft() {
  Spacecraft sc = default_spacecraft();
  sc.dry_cm_m = Vector3d(0, 0, 0.6);
  sc.dry_inertia = Eigen::Vector3d(1600, 1600, 1900).asDiagonal();
  const double R = 1.597, H = 1.051;
  const Vector3d A[4] = {{R, 0, H}, {-R, 0, H}, {0, R, H}, {0, -R, H}};
  for (int i = 0; i < 4; ++i) {
    sc.booms[i].attachment_m = A[i];
    sc.booms[i].spool_m = 0.85 * A[i];
    sc.booms[i].spool_m.z() = H;
  }
  for (int k = 0; k < 4; ++k) {
    const double a = k * M_PI / 2;
    sc.tanks[k].position_m = Vector3d(0.8 * std::cos(a), 0.8 * std::sin(a), 0.55);
  }
  return sc;
}

static void test_axisymmetric_intact_gives_z(void**) {
  const Spacecraft sc = symmetric_spacecraft();
  for (Solver s : {Solver::Plain, Solver::Aitken, Solver::Fast}) {
    SolveOptions o;
    o.solver = s;
    const MassProps mp = solve(sc, intact_state(sc, 0.7), o);
    assert_near(mp.mpa.x(), 0.0, 1e-15);
    assert_near(mp.mpa.y(), 0.0, 1e-15);
    assert_near(mp.cm.x(), 0.0, 1e-15);
    assert_near(mp.cm.y(), 0.0, 1e-15);
  }
}

static void test_mirror_symmetry(void**) {
  // Symmetric about the XZ plane: severing the +Y boom and the -Y boom
  // give mirrored MPAs; severing the +X boom tilts only in XZ.
  Spacecraft sc = symmetric_spacecraft();
  sc.dry_cm_m = Vector3d(0.005, 0, 0.6);
  sc.dry_inertia(0, 2) = sc.dry_inertia(2, 0) = 3.0;  // products that keep the XZ mirror
  SolveOptions o;
  o.tol_rad = 1e-12;
  for (double f : {0.0, 0.5, 0.99}) {
    State a = intact_state(sc, 0.3), b = a, c = a;
    a.booms[2].fraction = f;  // +Y
    b.booms[3].fraction = f;  // -Y
    c.booms[0].fraction = f;  // +X
    const MassProps ma = solve(sc, a, o), mb = solve(sc, b, o), mc = solve(sc, c, o);
    assert_near(ma.mpa.x(), mb.mpa.x(), 1e-12);
    assert_near(ma.mpa.y(), -mb.mpa.y(), 1e-12);
    assert_true(std::fabs(ma.mpa.y()) > 1e-4);
    assert_near(mc.mpa.y(), 0.0, 1e-14);
  }
}

static MassProps reference(const Spacecraft& sc, const State& st) {
  SolveOptions o;
  o.tol_rad = 1e-12;
  return solve(sc, st, o);
}

static void test_solvers_agree_and_iteration_bounds(void**) {
  const Spacecraft sc = default_spacecraft();
  std::vector<State> states;
  for (const Table1Row& r : paper_table1()) {
    State st = intact_state(sc, kTable1Fuel);
    st.booms[0].fraction = r.f;
    states.push_back(st);
  }
  for (const State& st : random_boom_states(sc, 40, 11)) states.push_back(st);
  long inner[3] = {0, 0, 0};
  double worst_fast = 0;
  std::vector<double> ratio_plain, ratio_aitken;
  int aitken_failures = 0;
  for (const State& st : states) {
    const MassProps ref = reference(sc, st);
    MassProps mp[3];
    bool aitken_failed = false;
    for (int s = 0; s < 3; ++s) {
      SolveOptions o;
      o.solver = (Solver)s;
      try {
        mp[s] = solve(sc, st, o);
      } catch (const ConvergenceError& e) {
        // The paper's extrapolation breaks down on some states (README:
        // "Where the paper's accelerated method fails"); it must fail
        // cleanly, naming the state. Ours and plain must not fail.
        if ((Solver)s != Solver::Aitken) fail_msg("%s", e.what());
        assert_non_null(std::strstr(e.what(), "booms ["));
        aitken_failed = true;
        ++aitken_failures;
      }
    }
    if (aitken_failed) continue;
    for (int s = 0; s < 3; ++s) inner[s] += mp[s].inner_iterations;
    // Ours stops on its estimate of the true error: within 1 mas of the
    // exact fixed point. The others stop on the step, which may leave more.
    const double ef = angle_between(mp[2].mpa, ref.mpa);
    worst_fast = std::max(worst_fast, ef);
    assert_true(ef < kMas);
    assert_true(angle_between(mp[0].mpa, ref.mpa) < 50 * kMas);
    assert_true(angle_between(mp[1].mpa, ref.mpa) < 50 * kMas);
    ratio_plain.push_back((double)mp[2].inner_iterations / mp[0].inner_iterations);
    ratio_aitken.push_back((double)mp[2].inner_iterations / mp[1].inner_iterations);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double worst_p = *std::max_element(ratio_plain.begin(), ratio_plain.end());
  const double worst_a = *std::max_element(ratio_aitken.begin(), ratio_aitken.end());
  print_message(
      "fast/plain inner-iteration ratio: median %.3f, worst %.3f; fast/aitken: median %.3f, worst "
      "%.3f\n",
      median(ratio_plain), worst_p, median(ratio_aitken), worst_a);
  // Goal: at most 1/10 of plain and 1/2 of aitken on every state
  // (tests/gen/test_solvers.cpp names the state that misses it).
  assert_true(worst_p <= 0.1);
  assert_true(worst_a <= 0.5);
  print_message(
      "inner iterations over %zu states (aitken failed on %d): plain %ld, aitken %ld, fast %ld; "
      "worst fast error %.3g mas\n",
      states.size(), aitken_failures, inner[0], inner[1], inner[2], worst_fast / kMas);
  assert_true(10 * inner[2] <= inner[0]);
  assert_true(2 * inner[2] <= inner[1]);
}

static void test_inner_iteration_converges_fast(void**) {
  const Spacecraft sc = default_spacecraft();
  State st = intact_state(sc, 0.3);
  st.booms[0].fraction = 0.0;
  const Assembly a = assemble(sc, st);
  const InnerResult r = inner_iteration(a, Vector3d(0.01, -0.02, 1).normalized());
  assert_true(r.converged);
  // The paper: machine precision in 9-10 iterations, contraction ~0.03 (Eq. 16).
  assert_in_range(r.iterations, 5, 12);
  const double bound = eq16_factor(sc, 0.3);
  assert_near(bound, 0.03, 0.005);
  assert_true(r.contraction > 0 && r.contraction <= bound);
}

static void test_nonconvergence_is_an_error(void**) {
  const Spacecraft sc = default_spacecraft();
  State st = intact_state(sc, 0.3);
  st.booms[0].fraction = 0.5;
  for (Solver s : {Solver::Plain, Solver::Aitken, Solver::Fast}) {
    SolveOptions o;
    o.solver = s;
    o.max_outer = 3;
    bool thrown = false;
    try {
      solve(sc, st, o);
    } catch (const ConvergenceError& e) {
      thrown = std::string(e.what()).find("booms [0.5,1,1,1]") != std::string::npos;
    }
    assert_true(thrown);
  }
}

static void test_table1_within_target(void**) {
  const auto phi = table1_model(default_spacecraft());
  const auto& t = paper_table1();
  double worst = 0;
  for (size_t i = 0; i < t.size(); ++i) {
    worst = std::max(
        {worst, std::fabs(phi[i][0] - t[i].phi1_deg), std::fabs(phi[i][1] - t[i].phi2_deg)});
    assert_near(phi[i][0], t[i].phi1_deg, 0.002);
    assert_near(phi[i][1], t[i].phi2_deg, 0.002);
  }
  print_message("Table 1: worst |model - paper| = %.5f deg\n", worst);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_boom_parts_against_quadrature),
      cmocka_unit_test(test_eq21_rotation_matches_closed_form),
      cmocka_unit_test(test_inertia_spd_and_triangle),
      cmocka_unit_test(test_mass_conservation_between_modes),
      cmocka_unit_test(test_rotation_covariance),
      cmocka_unit_test(test_axisymmetric_intact_gives_z),
      cmocka_unit_test(test_mirror_symmetry),
      cmocka_unit_test(test_solvers_agree_and_iteration_bounds),
      cmocka_unit_test(test_inner_iteration_converges_fast),
      cmocka_unit_test(test_nonconvergence_is_an_error),
      cmocka_unit_test(test_table1_within_target),
  };
  return cmocka_run_group_tests_name("model", tests, NULL, NULL);
}
