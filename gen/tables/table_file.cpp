#include "tables/table_file.hpp"

#include "tables/build_table.hpp"

#include <cmath>
#include <cstdlib>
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
  std::vector<std::string> v;
  for (int k = 1; k <= 10; k++) v.push_back(dir + "/" + table_stem(name, k / 10.0) + ".btab");
  return v;
}

}  // namespace boomtab
