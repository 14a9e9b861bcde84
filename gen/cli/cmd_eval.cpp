// `boomtab eval`: forward evaluation of a table for a boom state, through the
// C library (never the C++ model), so the tool and flight code agree.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "boomtab.h"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "io/text.hpp"
#include "tables/table_file.hpp"

namespace boomtab::cli {
namespace {

struct Args {
  std::string table, booms;
  std::vector<std::string> undeployed;
  int ref_boom = 1;
  bool json = false;
};

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("eval: " + what);
}

// Strict number: the whole text must parse.
double number(const std::string& s, const std::string& field) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end == nullptr || *end != '\0') fail(field + ": '" + s + "' is not a number");
  if (!std::isfinite(v)) fail(field + ": '" + s + "' is not finite");
  return v;
}

// "a,b" or "a b"; an empty item (a trailing or doubled comma) is refused.
std::vector<std::string> split(const std::string& s, const std::string& field) {
  const std::vector<std::string> out = io::split_list(s);
  for (const std::string& item : out)
    if (item.empty()) fail(field + ": " + io::quoted(s) + ": empty item");
  return out;
}

void run(const Args& a) {
  std::vector<unsigned char> bytes;
  bt_table t;
  load_table_file("eval", a.table, bytes, &t);
  int rc = BT_OK;

  bt_state s;
  bt_state_init(&s, t.boom_count);
  if (!a.booms.empty()) {
    const auto items = split(a.booms, "--booms");
    if (items.size() != t.boom_count)
      fail("--booms: " + std::to_string(items.size()) + " fractions given, the table has " +
           std::to_string(t.boom_count) + " booms");
    for (std::size_t k = 0; k < items.size(); k++) {
      const std::string field = "--booms item " + std::to_string(k + 1);
      const double f = number(items[k], field);
      if (f < 0 || f > 1) fail(field + ": fraction " + items[k] + " outside [0, 1]");
      s.boom[k].fraction = f;
    }
  }
  for (const auto& group : a.undeployed)
    for (const auto& item : split(group, "--undeployed")) {
      const double k = number(item, "--undeployed");
      if (k != std::floor(k) || k < 1 || k > t.boom_count)
        fail("--undeployed: '" + item + "' is not a boom index 1.." + std::to_string(t.boom_count));
      s.boom[static_cast<int>(k) - 1].mode = BT_MODE_UNDEPLOYED;
    }
  if (a.ref_boom < 1 || static_cast<uint32_t>(a.ref_boom) > t.boom_count)
    fail("--ref-boom: " + std::to_string(a.ref_boom) + " is not a boom index 1.." +
         std::to_string(t.boom_count));
  s.ref_boom = static_cast<uint32_t>(a.ref_boom - 1);

  bt_eval_result r;
  rc = bt_eval(&t, &s, &r);
  if (rc != BT_OK) fail(a.table + ": " + bt_strerror(rc));

  nlohmann::json j;
  j["cm_m"] = {r.cm_m[0], r.cm_m[1], r.cm_m[2]};
  for (int i = 0; i < 3; i++)
    j["inertia_kgm2"].push_back({r.inertia[i][0], r.inertia[i][1], r.inertia[i][2]});
  j["principal_moments_kgm2"] = {r.principal_moments[0], r.principal_moments[1],
                                 r.principal_moments[2]};
  j["mpa"] = {r.mpa[0], r.mpa[1], r.mpa[2]};
  j["phi1_deg"] = r.phi1_deg;
  j["phi2_deg"] = r.phi2_deg;
  j["ref_boom"] = a.ref_boom;
  j["booms_shortened"] = r.n_shortened;
  if (a.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("cm_m                    %.9f %.9f %.9f\n", r.cm_m[0], r.cm_m[1], r.cm_m[2]);
  for (int i = 0; i < 3; i++)
    std::printf("%s%12.6f %12.6f %12.6f\n",
                i ? "                        " : "inertia_kgm2            ", r.inertia[i][0],
                r.inertia[i][1], r.inertia[i][2]);
  std::printf("principal_moments_kgm2  %.6f %.6f %.6f\n", r.principal_moments[0],
              r.principal_moments[1], r.principal_moments[2]);
  std::printf("mpa                     %.12f %.12f %.12f\n", r.mpa[0], r.mpa[1], r.mpa[2]);
  std::printf("phi1_deg                %.6f   (about boom %d)\n", r.phi1_deg, a.ref_boom);
  std::printf("phi2_deg                %.6f\n", r.phi2_deg);
}

}  // namespace

void add_eval(CLI::App& app) {
  auto* sub =
      app.add_subcommand("eval", "Mass properties for a boom state, from a table (C library)");
  auto a = std::make_shared<Args>();
  sub->add_option("--table", a->table, "table file (.btab)")->required();
  sub->add_option("--booms", a->booms, "fractions remaining f1,f2,... (default: all 1)")
      ->check(number_list());
  sub->add_option("--undeployed", a->undeployed,
                  "1-based booms that failed to deploy (K or K1,K2; default: none)")
      ->check(index_list());
  sub->add_option("--ref-boom", a->ref_boom, "reference boom for phi1/phi2 (1-based)")
      ->capture_default_str()
      ->check(integer_in(1, 1000000));
  sub->add_flag("--json", a->json, "print JSON");
  sub->callback([a] { run(*a); });
}

}  // namespace boomtab::cli
