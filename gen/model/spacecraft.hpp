// The spacecraft description (`boomtab.spacecraft/1`): an immutable model of
// the rigid central body, its fuel tanks and its radial wire booms. Read from
// JSON with every rule of the formats contract checked; errors name the file
// and the JSON path.
#pragma once
#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/boom.hpp"

namespace boomtab {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct Tank {
  Vector3d position_m = Vector3d::Zero();
  double capacity_kg = 0;
  double radius_m = 0;  // 0: point mass; > 0: uniform solid sphere
};

struct Boom {
  Vector3d attachment_m = Vector3d::Zero();
  Vector3d spool_m = Vector3d::Zero();
  BoomParts parts;
};

struct Spacecraft {
  std::string name;
  double dry_mass_kg = 0;
  Vector3d dry_cm_m = Vector3d::Zero();
  Matrix3d dry_inertia = Matrix3d::Zero();  // about the dry CM, OCS, tensor convention
  std::vector<Tank> tanks;
  std::vector<Boom> booms;
  HardwareCut hardware_cut = HardwareCut::Continuous;  // model option, not in the file

  double fuel_capacity_kg() const;
};

// Thrown for every invalid input; what() names the source, path and rule.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Bounds of a description: the file (8 booms of 16 parts take about 12 KB;
// the rest leaves room for extension keys) and the name, which becomes part
// of file names and must fit the tables' 64-byte name field with its NUL.
constexpr std::uint64_t kMaxSpacecraftBytes = 1u << 20;
constexpr std::size_t kMaxNameBytes = 63;

// Parse and validate, strictly: a duplicate key, a number that overflows a
// double or nesting deeper than 64 levels is an error naming the JSON path;
// a syntax error names the line and column.  `source` names the file in
// messages.  load_spacecraft reads a regular file of at most
// kMaxSpacecraftBytes.
Spacecraft spacecraft_from_json_text(const std::string& text, const std::string& source);
Spacecraft load_spacecraft(const std::string& path);
std::string spacecraft_to_json_text(const Spacecraft& sc);

// 64-bit FNV-1a of the canonical JSON text: the identity tables carry.
uint64_t spacecraft_hash(const Spacecraft& sc);

// The MMS geometry of the paper (Eqs. 6-7) with the calibrated body that
// ships in tables/mms-like.json; the built-in copy is used when no
// --spacecraft is given and is checked against the shipped file by a test.
Spacecraft default_spacecraft();

}  // namespace boomtab
