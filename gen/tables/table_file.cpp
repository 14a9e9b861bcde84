#include "tables/table_file.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "bt_format.h"
#include "io/files.hpp"
#include "io/text.hpp"
#include "tables/build_table.hpp"

namespace boomtab {

std::string table_failure_place(const bt_table& t) {
  static const char* const kMode[BT_MODE_COUNT] = {"severed", "undeployed"};
  static const char* const kQ[BT_Q_COUNT] = {"TAU1", "TAU2", "PHI", "CMX", "CMY", "CMZ",
                                             "JXX",  "JYY",  "JZZ", "JXY", "JXZ", "JYZ"};
  std::string s = "at byte " + std::to_string(t.fail_offset);
  if (t.fail_section == BT_SECTION_PAIR)
    s += ", pair section " + std::to_string(t.fail_index + 1);
  else if (t.fail_section == BT_SECTION_BOOM)
    s += ", boom " + std::to_string(t.fail_index + 1);
  if (t.fail_mode < BT_MODE_COUNT && t.fail_quantity < BT_Q_COUNT)
    s += std::string(", curve ") + kMode[t.fail_mode] + "." + kQ[t.fail_quantity];
  return s;
}

void load_table_file(const std::string& cmd, const std::string& path,
                     std::vector<unsigned char>& bytes, bt_table* t) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(cmd + ": " + path + ": " + what);
  };
  try {
    bytes = io::read_file_bytes(path, kMaxTableBytes, "table");
  } catch (const io::FileError& e) {
    throw std::runtime_error(cmd + ": " + e.what());
  }
  if (bytes.empty()) fail("empty file, not a table");
  const int rc = bt_table_load(t, bytes.data(), bytes.size());
  if (rc != BT_OK) fail(std::string(bt_strerror(rc)) + " (" + table_failure_place(*t) + ")");
  // FORMAT.md: text fields are UTF-8; a control character in a name would
  // reach terminals and logs through every command that prints it.
  const struct {
    const char* field;
    const char* text;
    size_t offset;
  } texts[] = {{"spacecraft_name", t->spacecraft_name, BT_HDR_SPACECRAFT_NAME},
               {"generator_version", t->generator_version, BT_HDR_GENERATOR_VERSION}};
  for (const auto& f : texts) {
    const std::string v = f.text;
    size_t at = 0;
    if (!io::valid_utf8(v, &at))
      fail(std::string(f.field) + " is not valid UTF-8 (at byte " + std::to_string(f.offset + at) +
           ")");
    if (io::has_control_char(v, &at))
      fail(std::string(f.field) + " holds a control character (at byte " +
           std::to_string(f.offset + at) + ")");
  }
}

std::vector<std::string> fuel_table_paths(const std::string& dir, const std::string& name) {
  namespace fs = std::filesystem;
  const std::string prefix = name + "-f", suffix = ".btab";
  std::vector<std::pair<double, std::string>> found;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code fe;
    if (!it->is_regular_file(fe)) continue;  // a directory or a dangling link is not a table
    const std::string f = it->path().filename().string();
    if (f.size() <= prefix.size() + suffix.size() || f.compare(0, prefix.size(), prefix) != 0 ||
        f.compare(f.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    const std::string num = f.substr(prefix.size(), f.size() - prefix.size() - suffix.size());
    char* end_num = nullptr;
    const double fuel = std::strtod(num.c_str(), &end_num);
    // Exactly the name table_stem gives that fuel ("-f0.30", not "-f.3" or "-f0.3x").
    if (end_num == num.c_str() || *end_num || !(fuel >= 0 && fuel <= 1) ||
        table_stem(name, fuel) + suffix != f)
      continue;
    found.emplace_back(fuel, (fs::path(dir) / f).string());
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> v;
  for (const auto& p : found) v.push_back(p.second);
  return v;
}

std::string hash_text(uint64_t hash) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%016llx", static_cast<unsigned long long>(hash));
  return b;
}

}  // namespace boomtab
