// Reading table files through the C library (bt_table_load), for every
// command and study that evaluates tables, so they report errors the same way.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "boomtab.h"

namespace boomtab {

// Reads `path` into `bytes` and loads it into `t` as a view of those bytes
// (keep `bytes` alive as long as `t`). Throws std::runtime_error
// "<cmd>: <path>: <rule>" for a missing or empty file or an invalid table.
void load_table_file(const std::string& cmd, const std::string& path,
                     std::vector<unsigned char>& bytes, bt_table* t);

// The tables of spacecraft `name` in `dir`: every file named exactly as
// tables/build_table's table_stem names a table of that spacecraft at some
// fuel (`<name>-fF.FF.btab`, F.FF in [0, 1]), whatever fuels they are,
// sorted by fuel.  Only regular files (or links to them); none (or no
// directory) gives an empty list.  The contents are not read (load_table_file checks them).
std::vector<std::string> fuel_table_paths(const std::string& dir, const std::string& name);

// A spacecraft hash as printed everywhere: "0x" and 16 hex digits.
std::string hash_text(uint64_t hash);

}  // namespace boomtab
