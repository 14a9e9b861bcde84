#include "calibrate/calibrate.hpp"

#include <ceres/ceres.h>

#include <cmath>

#include "model/solver.hpp"

namespace boomtab {

// Parameter vector: dry CM (x, y, z), dry inertia (xx, yy, zz, xy, xz, yz),
// dry mass, tank height.
namespace {
constexpr int kNp = 11;

void apply(const double* p, Spacecraft& sc) {
  sc.dry_cm_m = Vector3d(p[0], p[1], p[2]);
  Matrix3d J;
  J << p[3], p[6], p[7], p[6], p[4], p[8], p[7], p[8], p[5];
  sc.dry_inertia = J;
  sc.dry_mass_kg = p[9];
  for (Tank& t : sc.tanks) t.position_m.z() = p[10];
}

SolveOptions tight() {
  SolveOptions o;
  o.tol_rad = 1e-12;  // smooth enough for numeric derivatives
  return o;
}

struct Table1Cost {
  const Spacecraft* base;
  bool operator()(const double* p, double* r) const {
    Spacecraft sc = *base;
    apply(p, sc);
    try {
      const auto phi = table1_model(sc);
      const auto& t = paper_table1();
      for (size_t i = 0; i < t.size(); ++i) {
        // 0.0005 deg: half the last digit printed in Table 1.
        r[2 * i] = (phi[i][0] - t[i].phi1_deg) / 0.0005;
        r[2 * i + 1] = (phi[i][1] - t[i].phi2_deg) / 0.0005;
      }
    } catch (const std::exception&) {
      return false;
    }
    return true;
  }
};

// Prior on one function of the parameters.
struct PriorCost {
  int kind;  // -1: radial CM offset, else index into p
  double centre, width;
  template <typename T>
  bool operator()(const T* p, T* r) const {
    using std::sqrt;
    const T v = kind < 0 ? sqrt(p[0] * p[0] + p[1] * p[1]) : p[kind];
    r[0] = (v - T(centre)) / T(width);
    return true;
  }
};
}  // namespace

const std::vector<BodyPrior>& calibration_priors() {
  // Wide priors: they only keep the body physical where Table 1 says
  // little. The radial CM offset prior encodes the paper's 4-8 mm.
  static const std::vector<BodyPrior> p = {
      {"dry CM radial offset from Z (m)", 0.006, 0.002},
      {"dry CM z (m)", 0.65, 0.30},
      {"dry Jxx (kg m^2)", 1600, 600},
      {"dry Jyy (kg m^2)", 1600, 600},
      {"dry Jzz (kg m^2)", 1900, 600},
      {"dry Jxy (kg m^2)", 0, 100},
      {"dry Jxz (kg m^2)", 0, 30},
      {"dry Jyz (kg m^2)", 0, 30},
      {"dry mass (kg)", 950, 30},
      {"tank height z (m)", 0.55, 0.2},
  };
  return p;
}

std::vector<std::array<double, 2>> table1_model(const Spacecraft& sc) {
  std::vector<std::array<double, 2>> out;
  for (const Table1Row& row : paper_table1()) {
    State st = intact_state(sc, kTable1Fuel);
    st.booms[0].fraction = row.f;
    const MassProps mp = solve(sc, st, tight());
    const Tilt t = tilt_angles(sc, mp.mpa, 0);
    out.push_back({t.phi1_deg, t.phi2_deg});
  }
  return out;
}

CalibrationResult calibrate_default_body() {
  const Spacecraft base = mms_like_skeleton();
  double p[kNp] = {0.004, 0.003, 0.63, 1600, 1650, 1900, 0, 0, 0, 950, 0.55};
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::NumericDiffCostFunction<Table1Cost, ceres::CENTRAL, 12, kNp>(
                               new Table1Cost{&base}),
                           nullptr, p);
  const auto& pri = calibration_priors();
  const int kinds[] = {-1, 2, 3, 4, 5, 6, 7, 8, 9, 10};  // order of calibration_priors()
  for (size_t i = 0; i < pri.size(); ++i)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PriorCost, 1, kNp>(
                                 new PriorCost{kinds[i], pri[i].centre, pri[i].width}),
                             nullptr, p);
  ceres::Solver::Options opt;
  opt.max_num_iterations = 1000;
  opt.function_tolerance = 1e-12;
  opt.parameter_tolerance = 1e-12;
  opt.gradient_tolerance = 1e-12;
  opt.num_threads = 1;  // deterministic
  ceres::Solver::Summary sum;
  ceres::Solve(opt, &problem, &sum);
  CalibrationResult res;
  res.sc = base;
  apply(p, res.sc);
  res.model_phi_deg = table1_model(res.sc);
  double ss = 0;
  for (size_t i = 0; i < paper_table1().size(); ++i)
    for (int c = 0; c < 2; ++c) {
      const double d =
          res.model_phi_deg[i][c] - (c ? paper_table1()[i].phi2_deg : paper_table1()[i].phi1_deg);
      res.max_abs_residual_deg = std::max(res.max_abs_residual_deg, std::fabs(d));
      ss += d * d;
    }
  res.rms_residual_deg = std::sqrt(ss / 12);
  res.ceres_iterations = (int)sum.iterations.size();
  res.ceres_summary = sum.BriefReport();
  return res;
}

}  // namespace boomtab
