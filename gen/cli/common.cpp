#include "cli/common.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace boomtab::cli {

std::vector<double> parse_list(const std::string& text, const std::string& option) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw InputError(option + ": \"" + item + "\" is not a finite number");
    out.push_back(v);
  }
  if (out.empty()) throw InputError(option + ": expected a comma-separated list of numbers");
  return out;
}

std::vector<int> parse_int_list(const std::vector<std::string>& items, const std::string& option) {
  std::vector<int> out;
  for (const std::string& s : items) {
    std::stringstream ss(s);
    std::string item;
    while (std::getline(ss, item, ',')) {
      size_t used = 0;
      int v = 0;
      try {
        v = std::stoi(item, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != item.size())
        throw InputError(option + ": \"" + item + "\" is not a boom index");
      out.push_back(v);
    }
  }
  return out;
}

void StateArgs::add_to(CLI::App* sub, bool require_fuel) {
  sub->add_option("--spacecraft", spacecraft_path,
                  "Spacecraft description (boomtab.spacecraft/1); default: the shipped one");
  auto* f = sub->add_option("--fuel", fuel, "Fuel fill fraction in [0, 1]");
  if (require_fuel) f->required();
  sub->add_option("--booms", booms, "Boom fractions remaining, f1,f2,... (default: all 1)");
  sub->add_option("--undeployed", undeployed,
                  "1-based indices of booms that failed to deploy (default: none)");
  sub->add_option("--ref-boom", ref_boom, "Reference boom for phi1/phi2 (1-based)")
      ->capture_default_str();
}

Spacecraft StateArgs::spacecraft() const {
  return spacecraft_path.empty() ? default_spacecraft() : load_spacecraft(spacecraft_path);
}

State StateArgs::state(const Spacecraft& sc) const {
  State st = intact_state(sc, fuel);
  if (!booms.empty()) {
    const std::vector<double> f = parse_list(booms, "--booms");
    if (f.size() != sc.booms.size())
      throw InputError("--booms: " + std::to_string(f.size()) +
                       " fractions given, the spacecraft has " + std::to_string(sc.booms.size()) +
                       " booms");
    for (size_t i = 0; i < f.size(); ++i) {
      if (!(f[i] >= 0 && f[i] <= 1))
        throw InputError("--booms: fraction of boom " + std::to_string(i + 1) +
                         " must be in [0, 1]");
      st.booms[i].fraction = f[i];
    }
  }
  for (int k : parse_int_list(undeployed, "--undeployed")) {
    if (k < 1 || k > (int)sc.booms.size())
      throw InputError("--undeployed: boom " + std::to_string(k) + " does not exist (1.." +
                       std::to_string(sc.booms.size()) + ")");
    st.booms[k - 1].mode = BoomMode::Undeployed;
  }
  if (ref_boom < 1 || ref_boom > (int)sc.booms.size())
    throw InputError("--ref-boom: boom " + std::to_string(ref_boom) + " does not exist");
  return st;
}

nlohmann::json vec_json(const Vector3d& v) {
  return nlohmann::json::array({v[0], v[1], v[2]});
}

nlohmann::json mat_json(const Matrix3d& m) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) j.push_back(nlohmann::json::array({m(r, 0), m(r, 1), m(r, 2)}));
  return j;
}

nlohmann::json massprops_json(const MassProps& mp, const Tilt& t) {
  nlohmann::json j;
  j["cm_m"] = vec_json(mp.cm);
  j["inertia_kgm2"] = mat_json(mp.inertia);
  j["principal_moments_kgm2"] = vec_json(mp.moments);
  j["mpa"] = vec_json(mp.mpa);
  j["phi1_deg"] = t.phi1_deg;
  j["phi2_deg"] = t.phi2_deg;
  nlohmann::json dirs = nlohmann::json::array();
  for (const Vector3d& b : mp.boom_dirs) dirs.push_back(vec_json(b));
  j["boom_dirs"] = dirs;
  return j;
}

void print_massprops_text(const nlohmann::json& j) {
  auto v = [](const nlohmann::json& a) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "[%.9f, %.9f, %.9f]", a[0].get<double>(), a[1].get<double>(),
                  a[2].get<double>());
    return std::string(buf);
  };
  std::printf("CM (m, OCS)               %s\n", v(j["cm_m"]).c_str());
  std::printf("inertia about CM (kg m^2) %s\n", v(j["inertia_kgm2"][0]).c_str());
  std::printf("                          %s\n", v(j["inertia_kgm2"][1]).c_str());
  std::printf("                          %s\n", v(j["inertia_kgm2"][2]).c_str());
  std::printf("principal moments         %s\n", v(j["principal_moments_kgm2"]).c_str());
  std::printf("MPA                       %s\n", v(j["mpa"]).c_str());
  std::printf("phi1, phi2 (deg)          %.6f, %.6f\n", j["phi1_deg"].get<double>(),
              j["phi2_deg"].get<double>());
  for (const char* k : {"outer_iterations", "inner_iterations", "error_estimate_mas",
                        "inner_contraction", "eq16_factor"})
    if (j.contains(k)) std::printf("%-26s%s\n", k, j[k].dump().c_str());
}

std::vector<double> parse_vec3(const std::string& cmd, const std::string& s,
                               const std::string& field) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(cmd + ": " + field + ": " + what);
  };
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x))
      fail("'" + item + "' is not a finite number");
    v.push_back(x);
  }
  if (v.size() != 3) fail("needs three components x,y,z, got '" + s + "'");
  return v;
}

}  // namespace boomtab::cli
