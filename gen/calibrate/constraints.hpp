// Every constraint the paper publishes on the MMS body (paper.hpp), evaluated
// on a spacecraft by solving the model: Table 1, the severed-boom tilt and CM
// at any fuel, the intact coning, the central-body CM offset, the Eq. 16
// factor and the plain outer iteration count.  A typed result and its text
// writer; the calibration (calibrate.hpp) fits to these and the tests check
// the shipped body against them.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "calibrate/paper.hpp"

namespace boomtab {

// One published constraint: its value on the spacecraft, the target
// interval [lo, hi] (an infinite end is open) and where the value was taken.
struct ConstraintCheck {
  std::string name;   // e.g. "severed boom: change of MPA direction, max"
  std::string where;  // the state the value comes from, e.g. "boom 3, fuel 0.00"
  std::string unit;
  double value = 0, lo = 0, hi = 0;
  bool met() const { return value >= lo && value <= hi; }
};

// Worst state of the single-boom sweep "every boom at f = 0, every fuel".
struct SeveredWorst {
  double tilt_deg = 0;  // max over booms and fuels of angle(MPA, intact MPA)
  int tilt_boom = 0;    // 0-based
  double tilt_fuel = 0;
  double cm_m = 0;  // max distance of the spacecraft CM from Z
  int cm_boom = 0;
  double cm_fuel = 0;
  std::vector<double> boom_tilt_deg, boom_tilt_fuel;  // per boom: its max over fuel, and where
};

// The fuels every "any fuel in [0, 1]" constraint is checked at:
// n + 1 evenly spaced fill fractions 0, 1/n, ..., 1.
std::vector<double> fuel_grid(int n);

// Each boom completely severed (or undeployed) at every fuel of the grid.
SeveredWorst severed_worst(const Spacecraft& sc, BoomMode mode, const std::vector<double>& fuels);

// Intact coning: angle between the MPA and Z_OCS, deg.
double intact_coning_deg(const Spacecraft& sc, double fuel);
// Distance of the central body's CM (dry body + fuel) from Z_OCS, m.
double body_cm_offset_m(const Spacecraft& sc, double fuel);
// Plain outer iterations (the paper's Fig. 5, stop on a 1-mas step) for the
// Table-1 states with a severed boom (f_b < 1).
std::vector<int> plain_iterations_table1(const Spacecraft& sc);
// Model phi1/phi2 for the Table-1 rows of a spacecraft (solved to 1e-12 rad).
std::vector<std::array<double, 2>> table1_model(const Spacecraft& sc);

// Why the tilts come out as they do (explanatory, not constraints).  The
// wire booms stay in the spin plane whatever the tilt, so only the central
// body (dry + fuel) resists a tilt of the MPA; its resistance towards boom
// k is Jzz - J_kk of the body about the spacecraft CM, J_kk its moment about
// the horizontal axis through boom k's attachment.  A severed boom tilts
// the MPA by about (boom products) / margin.  Per boom, kg m^2.
std::vector<double> body_tilt_margins(const Spacecraft& sc, double fuel);
// One intact boom's moment about the spin axis through the OCS origin,
// J_t + m (R + d)^2 (R: the attachment's distance from Z, d: the boom CM).
// The booms turn with the spin axis, so their moment only slows the plain
// iteration: its mode towards boom k's axis contracts by about
// (moment of the intact booms on the other axis) / (that + margin_k).
double boom_spin_moment(const Spacecraft& sc, int boom);
// The plain iteration's contraction: largest |eigenvalue| of the outer
// map's Jacobian at the solution (steps ~ log(tol / e0) / log(rho)).
double outer_contraction(const Spacecraft& sc, const State& st);

struct ConstraintReport {
  std::vector<std::array<double, 2>> table1_phi_deg;  // per Table-1 row
  double table1_max_abs_deg = 0, table1_rms_deg = 0;
  std::vector<SeveredWorst> lost;     // one boom lost: severed, then undeployed
  std::vector<int> plain_iterations;  // per severed Table-1 row
  std::vector<double> plain_rho;      // outer_contraction, per severed Table-1 row
  // Intact coning over the fuel grid (held only at the Table-1 fuel).
  double coning_min_deg = 0, coning_min_fuel = 0, coning_max_deg = 0, coning_max_fuel = 0;
  double boom_moment_kgm2 = 0;               // one intact boom's moment about the spin axis
  std::vector<double> margin_fuels;          // fuels of `margins`
  std::vector<std::vector<double>> margins;  // body_tilt_margins at each of margin_fuels
  std::vector<ConstraintCheck> checks;
  bool all_met() const;
};
// `fuels_n`: the "any fuel" constraints are checked at fuel_grid(fuels_n).
ConstraintReport evaluate_constraints(const Spacecraft& sc, int fuels_n = 100);
std::string constraint_report_text(const ConstraintReport& r);

}  // namespace boomtab
