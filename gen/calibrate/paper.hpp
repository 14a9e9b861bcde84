// What the paper (../shared/seed/) publishes about MMS, in one place: the
// boom hardware and attachments (Eqs. 6-7 and the Spacecraft Model section)
// and Table 1.  These are the only MMS constants in the generator; the
// calibration (calibrate.hpp) fits the unpublished central body to them and
// writes tables/mms-like.json, which every other part of the tool reads.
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

// The Table-1 cases: boom 1 at the paper's fractions, fill 0.3.
std::vector<State> table1_states(const Spacecraft& sc);

// Boom attachments of the paper: Z30 * [±R,0,H], [0,±R,H], Z30 = Mz(-30 deg).
std::vector<Vector3d> mms_attachments(double R = 1.597, double H = 1.051);

// The fixed part of the default spacecraft: the paper's booms (Eqs. 6-7 and
// the hardware of the Spacecraft Model section), four tanks and the dry mass.
Spacecraft mms_like_skeleton();

}  // namespace boomtab
