#include "calibrate/paper.hpp"

#include <cmath>

namespace boomtab {

const std::vector<Table1Row>& paper_table1() {
  static const std::vector<Table1Row> t = {{1.00, -0.010, 0.019}, {0.99, 0.371, 0.144},
                                           {0.95, 0.761, 0.271},  {0.75, 0.993, 0.346},
                                           {0.50, 1.215, 0.417},  {0.00, 1.409, 0.480}};
  return t;
}

Spacecraft mms_like_skeleton() {
  Spacecraft sc;
  sc.name = "mms-like";
  // MMS launched at about 1360 kg with about 410 kg of fuel.
  sc.dry_mass_kg = paper::kLaunchMassKg - paper::kFuelMassKg;
  sc.dry_cm_m = Vector3d(0.004, 0.003, 0.63);
  sc.dry_inertia = Eigen::Vector3d(1600, 1650, 1900).asDiagonal();
  // Four identical tanks on a 0.8 m circle, symmetric about Z so that an
  // even load adds no coning; 4 x 102.5 kg = 410 kg of fuel.
  for (int k = 0; k < 4; ++k) {
    const double a = (15.0 + 90.0 * k) * M_PI / 180.0;
    sc.tanks.push_back(
        {Vector3d(0.8 * std::cos(a), 0.8 * std::sin(a), 0.55), paper::kFuelMassKg / 4, 0.3});
  }
  // The SDP wire booms of the paper, attachments of Eqs. 6-7; spools 0.247 m
  // inboard of the attachment, at the same height.
  BoomParts parts;
  parts.parts = {{PartKind::Rod, 57.0, 0.00506, 0, 57.0 * 0.00506},
                 {PartKind::Cylinder, 0.071, 0, 0.0155, 0.086},
                 {PartKind::Rod, 1.75, 0.000155, 0, 1.75 * 0.000155},
                 {PartKind::Sphere, 0.08, 0, 0.04, 0.091}};
  for (const Vector3d& A : mms_attachments()) {
    Boom b;
    b.attachment_m = A;
    b.spool_m = Vector3d(A.x() * 1.35 / 1.597, A.y() * 1.35 / 1.597, A.z());
    b.parts = parts;
    sc.booms.push_back(b);
  }
  return sc;
}

std::vector<State> table1_states(const Spacecraft& sc) {
  std::vector<State> out;
  for (const Table1Row& r : paper_table1()) {
    State st = intact_state(sc, kTable1Fuel);
    st.booms[0].fraction = r.f;
    out.push_back(st);
  }
  return out;
}

std::vector<Vector3d> mms_attachments(double R, double H) {
  const double t = -30.0 * M_PI / 180.0;
  Matrix3d Mz;  // Eq. 7: Mz(theta) = [[c, s, 0], [-s, c, 0], [0, 0, 1]]
  Mz << std::cos(t), std::sin(t), 0, -std::sin(t), std::cos(t), 0, 0, 0, 1;
  return {Mz * Vector3d(R, 0, H), Mz * Vector3d(-R, 0, H), Mz * Vector3d(0, R, H),
          Mz * Vector3d(0, -R, H)};
}

}  // namespace boomtab
