#include "calibrate/constraints.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace boomtab {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = 180.0 / M_PI;

SolveOptions tight() {
  SolveOptions o;
  o.tol_rad = 1e-12;
  return o;
}

std::string fmt(const char* f, double a, double b = 0) {
  char buf[96];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}
}  // namespace

std::vector<double> fuel_grid(int n) {
  std::vector<double> v;
  for (int k = 0; k <= n; ++k) v.push_back(double(k) / n);
  return v;
}

SeveredWorst severed_worst(const Spacecraft& sc, BoomMode mode, const std::vector<double>& fuels) {
  SeveredWorst w;
  w.tilt_deg = w.cm_m = -1;
  w.boom_tilt_deg.assign(sc.booms.size(), -1);
  w.boom_tilt_fuel.assign(sc.booms.size(), 0);
  for (double fuel : fuels) {
    const Vector3d intact = solve(sc, intact_state(sc, fuel), tight()).mpa;
    for (size_t k = 0; k < sc.booms.size(); ++k) {
      State st = intact_state(sc, fuel);
      st.booms[k] = {0.0, mode};
      const MassProps mp = solve(sc, st, tight());
      const double tilt = angle_between(mp.mpa, intact) * kDeg;
      const double cm = std::hypot(mp.cm.x(), mp.cm.y());
      if (tilt > w.tilt_deg) w.tilt_deg = tilt, w.tilt_boom = int(k), w.tilt_fuel = fuel;
      if (tilt > w.boom_tilt_deg[k]) w.boom_tilt_deg[k] = tilt, w.boom_tilt_fuel[k] = fuel;
      if (cm > w.cm_m) w.cm_m = cm, w.cm_boom = int(k), w.cm_fuel = fuel;
    }
  }
  return w;
}

double intact_coning_deg(const Spacecraft& sc, double fuel) {
  return angle_between(solve(sc, intact_state(sc, fuel), tight()).mpa, Vector3d::UnitZ()) * kDeg;
}

double body_cm_offset_m(const Spacecraft& sc, double fuel) {
  const Vector3d c = central_body(sc, intact_state(sc, fuel)).cm;
  return std::hypot(c.x(), c.y());
}

std::vector<int> plain_iterations_table1(const Spacecraft& sc) {
  std::vector<int> out;
  SolveOptions o;
  o.solver = Solver::Plain;
  for (const State& st : table1_states(sc))
    if (st.booms[0].fraction < 1) out.push_back(solve(sc, st, o).outer_iterations);
  return out;
}

std::vector<std::array<double, 2>> table1_model(const Spacecraft& sc) {
  std::vector<std::array<double, 2>> out;
  for (const State& st : table1_states(sc)) {
    const Tilt t = tilt_angles(sc, solve(sc, st, tight()).mpa, 0);
    out.push_back({t.phi1_deg, t.phi2_deg});
  }
  return out;
}

std::vector<double> body_tilt_margins(const Spacecraft& sc, double fuel) {
  const State st = intact_state(sc, fuel);
  const BodyMass b = central_body(sc, st);
  const Vector3d r = b.cm - solve(sc, st, tight()).cm;
  const Matrix3d J =
      b.inertia + b.mass * (r.squaredNorm() * Matrix3d::Identity() - r * r.transpose());
  std::vector<double> out;
  for (const Boom& bm : sc.booms) {
    const Vector3d a = Vector3d(bm.attachment_m.x(), bm.attachment_m.y(), 0).normalized();
    out.push_back(J(2, 2) - a.dot(J * a));
  }
  return out;
}

double boom_spin_moment(const Spacecraft& sc, int boom) {
  const Boom& b = sc.booms.at(boom);
  const BoomMass m = b.parts.kept(b.parts.length());
  const double R = std::hypot(b.attachment_m.x(), b.attachment_m.y());
  return m.jt + m.mass * (R + m.cm) * (R + m.cm);
}

double outer_contraction(const Spacecraft& sc, const State& st) {
  const Eigen::Matrix2d G = outer_map_jacobian(sc, st, solve(sc, st, tight()));
  return G.eigenvalues().cwiseAbs().maxCoeff();
}

bool ConstraintReport::all_met() const {
  return std::all_of(checks.begin(), checks.end(),
                     [](const ConstraintCheck& c) { return c.met(); });
}

namespace {
void add_table1(const Spacecraft& sc, ConstraintReport& r) {
  r.table1_phi_deg = table1_model(sc);
  const auto& t = paper_table1();
  double ss = 0;
  for (size_t i = 0; i < t.size(); ++i)
    for (int c = 0; c < 2; ++c) {
      const double d = r.table1_phi_deg[i][c] - (c ? t[i].phi2_deg : t[i].phi1_deg);
      r.table1_max_abs_deg = std::max(r.table1_max_abs_deg, std::fabs(d));
      ss += d * d;
    }
  r.table1_rms_deg = std::sqrt(ss / (2.0 * t.size()));
  r.checks.push_back({"Table 1: max |model - paper| (12 angles)", "boom 1, fill 0.3", "deg",
                      r.table1_max_abs_deg, 0, 0.002});
}

void add_severed(const Spacecraft& sc, BoomMode mode, const std::vector<double>& fuels,
                 ConstraintReport& r) {
  r.lost.push_back(severed_worst(sc, mode, fuels));
  const SeveredWorst& w = r.lost.back();
  const std::string m = mode == BoomMode::Severed ? "severed" : "undeployed";
  r.checks.push_back({"one boom " + m + " (f = 0): change of MPA direction, max",
                      "boom " + std::to_string(w.tilt_boom + 1) + fmt(", fuel %.2f", w.tilt_fuel),
                      "deg", w.tilt_deg, 0, paper::kSeveredTiltMaxDeg});
  r.checks.push_back({"one boom " + m + " (f = 0): spacecraft CM from Z, max",
                      "boom " + std::to_string(w.cm_boom + 1) + fmt(", fuel %.2f", w.cm_fuel), "m",
                      w.cm_m, 0, paper::kSeveredCmFromZMaxM});
}

void add_body(const Spacecraft& sc, const std::vector<double>& fuels, ConstraintReport& r) {
  double lo = kInf, hi = -kInf, flo = 0, fhi = 0;
  for (double f : fuels) {
    const double d = body_cm_offset_m(sc, f);
    if (d < lo) lo = d, flo = f;
    if (d > hi) hi = d, fhi = f;
  }
  r.checks.push_back({"central body CM from Z, min over fuel", fmt("fuel %.2f", flo), "m", lo,
                      paper::kBodyCmOffsetMinM, paper::kBodyCmOffsetMaxM});
  r.checks.push_back({"central body CM from Z, max over fuel", fmt("fuel %.2f", fhi), "m", hi,
                      paper::kBodyCmOffsetMinM, paper::kBodyCmOffsetMaxM});
  r.coning_min_deg = kInf, r.coning_max_deg = -kInf;
  for (double f : fuels) {
    const double c = intact_coning_deg(sc, f);
    if (c < r.coning_min_deg) r.coning_min_deg = c, r.coning_min_fuel = f;
    if (c > r.coning_max_deg) r.coning_max_deg = c, r.coning_max_fuel = f;
  }
  r.checks.push_back({"intact coning", fmt("fuel %.2f", kTable1Fuel), "deg",
                      intact_coning_deg(sc, kTable1Fuel), paper::kConingMinDeg,
                      paper::kConingMaxDeg});
  r.checks.push_back({"Eq. 16 factor", fmt("fuel %.2f", kTable1Fuel), "",
                      eq16_factor(sc, kTable1Fuel), paper::kEq16Factor - paper::kEq16HalfWidth,
                      paper::kEq16Factor + paper::kEq16HalfWidth});
}

void add_plain(const Spacecraft& sc, ConstraintReport& r) {
  r.plain_iterations = plain_iterations_table1(sc);
  for (const State& st : table1_states(sc))
    if (st.booms[0].fraction < 1) r.plain_rho.push_back(outer_contraction(sc, st));
  const auto mn = std::min_element(r.plain_iterations.begin(), r.plain_iterations.end());
  r.checks.push_back({"plain outer iterations to a 1-mas step, min", "Table-1 states with f_b < 1",
                      "", double(*mn), paper::kPlainIterationsMin + 1.0, kInf});
}
}  // namespace

ConstraintReport evaluate_constraints(const Spacecraft& sc, int fuels_n) {
  ConstraintReport r;
  const std::vector<double> fuels = fuel_grid(fuels_n);
  add_table1(sc, r);
  add_severed(sc, BoomMode::Severed, fuels, r);
  add_severed(sc, BoomMode::Undeployed, fuels, r);
  add_body(sc, fuels, r);
  add_plain(sc, r);
  r.boom_moment_kgm2 = boom_spin_moment(sc, 0);
  r.margin_fuels = {0.0, kTable1Fuel, 1.0};
  for (double f : r.margin_fuels) r.margins.push_back(body_tilt_margins(sc, f));
  return r;
}

std::string constraint_report_text(const ConstraintReport& r) {
  std::ostringstream os;
  char buf[256];
  os << "Table 1 (boom 1 severed, fill 0.3), deg\n"
        "   f_b   phi1 paper  phi1 model   phi2 paper  phi2 model\n";
  const auto& t = paper_table1();
  for (size_t i = 0; i < t.size(); ++i) {
    std::snprintf(buf, sizeof buf, "  %.2f  %10.3f  %10.5f   %10.3f  %10.5f\n", t[i].f,
                  t[i].phi1_deg, r.table1_phi_deg[i][0], t[i].phi2_deg, r.table1_phi_deg[i][1]);
    os << buf;
  }
  std::snprintf(buf, sizeof buf, "  max |model - paper| %.5f deg (aim 0.0005), rms %.5f deg\n\n",
                r.table1_max_abs_deg, r.table1_rms_deg);
  os << buf << "Published constraints (value, target, met)\n";
  for (const ConstraintCheck& c : r.checks) {
    std::string target = std::isinf(c.hi) ? fmt(">= %g", c.lo)
                         : c.lo == 0      ? fmt("<= %g", c.hi)
                                          : fmt("%g .. %g", c.lo, c.hi);
    std::snprintf(buf, sizeof buf, "  %-58s %10.5g %-3s  target %-14s %-4s  (%s)\n", c.name.c_str(),
                  c.value, c.unit.c_str(), target.c_str(), c.met() ? "met" : "MISS",
                  c.where.c_str());
    os << buf;
  }
  os << "  plain iterations per severed Table-1 state:";
  for (int n : r.plain_iterations) os << " " << n;
  os << "\n  their outer-map contraction rho:";
  for (double x : r.plain_rho) os << fmt(" %.4f", x);
  os << "\n";
  for (size_t i = 0; i < r.lost.size(); ++i) {
    os << (i ? "  undeployed" : "  severed   ") << ", max change of MPA direction per boom:";
    for (size_t k = 0; k < r.lost[i].boom_tilt_deg.size(); ++k)
      os << fmt("  %.3f deg", r.lost[i].boom_tilt_deg[k])
         << fmt(" (fuel %.2f)", r.lost[i].boom_tilt_fuel[k]);
    os << "\n";
  }
  os << fmt("  intact coning over fuel (not held): min %.4f deg", r.coning_min_deg)
     << fmt(" (fuel %.2f), max %.4f deg", r.coning_min_fuel, r.coning_max_deg)
     << fmt(" (fuel %.2f)\n", r.coning_max_fuel);
  os << (r.all_met() ? "all constraints met\n" : "NOT ALL CONSTRAINTS MET\n");
  os << "\nWhy (not constraints): body tilt margin Jzz - J_kk about each boom's axis, kg m^2\n";
  for (size_t i = 0; i < r.margins.size(); ++i) {
    os << fmt("  fuel %.2f:", r.margin_fuels[i]);
    for (size_t k = 0; k < r.margins[i].size(); ++k)
      os << fmt("  boom %.0f %.1f", k + 1.0, r.margins[i][k]);
    os << "\n";
  }
  const double jb = r.boom_moment_kgm2;
  os << fmt("  one intact boom's moment about the spin axis J_b = %.0f kg m^2\n", jb);
  if (r.margins.size() > 1 && r.margins[1].size() > 2)
    os << fmt(
        "  plain iteration, mode towards boom 3's axis: 2 J_b / (2 J_b + margin) = %.3f"
        " at fuel %.2f\n",
        2 * jb / (2 * jb + r.margins[1][2]), r.margin_fuels[1]);
  return os.str();
}

}  // namespace boomtab
