// Shared command-line pieces: option validators and list parsing, output
// directories, spacecraft/state options and JSON output of mass properties,
// so every subcommand speaks the same words and checks its input the same way.
#pragma once
#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/files.hpp"
#include "model/solver.hpp"

namespace boomtab::cli {

constexpr double kMasRad = 4.84813681109536e-9;  // one milliarcsecond in rad
constexpr double kDeg = 180.0 / 3.14159265358979323846;

// ---------------------------------------------------------------- validators
// CLI11 checks for every numeric option of the tool.  They run on the text
// of each value before CLI11 converts it, so a bad value fails at parse
// time, before any work, with CLI11's message naming the option; nothing is
// clamped or replaced by a default.  CLI11's own Range/PositiveNumber are
// not used because they take "" as 0 and let NaN through.  Numbers follow
// io::parse_double (decimal only; 1e-310 is a number, nan/inf/1e400 are not).
CLI::Validator number_in(double lo, double hi);  // finite, lo <= x <= hi
CLI::Validator fraction();                       // [0, 1]
CLI::Validator open_fraction();                  // (0, 1)
CLI::Validator positive();                       // finite, > 0
CLI::Validator non_negative();                   // finite, >= 0
CLI::Validator finite();                         // any finite number
CLI::Validator integer_in(long long lo, long long hi);
// Worker threads: 1 .. 4 x the hardware's threads (default_threads()).
CLI::Validator threads();
int default_threads();
// Lists: "a,b,c" or "a b c" (io::split_list), no empty item, no trailing
// comma; each item a finite number (number_list) or an integer >= 1 (index_list).
CLI::Validator number_list();
CLI::Validator index_list();
// Any value but the empty one (main applies it to every option that takes a value).
CLI::Validator non_empty();

// "1,0.5,1" -> {1, 0.5, 1}; throws InputError naming the option.
std::vector<double> parse_list(const std::string& text, const std::string& option);
std::vector<int> parse_int_list(const std::vector<std::string>& items, const std::string& option);
// Fill fractions given as several values and/or lists ("0.1 0.2", "0.1,0.2"):
// each in [0, 1], none given twice.
std::vector<double> parse_fuel_list(const std::vector<std::string>& items,
                                    const std::string& option);

// An output file named by `option`: checked before any work (its directory
// exists, the path is not a directory), written later with
// io::write_file_atomic.  Throws InputError "<option>: <path>: <why>".
void check_output_file(const std::string& option, const std::string& path);

// An output directory of a command: created with its parents if missing
// (and said so on stderr), refused if it or a part of it is not a directory,
// and locked (io::DirLock) against other boomtab runs while the object lives.
class OutputDir {
 public:
  OutputDir(const std::string& cmd, const std::string& dir);
  const std::string& path() const { return dir_; }
  std::string file(const std::string& name) const { return dir_ + "/" + name; }

 private:
  std::string dir_;
  std::unique_ptr<io::DirLock> lock_;
};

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

// "x,y,z" (or "x y z") -> three finite numbers; throws "<cmd>: <field>: ...".
std::vector<double> parse_vec3(const std::string& cmd, const std::string& s,
                               const std::string& field);

nlohmann::json vec_json(const Vector3d& v);
nlohmann::json mat_json(const Matrix3d& m);
// Keys shared by `solve` and `eval`.
nlohmann::json massprops_json(const MassProps& mp, const Tilt& t);
void print_massprops_text(const nlohmann::json& j);

}  // namespace boomtab::cli
