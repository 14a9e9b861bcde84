#include "tables/table_file.hpp"

#include "tables/build_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace boomtab {

void load_table_file(const std::string& cmd, const std::string& path,
                     std::vector<unsigned char>& bytes, bt_table* t) {
  auto fail = [&](const std::string& what) {
    throw std::runtime_error(cmd + ": " + path + ": " + what);
  };
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open the file");
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (bytes.empty()) fail("empty file, not a table");
  const int rc = bt_table_load(t, bytes.data(), bytes.size());
  if (rc != BT_OK)
    fail(std::string(bt_strerror(rc)) + " (at byte " + std::to_string(t->fail_offset) + ")");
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
