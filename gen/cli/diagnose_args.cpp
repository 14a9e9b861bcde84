#include "cli/diagnose_args.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "cli/common.hpp"
#include "model/spacecraft.hpp"

namespace boomtab::cli {

void check_finite(double v, const std::string& option) {
  if (!std::isfinite(v)) throw InputError(option + ": must be a finite number");
}

void check_range(double v, double lo, double hi, const std::string& option) {
  check_finite(v, option);
  if (v < lo || v > hi)
    throw InputError(option + ": " + std::to_string(v) + " is outside [" + std::to_string(lo) +
                     ", " + std::to_string(hi) + "]");
}

namespace {

// Items of a comma-separated list; none may be empty.
std::vector<std::string> items_of(const std::string& text, const std::string& option) {
  std::vector<std::string> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (item.empty())
      throw InputError(option + ": \"" + text +
                       "\" has an empty item (\",,\", or a comma at "
                       "the start or the end)");
    out.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

std::vector<std::string> name_list(const std::string& text, const std::string& option) {
  const std::vector<std::string> items = items_of(text, option);
  for (size_t i = 0; i < items.size(); ++i)
    if (std::find(items.begin(), items.begin() + long(i), items[i]) != items.begin() + long(i))
      throw InputError(option + ": \"" + items[i] + "\" is listed twice");
  return items;
}

namespace {

double number(const std::string& item, const std::string& option) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(item.c_str(), &end);
  if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v))
    throw InputError(option + ": \"" + item + "\" is not a finite number");
  return v;
}

}  // namespace

std::vector<double> number_pair(const std::string& text, const std::string& option) {
  const std::vector<std::string> items = items_of(text, option);
  if (items.size() != 2) throw InputError(option + ": expected lo,hi");
  return {number(items[0], option), number(items[1], option)};
}

std::vector<int> count_list(const std::string& text, const std::string& option) {
  std::vector<int> out;
  for (const auto& item : items_of(text, option)) {
    const double v = number(item, option);
    if (v != std::floor(v) || v < 1 || v > 1e7)
      throw InputError(option + ": \"" + item + "\" is not a count in 1..10000000");
    out.push_back(int(v));
  }
  return out;
}

}  // namespace boomtab::cli
