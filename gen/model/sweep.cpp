#include "model/sweep.hpp"

#include <algorithm>
#include <cmath>

namespace boomtab {

namespace {
constexpr double kDeg = 180.0 / M_PI;

struct Point {
  Tilt t;
  double Phi_deg;
};

Point at(const Spacecraft& sc, int boom, double fuel, double x, BoomMode mode,
         const Vector3d& intact) {
  State st = intact_state(sc, fuel);
  st.booms[boom].fraction = std::clamp(x / sc.booms[boom].parts.length(), 0.0, 1.0);
  st.booms[boom].mode = mode;
  SolveOptions o;
  o.tol_rad = 1e-12;
  const MassProps mp = solve(sc, st, o);
  return {tilt_angles(sc, mp.mpa, boom), angle_between(mp.mpa, intact) * kDeg};
}
}  // namespace

std::vector<SweepRow> sweep_boom(const Spacecraft& sc, int boom, double fuel, int n,
                                 double sigma3_deg, BoomMode mode) {
  if (boom < 0 || boom >= (int)sc.booms.size())
    throw InputError("--boom: boom " + std::to_string(boom + 1) + " does not exist");
  if (n < 2 || n > 100000) throw InputError("--n: must be in 2..100000");
  if (!(sigma3_deg > 0)) throw InputError("--sigma-deg: must be > 0");
  SolveOptions o;
  o.tol_rad = 1e-12;
  const Vector3d intact = solve(sc, intact_state(sc, fuel), o).mpa;
  const BoomParts& bp = sc.booms[boom].parts;
  const double L = bp.length();
  const std::vector<double> bounds = bp.boundaries();
  std::vector<SweepRow> rows;
  for (int i = 0; i < n; ++i) {
    const double x = L * i / (n - 1);
    const Point p = at(sc, boom, fuel, x, mode, intact);
    // Slope by differences inside the part that holds x (PHI has kinks at
    // the part boundaries, where the one-sided slope of the part is used).
    size_t part = size_t(std::upper_bound(bounds.begin(), bounds.end(), x) - bounds.begin());
    part = std::min(std::max<size_t>(part, 1),
                    bounds.size() - 1);  // bounds[part-1] <= x <= bounds[part]
    const double b0 = bounds[part - 1], b1 = bounds[part];
    const double h = std::min(1e-4, 0.25 * (b1 - b0));
    const double xa = std::max(b0, x - h), xb = std::min(b1, x + h);
    const double slope = (at(sc, boom, fuel, xb, mode, intact).Phi_deg -
                          at(sc, boom, fuel, xa, mode, intact).Phi_deg) /
                         (xb - xa);
    const double dx = std::fabs(slope) > 0 ? 2 * sigma3_deg / std::fabs(slope) : INFINITY;
    rows.push_back({x, x / L, p.t.phi1_deg, p.t.phi2_deg, p.Phi_deg, slope, dx});
  }
  return rows;
}

}  // namespace boomtab
