// Shared command-line pieces: spacecraft/state options and JSON output of
// mass properties, so every subcommand speaks the same words.
#pragma once
#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "model/solver.hpp"

namespace boomtab::cli {

constexpr double kMasRad = 4.84813681109536e-9;  // one milliarcsecond in rad
constexpr double kDeg = 180.0 / 3.14159265358979323846;

// "1,0.5,1" -> {1, 0.5, 1}; throws InputError naming the option.
std::vector<double> parse_list(const std::string& text, const std::string& option);
std::vector<int> parse_int_list(const std::vector<std::string>& items, const std::string& option);

struct StateArgs {
  std::string spacecraft_path;  // empty: the built-in default
  double fuel = -1;
  std::string booms;  // "f1,f2,..."; empty: all intact
  std::vector<std::string> undeployed;
  int ref_boom = 1;

  void add_to(CLI::App* sub, bool require_fuel);
  Spacecraft spacecraft() const;
  State state(const Spacecraft& sc) const;
};

// "x,y,z" -> three finite numbers; throws "<cmd>: <field>: ...".
std::vector<double> parse_vec3(const std::string& cmd, const std::string& s,
                               const std::string& field);

nlohmann::json vec_json(const Vector3d& v);
nlohmann::json mat_json(const Matrix3d& m);
// Keys shared by `solve` and `eval`.
nlohmann::json massprops_json(const MassProps& mp, const Tilt& t);
void print_massprops_text(const nlohmann::json& j);

}  // namespace boomtab::cli
