#include "diagnose/oov.hpp"

#include <algorithm>
#include <cmath>

namespace boomtab::diag {

namespace {

constexpr double kDegRad = M_PI / 180;
constexpr double kSpinRef = 3.0;  // rpm: the spin-dependent misalignment is zero here

Vector3d nominal(const Spacecraft& sc, const ObsState& s) {
  return predict_mpa(apply_effects(sc, {}), s);
}

Vector3d rotate(const Vector3d& m, double bx_deg, double by_deg) {
  return (Eigen::AngleAxisd(by_deg * kDegRad, Vector3d::UnitY()) *
          (Eigen::AngleAxisd(bx_deg * kDegRad, Vector3d::UnitX()) * m))
      .normalized();
}

// The first rod of every boom split into 8 segments whose densities follow
// rho (1 + g (2 s / L - 1)): the same mass, moved outward for g > 0.
Vector3d density_gradient(const Spacecraft& sc, const ObsRow& r, const std::vector<double>& p) {
  Spacecraft t = sc;
  for (Boom& b : t.booms) {
    auto& parts = b.parts.parts;
    const auto it = std::find_if(parts.begin(), parts.end(),
                                 [](const Part& q) { return q.kind == PartKind::Rod; });
    if (it == parts.end()) continue;
    const Part rod = *it;
    std::vector<Part> seg(8, rod);
    for (int k = 0; k < 8; ++k) {
      seg[k].length_m = rod.length_m / 8;
      seg[k].linear_density = rod.linear_density * (1 + p[0] * ((2 * k + 1) / 8.0 - 1));
      seg[k].mass_kg = seg[k].linear_density * seg[k].length_m;
    }
    const size_t at = size_t(it - parts.begin());
    parts.erase(parts.begin() + long(at));
    parts.insert(parts.begin() + long(at), seg.begin(), seg.end());
  }
  return predict_mpa(apply_effects(t, {}), r.state);
}

// Every boom lies a fixed angle out of the plane perpendicular to the spin
// axis (towards +spin). The boom inertia and CM are moved with it on the
// converged nominal geometry (the fixed point's response to the tilt is of
// second order).
Vector3d boom_elevation(const Spacecraft& sc, const ObsRow& r, const std::vector<double>& p) {
  const State st = to_state(sc, r.state);
  const MassProps mp = solve(sc, st);
  const std::vector<BoomMass> bms = boom_masses(sc, st);
  const double a = p[0] * kDegRad;
  Matrix3d J = mp.inertia;
  Vector3d dC = Vector3d::Zero();
  auto parallel = [](double m, const Vector3d& d) {
    return Matrix3d(m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose()));
  };
  for (size_t b = 0; b < bms.size() && b < mp.boom_dirs.size(); ++b) {
    const Vector3d u = mp.boom_dirs[b];
    const Vector3d u2 = (std::cos(a) * u + std::sin(a) * mp.mpa).normalized();
    const Vector3d pos = sc.booms[b].attachment_m + bms[b].cm * u - mp.cm;
    const Vector3d pos2 = sc.booms[b].attachment_m + bms[b].cm * u2 - mp.cm;
    J += boom_inertia_ocs_eq21(bms[b], u2) - boom_inertia_ocs_eq21(bms[b], u) +
         parallel(bms[b].mass, pos2) - parallel(bms[b].mass, pos);
    dC += bms[b].mass * (pos2 - pos) / mp.total_mass;
  }
  J -= parallel(mp.total_mass, dC);  // about the moved CM
  return principal(J).mpa;
}

// Tank k holds capacity x (f + 4 e_k f (1 - f)): full and empty together,
// apart in between (a diaphragm or draw-down difference), so the asymmetry
// is neither a fixed fraction of the fuel (fuel_asymmetry) nor a fixed mass.
Vector3d uneven_drain(const Spacecraft& sc, const ObsRow& r, const std::vector<double>& p) {
  Spacecraft t = sc;
  const double f = r.state.fuel;
  for (size_t k = 0; k < t.tanks.size() && k < p.size(); ++k)
    t.tanks[k].capacity_kg *= std::max(0.0, 1 + 4 * p[k] * (1 - f));
  return predict_mpa(apply_effects(t, {}), r.state);
}

}  // namespace

const std::vector<OovEffect>& oov_effects() {
  static const std::vector<OovEffect> v{
      {"density_gradient",
       "wire density varying linearly along the boom (same mass)",
       {"g"},
       {0.05},
       false,
       false,
       false,
       false,
       false,
       [](const Spacecraft& sc, const ObsRow& r, const std::vector<double>& p, double, double) {
         return density_gradient(sc, r, p);
       }},
      {"boom_elevation",
       "booms a fixed angle out of the spin plane",
       {"a_deg"},
       {0.05},
       false,
       false,
       false,
       false,
       false,
       [](const Spacecraft& sc, const ObsRow& r, const std::vector<double>& p, double, double) {
         return boom_elevation(sc, r, p);
       }},
      {"uneven_drain",
       "tanks apart mid-mission, together full and empty",
       {"e"},
       {0.01},
       true,
       false,
       false,
       false,
       true,
       [](const Spacecraft& sc, const ObsRow& r, const std::vector<double>& p, double, double) {
         return uneven_drain(sc, r, p);
       }},
      {"spin_misalignment",
       "sensor misalignment proportional to spin rate - 3 rpm",
       {"cx_deg_per_rpm", "cy_deg_per_rpm"},
       {2e-3, 2e-3},
       false,
       false,
       false,
       true,
       false,
       [](const Spacecraft& sc, const ObsRow& r, const std::vector<double>& p, double, double) {
         const double w = r.spin_rate_rpm - kSpinRef;
         return rotate(nominal(sc, r.state), p[0] * w, p[1] * w);
       }},
      {"bias_drift",
       "sensor misalignment growing linearly over the time span",
       {"dx_deg", "dy_deg"},
       {1e-3, 1e-3},
       false,
       false,
       true,
       false,
       false,
       [](const Spacecraft& sc, const ObsRow& r, const std::vector<double>& p, double t0,
          double t1) {
         const double s = t1 > t0 ? (r.t - t0) / (t1 - t0) : 0;
         return rotate(nominal(sc, r.state), p[0] * s, p[1] * s);
       }},
      {"late_cm_shift",
       "a body CM offset appearing at an epoch (t_frac of the span)",
       {"dx", "dy", "t_frac"},
       {1e-3, 1e-3, 0},
       false,
       true,
       true,
       false,
       false,
       [](const Spacecraft& sc, const ObsRow& r, const std::vector<double>& p, double t0,
          double t1) {
         const bool after = r.t >= t0 + p[2] * (t1 - t0);
         return predict_mpa(
             apply_effects(sc, {{"body_cm_offset", {after ? p[0] : 0, after ? p[1] : 0}}}),
             r.state);
       }},
  };
  return v;
}

const OovEffect& oov_effect(const std::string& name) {
  for (const auto& e : oov_effects())
    if (e.name == name) return e;
  throw InputError("unknown out-of-vocabulary effect \"" + name + "\"");
}

bool oov_applicable(const OovEffect& e, const Spacecraft& sc) {
  if (e.needs_tanks && sc.tanks.size() < 2) return false;
  return !sc.booms.empty();
}

std::vector<std::string> oov_param_names(const OovEffect& e, const Spacecraft& sc) {
  if (!e.zero_sum) return e.params;
  std::vector<std::string> v;
  for (size_t k = 0; k < sc.tanks.size(); ++k) v.push_back(e.params[0] + std::to_string(k + 1));
  return v;
}

std::vector<double> oov_param_scales(const OovEffect& e, const Spacecraft& sc) {
  if (e.zero_sum) return std::vector<double>(sc.tanks.size(), e.scales[0]);
  std::vector<double> s = e.scales;
  if (e.body_lengths) {
    const double g = std::sqrt(sc.dry_inertia(2, 2) / sc.dry_mass_kg);
    for (double& x : s) x *= g;
  }
  return s;
}

}  // namespace boomtab::diag
