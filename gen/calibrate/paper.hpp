// What the paper (../shared/seed/) publishes about MMS, in one place: the
// boom hardware and attachments (Eqs. 6-7 and the Spacecraft Model section),
// Table 1 and the statements about the central body, the severed-boom tilt,
// the inner and the outer iteration.  These are the only MMS constants in the
// generator; the calibration (calibrate.hpp) fits the unpublished central
// body to them and writes tables/mms-like.json, which every other part of
// the tool reads.
#pragma once
#include <vector>

#include "model/solver.hpp"

namespace boomtab {

struct Table1Row {
  double f, phi1_deg, phi2_deg;
};
// The paper's Table 1 (boom 1, fill fraction 0.3).
const std::vector<Table1Row>& paper_table1();
constexpr double kTable1Fuel = 0.3;
// Table 1 prints three decimals: half the last digit is its resolution.
constexpr double kTable1ResolutionDeg = 0.0005;

// The paper's statements about MMS other than Table 1, as numbers (section
// and wording in the comments; docs/calibration.md quotes them).
namespace paper {
// Proof of Convergence: "even with a completely severed boom, the change in
// coning angle is found to be less than 2 deg, and the CM remains within a
// few centimeters of the Z-axis".  "A few" is read as less than 5 cm.
constexpr double kSeveredTiltMaxDeg = 2.0;
constexpr double kSeveredCmFromZMaxM = 0.05;
// Solution for Consistent CM: "coning angles on the four MMS observatories
// currently range from 0.02 to 0.2 deg, and the spacecraft central body CMs
// are offset from the Z_OCS axis by 4 to 8 millimeters".
constexpr double kConingMinDeg = 0.02, kConingMaxDeg = 0.2;
constexpr double kBodyCmOffsetMinM = 0.004, kBodyCmOffsetMaxM = 0.008;
// Eq. 16: "for the MMS spacecraft, this expression has a value of
// approximately 0.03"; one significant digit, so [0.025, 0.035].
constexpr double kEq16Factor = 0.03, kEq16HalfWidth = 0.005;
// Accelerated Series Convergence: the straightforward iteration "typically
// requires more than 100 iterations to converge to milli-arcsecond
// precision".
constexpr int kPlainIterationsMin = 100;
// Not in the paper (public mission figures): MMS launched at about 1360 kg
// with about 410 kg of fuel in four tanks.
constexpr double kLaunchMassKg = 1360, kFuelMassKg = 410;
}  // namespace paper

// The Table-1 cases: boom 1 at the paper's fractions, fill 0.3.
std::vector<State> table1_states(const Spacecraft& sc);

// Boom attachments of the paper: Z30 * [±R,0,H], [0,±R,H], Z30 = Mz(-30 deg).
std::vector<Vector3d> mms_attachments(double R = 1.597, double H = 1.051);

// The fixed part of the default spacecraft: the paper's booms (Eqs. 6-7 and
// the hardware of the Spacecraft Model section), four tanks and the dry mass.
Spacecraft mms_like_skeleton();

}  // namespace boomtab
