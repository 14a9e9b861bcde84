// The shipped default body (tables/mms-like.json) against everything the
// paper publishes, checked by solving the model here, with the published
// targets of gen/calibrate/paper.hpp; and `boomtab calibrate` reproducing
// the shipped body.
#include <algorithm>
#include <cmath>
#include <vector>

#include "calibrate/calibrate.hpp"
#include "model/solver.hpp"

#include "bt_test.h"

using namespace boomtab;

static constexpr double kDeg = 180.0 / M_PI;

static SolveOptions tight() {
  SolveOptions o;
  o.tol_rad = 1e-12;
  return o;
}

// "Any fuel": a grid of 41 fuels (step 0.025), none but 0, 0.5 and 1 on the
// calibration's own grids (0.1 steps in the fit, 0.01 in its report).
static std::vector<double> fuels() {
  std::vector<double> v;
  for (int k = 0; k <= 40; ++k) v.push_back(k / 40.0);
  return v;
}

static void test_table1(void**) {
  const Spacecraft sc = default_spacecraft();
  double worst = 0;
  for (const Table1Row& row : paper_table1()) {
    State st = intact_state(sc, kTable1Fuel);
    st.booms[0].fraction = row.f;
    const Tilt t = tilt_angles(sc, solve(sc, st, tight()).mpa, 0);
    worst = std::max(
        {worst, std::fabs(t.phi1_deg - row.phi1_deg), std::fabs(t.phi2_deg - row.phi2_deg)});
  }
  print_message("Table 1: max |model - paper| = %.5f deg (target 0.002)\n", worst);
  assert_true(worst <= 0.002);
}

// Each boom completely severed, then undeployed, at every fuel: the change
// of MPA direction below 2 deg and the CM within a few cm of Z.
static void test_one_boom_lost_any_fuel(void**) {
  const Spacecraft sc = default_spacecraft();
  for (BoomMode mode : {BoomMode::Severed, BoomMode::Undeployed}) {
    double tilt = 0, cm = 0;
    for (double fuel : fuels()) {
      const Vector3d intact = solve(sc, intact_state(sc, fuel), tight()).mpa;
      for (size_t k = 0; k < sc.booms.size(); ++k) {
        State st = intact_state(sc, fuel);
        st.booms[k] = {0.0, mode};
        const MassProps mp = solve(sc, st, tight());
        tilt = std::max(tilt, angle_between(mp.mpa, intact) * kDeg);
        cm = std::max(cm, std::hypot(mp.cm.x(), mp.cm.y()));
      }
    }
    print_message("%s: max tilt %.4f deg, max CM from Z %.4f m\n",
                  mode == BoomMode::Severed ? "severed" : "undeployed", tilt, cm);
    assert_true(tilt < paper::kSeveredTiltMaxDeg);
    assert_true(cm < paper::kSeveredCmFromZMaxM);
  }
}

static void test_body_coning_eq16(void**) {
  const Spacecraft sc = default_spacecraft();
  for (double fuel : fuels()) {
    // Central body: dry body and fuel, its CM computed here from the parts.
    Vector3d s = sc.dry_mass_kg * sc.dry_cm_m;
    double m = sc.dry_mass_kg;
    for (const Tank& t : sc.tanks)
      s += fuel * t.capacity_kg * t.position_m, m += fuel * t.capacity_kg;
    const double off = std::hypot(s.x() / m, s.y() / m);
    assert_true(off >= paper::kBodyCmOffsetMinM && off <= paper::kBodyCmOffsetMaxM);
  }
  const double coning =
      angle_between(solve(sc, intact_state(sc, kTable1Fuel), tight()).mpa, Vector3d::UnitZ()) *
      kDeg;
  print_message("intact coning at fuel 0.3: %.4f deg\n", coning);
  assert_true(coning >= paper::kConingMinDeg && coning <= paper::kConingMaxDeg);
  // Eq. 16 from its definition: 2^(3/2) m0 d0 / (M R), intact booms.
  const Assembly a = assemble(sc, intact_state(sc, kTable1Fuel));
  const BoomMass b = sc.booms[0].parts.kept(sc.booms[0].parts.length());
  const double R = std::hypot(sc.booms[0].attachment_m.x(), sc.booms[0].attachment_m.y());
  const double eq16 = std::pow(2.0, 1.5) * b.mass * b.cm / (a.total_mass * R);
  print_message("Eq. 16 factor at fuel 0.3: %.4f\n", eq16);
  assert_near(eq16, paper::kEq16Factor, paper::kEq16HalfWidth);
}

// The paper's plain iteration needs more than 100 steps on the Table-1
// states with a severed boom; the fit's smooth prediction of that count is
// the count to within a step.
static void test_plain_iterations(void**) {
  const Spacecraft sc = default_spacecraft();
  SolveOptions o;
  o.solver = Solver::Plain;
  for (const State& st : table1_states(sc)) {
    const int n = solve(sc, st, o).outer_iterations;
    const double pred = predicted_plain_iterations(sc, st);
    print_message("f_b %.2f: plain %d iterations (predicted %.2f)\n", st.booms[0].fraction, n,
                  pred);
    assert_near(n, std::ceil(pred), 1.0);
    if (st.booms[0].fraction < 1) assert_true(n > paper::kPlainIterationsMin);
  }
}

// The calibration's own report agrees: every constraint met.
static void test_report_all_met(void**) {
  const ConstraintReport r = evaluate_constraints(default_spacecraft());
  for (const ConstraintCheck& c : r.checks)
    if (!c.met())
      fail_msg("%s = %g (%s) outside [%g, %g]", c.name.c_str(), c.value, c.where.c_str(), c.lo,
               c.hi);
  assert_true(r.all_met());
}

// `boomtab calibrate` from its fixed start reproduces the shipped body.
// Tolerance 0.005 sigma per normalised parameter: the fit stops where the
// cost falls by less than 1e-7 a step, and its flat directions (e.g. dry CM
// height against tank height) then still move by up to ~1e-3 sigma when it
// is restarted from its own result; what the body is for (the Table-1
// angles, the worst tilt) must agree to 1e-4 deg.
static void test_calibration_reproduces_shipped(void**) {
  const CalibrationResult r = calibrate_default_body();
  const Spacecraft d = default_spacecraft();
  const std::vector<double> u = body_params(r.sc), v = body_params(d);
  print_message("calibrate: %d Ceres iterations, %.1f s\n", r.ceres_iterations, r.seconds);
  for (int i = 0; i < kBodyParamCount; ++i) {
    print_message("  %-30s fitted %+.6f shipped %+.6f sigma\n", calibration_priors()[i].name, u[i],
                  v[i]);
    assert_near(u[i], v[i], 0.005);
  }
  const ConstraintReport s = evaluate_constraints(d, 20);
  const ConstraintReport& f = r.constraints;
  for (size_t i = 0; i < s.table1_phi_deg.size(); ++i)
    for (int c = 0; c < 2; ++c) assert_near(f.table1_phi_deg[i][c], s.table1_phi_deg[i][c], 1e-4);
  assert_true(r.ceres_converged);
  assert_true(f.all_met());
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_table1),
      cmocka_unit_test(test_one_boom_lost_any_fuel),
      cmocka_unit_test(test_body_coning_eq16),
      cmocka_unit_test(test_plain_iterations),
      cmocka_unit_test(test_report_all_met),
      cmocka_unit_test(test_calibration_reproduces_shipped),
  };
  return cmocka_run_group_tests_name("calibration", tests, NULL, NULL);
}
