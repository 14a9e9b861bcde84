#include "cli/table_file.hpp"

#include "fit/build_table.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

namespace boomtab::cli {

void load_table_file(const std::string& cmd, const std::string& path, std::vector<unsigned char>& bytes,
                     bt_table* t) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(cmd + ": " + path + ": " + what); };
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open the file");
  bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (bytes.empty()) fail("empty file, not a table");
  const int rc = bt_table_load(t, bytes.data(), bytes.size());
  if (rc != BT_OK) fail(std::string(bt_strerror(rc)) + " (at byte " + std::to_string(t->fail_offset) + ")");
}

std::vector<std::string> fuel_table_paths(const std::string& dir, const std::string& name) {
  std::vector<std::string> v;
  for (int k = 1; k <= 10; k++) v.push_back(dir + "/" + table_stem(name, k / 10.0) + ".btab");
  return v;
}

std::vector<double> parse_vec3(const std::string& cmd, const std::string& s, const std::string& field) {
  auto fail = [&](const std::string& what) { throw std::runtime_error(cmd + ": " + field + ": " + what); };
  std::vector<double> v;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) {
    char* end = nullptr;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(x)) fail("'" + item + "' is not a finite number");
    v.push_back(x);
  }
  if (v.size() != 3) fail("needs three components x,y,z, got '" + s + "'");
  return v;
}

}  // namespace boomtab::cli
