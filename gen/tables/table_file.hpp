// Reading table files through the C library (bt_table_load), for every
// command and study that evaluates tables, so they report errors the same way.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "boomtab.h"

namespace boomtab {

// The largest table the format allows (tables/FORMAT.md with the limits of
// boomtab.h): the largest header, a full directory, BT_MAX_BOOMS boom
// sections of BT_MAX_KNOTS knots and BT_MAX_PARTS parts, BT_MAX_PAIRS pair
// grids of BT_MAX_GRID x BT_MAX_GRID nodes, and the CRC (370,878,084 bytes).
constexpr std::uint64_t kMaxTableHeaderBytes = 4096;
constexpr std::uint64_t kMaxTableBytes =
    kMaxTableHeaderBytes + 8ull * (BT_MAX_BOOMS + BT_MAX_PAIRS) +
    BT_MAX_BOOMS * (72ull + 8ull * BT_MAX_PARTS + 200ull * BT_MAX_KNOTS) +
    BT_MAX_PAIRS * (24ull + 16ull * BT_MAX_GRID + 176ull * BT_MAX_GRID * BT_MAX_GRID) + 4;

// Reads `path` (a regular file of at most kMaxTableBytes, checked before
// it is read) into `bytes` and loads it into `t` as a view of those bytes
// (keep `bytes` alive as long as `t`).  Beyond the library's checks, the
// text fields must be UTF-8 without control characters.  Throws
// std::runtime_error "<cmd>: <path>: <rule> (at byte N, boom K, curve C)"
// for a missing, empty, oversized or non-regular file or an invalid table.
void load_table_file(const std::string& cmd, const std::string& path,
                     std::vector<unsigned char>& bytes, bt_table* t);

// Where bt_table_load stopped: "at byte N[, boom K | pair section P][, curve
// severed.PHI]" from t.fail_offset, fail_section, fail_index, fail_mode and fail_quantity.
std::string table_failure_place(const bt_table& t);

// The tables of spacecraft `name` in `dir`: every file named exactly as
// tables/build_table's table_stem names a table of that spacecraft at some
// fuel (`<name>-fF.FF.btab`, F.FF in [0, 1]), whatever fuels they are,
// sorted by fuel.  Only regular files (or links to them); none (or no
// directory) gives an empty list.  The contents are not read (load_table_file checks them).
std::vector<std::string> fuel_table_paths(const std::string& dir, const std::string& name);

// A spacecraft hash as printed everywhere: "0x" and 16 hex digits.
std::string hash_text(uint64_t hash);

}  // namespace boomtab
