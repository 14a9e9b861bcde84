#include "diagnose/effects.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace boomtab::diag {

const std::vector<std::string>& effect_names() {
  static const std::vector<std::string> v{"fuel_asymmetry",     "body_cm_offset",
                                          "body_products",      "mpa_bias",
                                          "boom_density_scale", "tip_mass_scale",
                                          "attachment_height",  "undeployed_on_spool",
                                          "lumped_hardware",    "none"};
  return v;
}

bool is_effect(const std::string& n) {
  for (const auto& e : effect_names())
    if (e == n) return true;
  return false;
}

std::vector<std::string> effect_param_names(const std::string& n, const Spacecraft& sc) {
  if (n == "fuel_asymmetry") {
    std::vector<std::string> v;
    for (size_t k = 0; k < sc.tanks.size(); ++k) v.push_back("d" + std::to_string(k + 1));
    return v;
  }
  if (n == "body_cm_offset") return {"dx", "dy"};
  if (n == "body_products") return {"jxz", "jyz"};
  if (n == "mpa_bias") return {"bx_deg", "by_deg"};
  if (n == "boom_density_scale" || n == "tip_mass_scale") return {"s"};
  if (n == "attachment_height") return {"dh"};
  if (is_effect(n)) return {};
  throw InputError("unknown effect \"" + n + "\" (see formats README sec. 5)");
}

// Scales: roughly the size that moves the MPA by a few millidegrees. The
// dimensionless ones (fractions, scales) and the sensor bias are the same
// for any spacecraft; lengths scale with the dry body's radius of gyration
// about Z and products of inertia with its axial moment (on the default
// body: about 1.4 mm, 14 mm and 0.1 kg m^2). Only the conditioning of the
// fits and the size of an unconstrained parameter's prior depend on them.
std::vector<double> effect_param_scales(const std::string& n, const Spacecraft& sc) {
  const double jzz = std::max(sc.dry_inertia(2, 2), 1e-12);
  const double gyr = std::sqrt(jzz / std::max(sc.dry_mass_kg, 1e-12));
  if (n == "fuel_asymmetry") return std::vector<double>(sc.tanks.size(), 0.01);
  if (n == "body_cm_offset") return {1e-3 * gyr, 1e-3 * gyr};
  if (n == "body_products") return {5e-5 * jzz, 5e-5 * jzz};
  if (n == "mpa_bias") return {1e-3, 1e-3};
  if (n == "boom_density_scale" || n == "tip_mass_scale") return {0.01};
  if (n == "attachment_height") return {1e-2 * gyr};
  return {};
}

bool effect_bounded(const std::string& n) {
  return n == "fuel_asymmetry" || n == "boom_density_scale" || n == "tip_mass_scale";
}

bool effect_applicable(const std::string& n, const Spacecraft& sc) {
  if (n == "fuel_asymmetry") return sc.tanks.size() >= 2;
  if (n == "boom_density_scale" || n == "attachment_height" || n == "undeployed_on_spool")
    return !sc.booms.empty();
  if (n == "tip_mass_scale" || n == "lumped_hardware") {
    for (const Boom& b : sc.booms)
      for (const Part& p : b.parts.parts)
        if (p.kind != PartKind::Rod) return true;
    return false;
  }
  return is_effect(n);
}

int effect_free_dim(const std::string& n, const Spacecraft& sc) {
  const int k = (int)effect_param_names(n, sc).size();
  return n == "fuel_asymmetry" ? std::max(0, k - 1) : k;
}

std::vector<double> full_from_free(const std::string& n, const Spacecraft& sc, const double* x) {
  const int d = effect_free_dim(n, sc);
  std::vector<double> v(x, x + d);
  if (n == "fuel_asymmetry" && !sc.tanks.empty()) {
    double s = 0;
    for (double a : v) s += a;
    v.push_back(-s);
  }
  return v;
}

Eigen::MatrixXd full_from_free_jacobian(const std::string& n, const Spacecraft& sc) {
  const int d = effect_free_dim(n, sc);
  const int k = (int)effect_param_names(n, sc).size();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(k, d);
  for (int i = 0; i < d; ++i) T(i, i) = 1;
  if (k > d)
    for (int i = 0; i < d; ++i) T(k - 1, i) = -1;
  return T;
}

static void need(const Effect& e, size_t k) {
  if (e.params.size() != k)
    throw InputError("effect " + e.name + ": " + std::to_string(k) + " parameters expected, got " +
                     std::to_string(e.params.size()));
  for (double p : e.params)
    if (!std::isfinite(p)) throw InputError("effect " + e.name + ": parameter is not finite");
}

Applied apply_effects(const Spacecraft& nominal, const std::vector<Effect>& effects) {
  Applied a;
  a.sc = nominal;
  Spacecraft& sc = a.sc;
  for (const Effect& e : effects) {
    const auto& p = e.params;
    if (e.name == "fuel_asymmetry") {
      need(e, sc.tanks.size());
      double sum = 0;
      for (double d : p) sum += d;
      if (std::fabs(sum) > 1e-9)
        throw InputError("effect fuel_asymmetry: d1..dK must sum to 0 (sum " + std::to_string(sum) +
                         ")");
      for (size_t k = 0; k < sc.tanks.size(); ++k) {
        if (!(p[k] > -1))
          throw InputError("effect fuel_asymmetry: d" + std::to_string(k + 1) + " must be > -1");
        sc.tanks[k].capacity_kg *= 1 + p[k];
      }
    } else if (e.name == "body_cm_offset") {
      need(e, 2);
      sc.dry_cm_m.x() += p[0];
      sc.dry_cm_m.y() += p[1];
    } else if (e.name == "body_products") {
      need(e, 2);
      sc.dry_inertia(0, 2) += p[0];
      sc.dry_inertia(2, 0) += p[0];
      sc.dry_inertia(1, 2) += p[1];
      sc.dry_inertia(2, 1) += p[1];
    } else if (e.name == "mpa_bias") {
      need(e, 2);
      a.bx_rad += p[0] * M_PI / 180;
      a.by_rad += p[1] * M_PI / 180;
    } else if (e.name == "boom_density_scale") {
      need(e, 1);
      if (!(p[0] > -1)) throw InputError("effect boom_density_scale: s must be > -1");
      for (Boom& b : sc.booms)
        for (Part& q : b.parts.parts)
          if (q.kind == PartKind::Rod) {  // the first rod only
            q.linear_density *= 1 + p[0];
            q.mass_kg *= 1 + p[0];
            break;
          }
    } else if (e.name == "tip_mass_scale") {
      need(e, 1);
      if (!(p[0] > -1)) throw InputError("effect tip_mass_scale: s must be > -1");
      for (Boom& b : sc.booms)
        for (Part& q : b.parts.parts)
          if (q.kind != PartKind::Rod) q.mass_kg *= 1 + p[0];
    } else if (e.name == "attachment_height") {
      need(e, 1);
      // The README shifts attachments only; spools stay where they are.
      for (Boom& b : sc.booms) b.attachment_m.z() += p[0];
    } else if (e.name == "undeployed_on_spool") {
      need(e, 0);
      a.all_undeployed = true;
    } else if (e.name == "lumped_hardware") {
      need(e, 0);
      sc.hardware_cut = HardwareCut::Lumped;
    } else if (e.name == "none") {
      need(e, 0);
    } else {
      throw InputError("unknown effect \"" + e.name + "\" (see formats README sec. 5)");
    }
  }
  return a;
}

State to_state(const Spacecraft& sc, const ObsState& s, bool all_undeployed) {
  State st = intact_state(sc, s.fuel);
  for (size_t i = 0; i < st.booms.size() && i < s.f.size(); ++i) {
    st.booms[i].fraction = s.f[i];
    if (all_undeployed && s.f[i] < 1) st.booms[i].mode = BoomMode::Undeployed;
  }
  for (int k : s.undeployed)
    if (k >= 0 && k < (int)st.booms.size()) st.booms[k].mode = BoomMode::Undeployed;
  return st;
}

Vector3d predict_mpa(const Applied& a, const ObsState& s, const SolveOptions& opt) {
  Vector3d m = solve(a.sc, to_state(a.sc, s, a.all_undeployed), opt).mpa;
  if (a.bx_rad != 0 || a.by_rad != 0) {
    // observed = R_y(by) R_x(bx) m, active right-handed rotations
    m = Eigen::AngleAxisd(a.by_rad, Vector3d::UnitY()) *
        (Eigen::AngleAxisd(a.bx_rad, Vector3d::UnitX()) * m);
    m.normalize();
  }
  return m;
}

static Eigen::Matrix3d basis_at(const Vector3d& m) {
  return Eigen::Quaterniond::FromTwoVectors(Vector3d::UnitZ(), m).toRotationMatrix();
}

Vector2d tangent_residual(const Vector3d& model, const Vector3d& obs_in) {
  const Vector3d o = obs_in.dot(model) < 0 ? Vector3d(-obs_in) : obs_in;
  const Eigen::Matrix3d R = basis_at(model);
  const Vector3d perp = o - o.dot(model) * model;
  const double s = perp.norm();
  if (s < 1e-300) return Vector2d::Zero();
  const double ang = std::atan2(s, o.dot(model));
  const Vector3d d = perp / s;
  return ang * Vector2d(d.dot(R.col(0)), d.dot(R.col(1)));
}

Vector3d tangent_offset(const Vector3d& m, double a1, double a2) {
  const Eigen::Matrix3d R = basis_at(m);
  const double ang = std::hypot(a1, a2);
  if (ang == 0) return m;
  const Vector3d d = (a1 * R.col(0) + a2 * R.col(1)) / ang;
  return (std::cos(ang) * m + std::sin(ang) * d).normalized();
}

std::string describe(const Effect& e, const Spacecraft& sc) {
  std::ostringstream os;
  os.precision(4);
  os << e.name;
  const auto names = effect_param_names(e.name, sc);
  if (!names.empty()) {
    os << "(";
    for (size_t i = 0; i < names.size() && i < e.params.size(); ++i)
      os << (i ? ", " : "") << names[i] << "=" << e.params[i];
    os << ")";
  }
  return os.str();
}

}  // namespace boomtab::diag
