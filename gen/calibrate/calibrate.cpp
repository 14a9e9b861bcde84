#include "calibrate/calibrate.hpp"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <sstream>

namespace boomtab {

const std::vector<BodyPrior>& calibration_priors() {
  // Wide priors: they keep the body physical where the paper says nothing
  // (docs/calibration.md gives the reasons).  The dry CM's x and y are left
  // loose: the paper's 4-8 mm is a constraint of the fit (a band on the
  // central body at every fuel), not a prior.
  static const std::vector<BodyPrior> p = {
      {"dry CM x (m)", 0, 0.02},
      {"dry CM y (m)", 0, 0.02},
      {"dry CM z (m)", 0.65, 0.30},
      {"dry (Jxx + Jyy) / 2 (kg m^2)", 1600, 600},
      // Two rigid radial magnetometer booms and the instruments make the
      // body's transverse inertia anisotropic by up to about 10 %.
      {"dry (Jxx - Jyy) / 2 (kg m^2)", 0, 150},
      {"dry Jxy (kg m^2)", 0, 150},
      {"dry Jzz (kg m^2)", 1900, 600},
      {"dry Jxz (kg m^2)", 0, 30},
      {"dry Jyz (kg m^2)", 0, 30},
      {"dry mass (kg)", paper::kLaunchMassKg - paper::kFuelMassKg, 30},
      // A tank of radius 0.3 m inside a body 0 < z < 1.2 m (the OCS origin
      // is on the lower deck; the booms are attached at 1.051 m) ...
      {"tank height z (m)", 0.55, 0.2, 0.3, 0.9},
      // ... around the thrust tube, inside the body's 1.6 m radius.
      {"tank circle radius (m)", 0.8, 0.2, 0.45, 1.3},
  };
  return p;
}

void apply_body_params(const double* u, Spacecraft& sc) {
  const auto& pr = calibration_priors();
  double v[kBodyParamCount];
  for (int i = 0; i < kBodyParamCount; ++i) v[i] = pr[i].centre + pr[i].width * u[i];
  sc.dry_cm_m = Vector3d(v[0], v[1], v[2]);
  Matrix3d J;
  J << v[3] + v[4], v[5], v[7], v[5], v[3] - v[4], v[8], v[7], v[8], v[6];
  sc.dry_inertia = J;
  sc.dry_mass_kg = v[9];
  for (Tank& t : sc.tanks) {  // same azimuths, new circle and height
    const double r = std::hypot(t.position_m.x(), t.position_m.y());
    t.position_m = Vector3d(t.position_m.x() * v[11] / r, t.position_m.y() * v[11] / r, v[10]);
  }
}

std::vector<double> body_params(const Spacecraft& sc) {
  const Matrix3d& J = sc.dry_inertia;
  const Vector3d& t = sc.tanks.at(0).position_m;
  const double v[kBodyParamCount] = {sc.dry_cm_m.x(),
                                     sc.dry_cm_m.y(),
                                     sc.dry_cm_m.z(),
                                     (J(0, 0) + J(1, 1)) / 2,
                                     (J(0, 0) - J(1, 1)) / 2,
                                     J(0, 1),
                                     J(2, 2),
                                     J(0, 2),
                                     J(1, 2),
                                     sc.dry_mass_kg,
                                     t.z(),
                                     std::hypot(t.x(), t.y())};
  const auto& pr = calibration_priors();
  std::vector<double> u(kBodyParamCount);
  for (int i = 0; i < kBodyParamCount; ++i) u[i] = (v[i] - pr[i].centre) / pr[i].width;
  return u;
}

double predicted_plain_iterations(const Spacecraft& sc, const State& st) {
  SolveOptions o;
  o.tol_rad = 1e-12;
  const MassProps mp = solve(sc, st, o);
  // Plain iteration on the linearised map, from the spin axis Z: the error
  // is e_k = G^k e_0 with e_0 = -MPA_xy, and step k + 1 is
  // s(k) = |(G - I) G^k e_0| = |sum_i c_i (l_i - 1) l_i^k v_i| over the
  // eigenpairs (l_i, v_i) of G.  The plain solver stops at the first step
  // below the tolerance, so it runs ceil(k*) + 1 steps where s(k*) = tol.
  const Eigen::EigenSolver<Eigen::Matrix2d> es(outer_map_jacobian(sc, st, mp));
  const Eigen::Matrix2cd V = es.eigenvectors();
  const Eigen::Vector2cd l = es.eigenvalues();
  const Eigen::Vector2cd c = V.partialPivLu().solve(Eigen::Vector2cd(-mp.mpa.head<2>()));
  auto s = [&](double k) {
    Eigen::Vector2cd v = Eigen::Vector2cd::Zero();
    for (int i = 0; i < 2; ++i) v += c(i) * (l(i) - 1.0) * std::pow(l(i), k) * V.col(i);
    return v.norm();
  };
  const double tol = SolveOptions{}.tol_rad;
  double lo = 0, hi = SolveOptions{}.max_outer;
  if (s(lo) < tol) return 1;
  if (s(hi) > tol) return hi;
  for (int it = 0; it < 60; ++it) {  // bisection: s falls with k once the slow mode leads
    const double mid = 0.5 * (lo + hi);
    (s(mid) > tol ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi) + 1;
}

namespace {
// One-sided penalty in units of `scale`: softplus((v - hi) / scale) and the
// same below lo, i.e. zero well inside [lo, hi] and linear outside, smooth
// across the limit (a kink there stalls the trust region).
double softplus(double x) {
  return x > 30 ? x : std::log1p(std::exp(x));
}
double band(double v, double lo, double hi, double scale) {
  return (std::isfinite(lo) ? softplus((lo - v) / scale) : 0.0) +
         (std::isfinite(hi) ? softplus((v - hi) / scale) : 0.0);
}

// A block of residuals computed from the model for the normalised
// parameters u (numeric derivatives: each residual needs full solves).
using ModelResiduals = std::function<void(const Spacecraft&, double*)>;
struct ModelCost {
  const Spacecraft* base;
  ModelResiduals f;
  bool operator()(double const* const* u, double* r) const {
    Spacecraft sc = *base;
    apply_body_params(u[0], sc);
    try {
      f(sc, r);
    } catch (const std::exception&) {
      return false;  // Ceres shrinks the step
    }
    return true;
  }
};

void add_model_block(ceres::Problem& pb, const Spacecraft& base, int n, ModelResiduals f,
                     double* u) {
  ceres::NumericDiffOptions nd;
  nd.relative_step_size = 1e-4;  // of the normalised parameters: 1e-4 sigma
  auto* c = new ceres::DynamicNumericDiffCostFunction<ModelCost, ceres::CENTRAL>(
      new ModelCost{&base, std::move(f)}, ceres::TAKE_OWNERSHIP, nd);
  c->AddParameterBlock(kBodyParamCount);
  c->SetNumResiduals(n);
  pb.AddResidualBlock(c, nullptr, u);
}

void table1_residuals(const Spacecraft& sc, double* r) {
  const auto phi = table1_model(sc);
  const auto& t = paper_table1();
  for (size_t i = 0; i < t.size(); ++i) {
    r[2 * i] = (phi[i][0] - t[i].phi1_deg) / kTable1ResolutionDeg;
    r[2 * i + 1] = (phi[i][1] - t[i].phi2_deg) / kTable1ResolutionDeg;
  }
}

// Every boom completely severed at every fuel of the grid: tilt and CM.
void severed_residuals(const Spacecraft& sc, const CalibrationSettings& cs, double* r) {
  const double kDeg = 180.0 / M_PI;
  SolveOptions o;
  o.tol_rad = 1e-12;
  for (double fuel : cs.fuels) {
    const Vector3d intact = solve(sc, intact_state(sc, fuel), o).mpa;
    for (size_t k = 0; k < sc.booms.size(); ++k) {
      State st = intact_state(sc, fuel);
      st.booms[k].fraction = 0;
      const MassProps mp = solve(sc, st, o);
      *r++ = band(angle_between(mp.mpa, intact) * kDeg, -HUGE_VAL,
                  paper::kSeveredTiltMaxDeg - cs.tilt_margin_deg, cs.tilt_scale_deg);
      *r++ = band(std::hypot(mp.cm.x(), mp.cm.y()), -HUGE_VAL, paper::kSeveredCmFromZMaxM,
                  cs.cm_scale_m);
    }
  }
}

// Central-body CM (its extremes are at fuel 0 and 1: the tanks are
// symmetric about Z), intact coning, Eq. 16 factor.
void body_residuals(const Spacecraft& sc, const CalibrationSettings& cs, double* r) {
  for (double fuel : {0.0, 1.0})
    *r++ = band(body_cm_offset_m(sc, fuel), paper::kBodyCmOffsetMinM + cs.body_cm_margin_m,
                paper::kBodyCmOffsetMaxM - cs.body_cm_margin_m, cs.body_cm_scale_m);
  *r++ = band(intact_coning_deg(sc, kTable1Fuel), paper::kConingMinDeg, paper::kConingMaxDeg,
              kTable1ResolutionDeg);
  *r++ = band(eq16_factor(sc, kTable1Fuel), paper::kEq16Factor - paper::kEq16HalfWidth,
              paper::kEq16Factor + paper::kEq16HalfWidth, cs.eq16_scale);
}

void plain_residuals(const Spacecraft& sc, const CalibrationSettings& cs, double* r) {
  for (const State& st : table1_states(sc))
    if (st.booms[0].fraction < 1)
      *r++ = band(predicted_plain_iterations(sc, st), paper::kPlainIterationsMin + cs.plain_margin,
                  HUGE_VAL, cs.plain_scale);
}

struct PriorCost {
  int i;
  template <typename T>
  bool operator()(const T* u, T* r) const {
    r[0] = u[i];
    return true;
  }
};

void build_problem(ceres::Problem& pb, const Spacecraft& base, const CalibrationSettings& cs,
                   double* u) {
  using std::placeholders::_1, std::placeholders::_2;
  add_model_block(pb, base, int(2 * paper_table1().size()), table1_residuals, u);
  if (cs.hold_severed)
    add_model_block(pb, base, int(2 * cs.fuels.size() * base.booms.size()),
                    std::bind(severed_residuals, _1, cs, _2), u);
  if (cs.hold_body) add_model_block(pb, base, 4, std::bind(body_residuals, _1, cs, _2), u);
  int np = 0;
  for (const Table1Row& row : paper_table1()) np += row.f < 1;
  if (cs.hold_plain) add_model_block(pb, base, np, std::bind(plain_residuals, _1, cs, _2), u);
  const auto& pr = calibration_priors();
  for (int i = 0; i < kBodyParamCount; ++i) {
    pb.AddResidualBlock(
        new ceres::AutoDiffCostFunction<PriorCost, 1, kBodyParamCount>(new PriorCost{i}), nullptr,
        u);
    if (std::isfinite(pr[i].lo))
      pb.SetParameterLowerBound(u, i, (pr[i].lo - pr[i].centre) / pr[i].width);
    if (std::isfinite(pr[i].hi))
      pb.SetParameterUpperBound(u, i, (pr[i].hi - pr[i].centre) / pr[i].width);
  }
}
}  // namespace

CalibrationResult calibrate_default_body(const CalibrationSettings& cs) {
  return calibrate_body(mms_like_skeleton(), cs);
}

CalibrationResult calibrate_body(const Spacecraft& start, const CalibrationSettings& cs) {
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> u = body_params(start);
  ceres::Problem pb;
  build_problem(pb, start, cs, u.data());
  ceres::Solver::Options opt;
  opt.max_num_iterations = 500;
  // Past a relative decrease of 1e-7 per step the fit only creeps along
  // its flat directions (parameters moving by ~1e-5 sigma a step for a
  // cost change at the level of the numeric derivatives' noise).
  opt.function_tolerance = 1e-7;
  opt.parameter_tolerance = 1e-6;
  opt.gradient_tolerance = 1e-12;
  opt.num_threads = 1;  // deterministic
  opt.minimizer_progress_to_stdout = cs.progress;
  ceres::Solver::Summary sum;
  ceres::Solve(opt, &pb, &sum);
  CalibrationResult res;
  res.sc = start;
  apply_body_params(u.data(), res.sc);
  res.prior_residuals = u;
  res.settings = cs;
  res.constraints = evaluate_constraints(res.sc);
  res.ceres_iterations = int(sum.iterations.size()) - 1;
  res.ceres_converged = sum.termination_type == ceres::CONVERGENCE;
  res.ceres_summary = sum.BriefReport();
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::string calibration_report_text(const CalibrationResult& r) {
  std::ostringstream os;
  char buf[200];
  const CalibrationSettings& cs = r.settings;
  os << "ceres: " << r.ceres_summary << "\n";
  std::snprintf(buf, sizeof buf, "fit held: Table 1%s%s%s; took %.1f s\n\n",
                cs.hold_severed ? ", severed tilt and CM" : "",
                cs.hold_body ? ", body CM, coning, Eq. 16" : "",
                cs.hold_plain ? ", plain iterations" : "", r.seconds);
  os << buf << "Free parameters (prior centre +- width [bounds]; fitted value, pull in sigmas)\n";
  const auto& pr = calibration_priors();
  for (size_t i = 0; i < pr.size(); ++i) {
    std::string bounds = std::isfinite(pr[i].lo)
                             ? "[" + std::to_string(pr[i].lo).substr(0, 4) + ", " +
                                   std::to_string(pr[i].hi).substr(0, 4) + "]"
                             : "";
    std::snprintf(buf, sizeof buf, "  %-30s %7.4g +- %-5.3g %-12s %12.6g  %+6.2f\n", pr[i].name,
                  pr[i].centre, pr[i].width, bounds.c_str(),
                  pr[i].centre + pr[i].width * r.prior_residuals[i], r.prior_residuals[i]);
    os << buf;
  }
  os << "\n" << constraint_report_text(r.constraints);
  return os.str();
}

}  // namespace boomtab
