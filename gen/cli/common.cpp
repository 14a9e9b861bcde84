#include "cli/common.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <thread>

#include "io/text.hpp"

namespace boomtab::cli {

namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// A validator from a check on one parsed number.
CLI::Validator number_check(std::function<bool(double)> ok, const std::string& rule,
                            const std::string& desc) {
  return CLI::Validator(
      [ok, rule](std::string& s) -> std::string {
        double v = 0;
        const std::string why = io::parse_double(s, v);
        if (!why.empty()) return io::quoted(s) + ": " + why;
        if (!ok(v)) return io::quoted(s) + ": must be " + rule;
        return "";
      },
      desc);
}

std::string list_error(const std::string& text, const std::vector<std::string>& items) {
  if (items.size() == 1 && items[0].empty()) return io::quoted(text) + ": empty, expected a list";
  for (const std::string& it : items)
    if (it.empty())
      return io::quoted(text) + ": empty item (two commas in a row, or a comma at an end)";
  return "";
}

}  // namespace

CLI::Validator number_in(double lo, double hi) {
  const std::string r = "in [" + fmt(lo) + ", " + fmt(hi) + "]";
  return number_check([lo, hi](double v) { return v >= lo && v <= hi; }, r, r);
}
CLI::Validator fraction() {
  return number_in(0, 1);
}
CLI::Validator open_fraction() {
  return number_check([](double v) { return v > 0 && v < 1; }, "in (0, 1)", "in (0, 1)");
}
CLI::Validator positive() {
  return number_check([](double v) { return v > 0; }, "> 0", "> 0");
}
CLI::Validator non_negative() {
  return number_check([](double v) { return v >= 0; }, ">= 0", ">= 0");
}
CLI::Validator finite() {
  return number_check([](double) { return true; }, "finite", "");
}

CLI::Validator integer_in(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        long long v = 0;
        const std::string why = io::parse_integer(s, lo, hi, v);
        return why.empty() ? "" : io::quoted(s) + ": " + why;
      },
      "in " + std::to_string(lo) + ".." + std::to_string(hi));
}

int default_threads() {
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

CLI::Validator threads() {
  const long long hw = default_threads(), hi = 4 * hw;
  return CLI::Validator(
      [hw, hi](std::string& s) -> std::string {
        long long v = 0;
        const std::string why = io::parse_integer(s, 1, hi, v);
        return why.empty() ? ""
                           : io::quoted(s) + ": " + why + " (up to 4 x the " + std::to_string(hw) +
                                 " hardware threads of this machine)";
      },
      "in 1.." + std::to_string(hi));
}

CLI::Validator number_list() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const auto items = io::split_list(s);
        std::string e = list_error(s, items);
        for (size_t k = 0; k < items.size() && e.empty(); ++k) {
          double v = 0;
          const std::string why = io::parse_double(items[k], v);
          if (!why.empty())
            e = "item " + std::to_string(k + 1) + " " + io::quoted(items[k]) + ": " + why;
        }
        return e;
      },
      "list");
}

CLI::Validator index_list() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const auto items = io::split_list(s);
        std::string e = list_error(s, items);
        for (size_t k = 0; k < items.size() && e.empty(); ++k) {
          long long v = 0;
          const std::string why = io::parse_integer(items[k], 1, 1000000, v);
          if (!why.empty()) e = io::quoted(items[k]) + ": " + why + " (a 1-based index)";
        }
        return e;
      },
      "list");
}

CLI::Validator non_empty() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        return s.empty() ? "empty value; leave the option out to use its default" : "";
      },
      "");
}

std::vector<double> parse_list(const std::string& text, const std::string& option) {
  const auto items = io::split_list(text);
  const std::string e = list_error(text, items);
  if (!e.empty()) throw InputError(option + ": " + e);
  std::vector<double> out;
  for (const std::string& item : items) {
    double v = 0;
    const std::string why = io::parse_double(item, v);
    if (!why.empty()) throw InputError(option + ": " + io::quoted(item) + ": " + why);
    out.push_back(v);
  }
  return out;
}

std::vector<int> parse_int_list(const std::vector<std::string>& groups, const std::string& option) {
  std::vector<int> out;
  for (const std::string& g : groups) {
    const auto items = io::split_list(g);
    const std::string e = list_error(g, items);
    if (!e.empty()) throw InputError(option + ": " + e);
    for (const std::string& item : items) {
      long long v = 0;
      const std::string why = io::parse_integer(item, -1000000, 1000000, v);
      if (!why.empty())
        throw InputError(option + ": " + io::quoted(item) + ": " + why + " (a boom index)");
      out.push_back(static_cast<int>(v));
    }
  }
  return out;
}

std::vector<double> parse_fuel_list(const std::vector<std::string>& groups,
                                    const std::string& option) {
  std::vector<double> out;
  for (const std::string& g : groups)
    for (double f : parse_list(g, option)) {
      if (!(f >= 0 && f <= 1))
        throw InputError(option + ": fill fraction " + fmt(f) + " must be in [0, 1]");
      for (double o : out)
        if (o == f) throw InputError(option + ": fill fraction " + fmt(f) + " is given twice");
      out.push_back(f);
    }
  if (out.empty()) throw InputError(option + ": no fill fraction given");
  return out;
}

void check_output_file(const std::string& option, const std::string& path) {
  struct stat st {};
  if (path.empty() || io::base_name(path).empty())
    throw InputError(option + ": " + io::quoted(path) + " names no file");
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw InputError(option + ": " + path + " is a directory, expected a file name");
  const std::string dir = io::dir_name(path);
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    throw InputError(option + ": " + path + ": the directory " + dir + " does not exist");
}

OutputDir::OutputDir(const std::string& cmd, const std::string& dir) : dir_(dir) {
  if (dir.empty()) throw InputError("output directory: empty name");
  if (io::make_directories(dir))
    std::fprintf(stderr, "boomtab: %s: created directory %s\n", cmd.c_str(),
                 io::escaped(dir).c_str());
  lock_ = std::make_unique<io::DirLock>(dir, "boomtab: " + cmd);
  // A directory the run cannot write into fails now, not after the work.
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError(dir + ": cannot write into the directory: " + std::strerror(errno));
}

void StateArgs::add_to(CLI::App* sub, bool require_fuel) {
  sub->add_option("--spacecraft", spacecraft_path,
                  "Spacecraft description (boomtab.spacecraft/1); default: the shipped one");
  auto* f = sub->add_option("--fuel", fuel, "Fuel fill fraction in [0, 1]")->check(fraction());
  if (require_fuel) f->required();
  sub->add_option("--booms", booms, "Boom fractions remaining, f1,f2,... (default: all 1)")
      ->check(number_list());
  sub->add_option("--undeployed", undeployed,
                  "1-based indices of booms that failed to deploy (default: none)")
      ->check(index_list());
  sub->add_option("--ref-boom", ref_boom, "Reference boom for phi1/phi2 (1-based)")
      ->capture_default_str()
      ->check(integer_in(1, 1000000));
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
  const auto items = io::split_list(s);
  const std::string e = list_error(s, items);
  if (!e.empty()) fail(e);
  if (items.size() != 3) fail("needs three components x,y,z, got " + io::quoted(s));
  std::vector<double> v;
  for (const std::string& item : items) {
    double x = 0;
    const std::string why = io::parse_double(item, x);
    if (!why.empty()) fail(io::quoted(item) + ": " + why);
    v.push_back(x);
  }
  return v;
}

}  // namespace boomtab::cli
