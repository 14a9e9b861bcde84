// Reading table files through the C library (bt_table_load), for every
// command and study that evaluates tables, so they report errors the same way.
#pragma once
#include <string>
#include <vector>

#include "boomtab.h"

namespace boomtab {

// Reads `path` into `bytes` and loads it into `t` as a view of those bytes
// (keep `bytes` alive as long as `t`). Throws std::runtime_error
// "<cmd>: <path>: <rule>" for a missing or empty file or an invalid table.
void load_table_file(const std::string& cmd, const std::string& path,
                     std::vector<unsigned char>& bytes, bt_table* t);

// The tables `make tables` writes for spacecraft `name` into `dir`, one per
// fuel fill fraction 0.1, 0.2, ..., 1.0 (named by tables/build_table's
// table_stem), in ascending fuel; the files need not exist.
std::vector<std::string> fuel_table_paths(const std::string& dir, const std::string& name);

}  // namespace boomtab
