// Option checks of the diagnosis commands (diagnose, validate-diagnosis,
// bench-diagnose, synth): every numeric option in its range, lists without
// empty items, nothing clamped or defaulted silently. Each throws
// InputError naming the option and the rule.
#pragma once
#include <string>
#include <vector>

namespace boomtab::cli {

// A finite number (CLI11 takes "nan" and "inf" for a double).
void check_finite(double v, const std::string& option);
void check_range(double v, double lo, double hi, const std::string& option);
// "a,b,c": no empty item (",," or a trailing comma), no item twice.
std::vector<std::string> name_list(const std::string& text, const std::string& option);
// "lo,hi" with two finite numbers.
std::vector<double> number_pair(const std::string& text, const std::string& option);
// "100,1000" positive integers.
std::vector<int> count_list(const std::string& text, const std::string& option);

}  // namespace boomtab::cli
