#pragma once
#include <string>

#include "model/spacecraft.hpp"

namespace boomtab::cli {
// Times bt_eval / bt_invert / bt_table_load on a table against the full
// model solve and table generation, in the same run; prints ratios.
void bench_library(const Spacecraft& sc, const std::string& table_path);
}  // namespace boomtab::cli
