// Serialising a TableImage to the binary table format (tables/FORMAT.md)
// that the C library (include/boomtab.h) loads, and wrapping table bytes as
// C source for targets without a file system.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tables/table_image.hpp"

namespace boomtab {

// Format version written (FORMAT.md sec. 1): 1.1 with compact pair sections,
// else 1.0.
constexpr uint16_t kTableFormatMajor = 1;
constexpr uint16_t kTableFormatMinor = 1;

// The image validated and laid out per FORMAT.md. Coefficients are stored
// as float32; monotone-flagged curves are rounded so that the stored data
// obey the loader's monotone rules exactly (sec. 5). Deterministic: the
// same image always gives the same bytes. Throws std::invalid_argument
// naming the offending field (e.g. "booms[1].severed.PHI.dy[4]") and rule.
// What the compact pair sections add to a table: their sections, their
// directory entries and the 1.1 header words.
std::size_t compact_pairs_bytes(const TableImage& img);

std::vector<uint8_t> table_bytes(const TableImage& img);

// `const unsigned char <symbol>[] = {...}; const unsigned long <symbol>_len`
// as a C99 translation unit. Throws std::invalid_argument if `symbol` is not
// a C identifier or `bytes` is empty.
std::string table_c_source(const std::vector<uint8_t>& bytes, const std::string& symbol);

// Bytes of one boom section / one pair section (FORMAT.md sec. 3, 4).
std::size_t boom_section_bytes(std::size_t n_knots, std::size_t n_parts);
std::size_t pair_section_bytes(std::size_t n_i, std::size_t n_j);

// Names used in messages and by `boomtab inspect`.
const char* table_quantity_name(int q);  // "TAU1" ... "JYZ"
const char* table_mode_name(int m);      // "severed", "undeployed"

}  // namespace boomtab
