// `boomtab inspect T`: what a table holds, read through the C library so the
// tool shows exactly what flight code would see.
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "boomtab.h"
#include "cli/commands.hpp"
#include "model/spacecraft.hpp"
#include "tables/budget.hpp"
#include "tables/pair_compact.hpp"
#include "tables/table_file.hpp"

namespace boomtab::cli {
namespace {

const char* kModeName[2] = {"severed", "undeployed"};
constexpr std::size_t kSingleBreakGoal = 16384;  // the shipped spacecraft's single-break section

// Each budget the table carries against the project's goal for it.
nlohmann::json budget_json(const bt_table& t) {
  const BudgetGoals g;
  const double got[BC_COUNT] = {t.budget.tilt_deg, t.budget.cm_m, t.budget.inertia_rel,
                                t.budget.pair_tilt_deg};
  nlohmann::json b = nlohmann::json::array();
  for (int c = 0; c < BC_COUNT; ++c) {
    if (c == BC_PAIR_TILT && t.pair_count == 0 && t.compact_count == 0) continue;
    // compact pair grids are built to the tighter goal of CompactPairOptions
    const double goal = c == BC_PAIR_TILT && t.compact_count > 0
                            ? std::min(budget_goal(g, c), CompactPairOptions{}.tilt_goal_deg)
                            : budget_goal(g, c);
    b.push_back({{"quantity", budget_class_name(c)},
                 {"unit", budget_class_unit(c)},
                 {"achieved", got[c]},
                 {"goal", goal},
                 {"met", got[c] <= goal}});
  }
  return b;
}

nlohmann::json describe(const bt_table& t, const std::string& path) {
  nlohmann::json j;
  const std::string hash = hash_text(t.spacecraft_hash);
  j["file"] = path;
  j["format_version"] = std::to_string(t.version_major) + "." + std::to_string(t.version_minor);
  j["total_bytes"] = t.size;
  j["header_bytes"] = t.header_bytes;
  j["crc32"] = t.crc32;
  j["spacecraft_name"] = t.spacecraft_name;
  j["spacecraft_hash"] = hash;
  j["generator_version"] = t.generator_version;
  j["fuel_fraction"] = t.fuel_fraction;
  j["total_mass_kg"] = t.total_mass_kg;
  j["budget"] = {{"tilt_deg", t.budget.tilt_deg},
                 {"cm_m", t.budget.cm_m},
                 {"inertia_rel", t.budget.inertia_rel},
                 {"pair_tilt_deg", t.budget.pair_tilt_deg},
                 {"samples", t.budget.samples}};
  j["budget_goals"] = budget_json(t);
  std::size_t single = 0;
  for (uint32_t b = 0; b < t.boom_count; b++) {
    const bt_boom_view& v = t.boom[b];
    single += v.section_bytes;
    j["booms"].push_back(
        {{"boom", b + 1},
         {"offset", v.section_offset},
         {"bytes", v.section_bytes},
         {"knots", v.n_knots},
         {"parts", v.n_parts},
         {"length_m", v.length_m},
         {"attachment_m", {v.attachment_m[0], v.attachment_m[1], v.attachment_m[2]}}});
  }
  std::size_t pairs = 0;
  j["pairs"] = nlohmann::json::array();
  for (uint32_t p = 0; p < t.pair_count; p++) {
    const bt_pair_view& v = t.pair[p];
    pairs += v.section_bytes;
    j["pairs"].push_back({{"booms", {v.boom_i + 1, v.boom_j + 1}},
                          {"modes", {kModeName[v.mode_i], kModeName[v.mode_j]}},
                          {"grid", {v.n_i, v.n_j}},
                          {"offset", v.section_offset},
                          {"bytes", v.section_bytes}});
  }
  std::size_t compact = 0;
  j["compact_pairs"] = nlohmann::json::array();
  for (uint32_t p = 0; p < t.compact_count; p++) {
    const bt_compact_view& v = t.compact[p];
    compact += v.section_bytes;
    j["compact_pairs"].push_back({{"booms", {v.boom_i + 1, v.boom_j + 1}},
                                  {"modes", {kModeName[v.mode_i], kModeName[v.mode_j]}},
                                  {"rank", v.rank},
                                  {"offset", v.section_offset},
                                  {"bytes", v.section_bytes}});
  }
  j["compact_pair_bytes"] = compact;
  j["single_break_bytes"] = single;
  // The size goal is the shipped spacecraft's; other spacecraft have none.
  const bool shipped = t.spacecraft_hash == spacecraft_hash(default_spacecraft());
  j["single_break_goal_bytes"] =
      shipped ? nlohmann::json(kSingleBreakGoal) : nlohmann::json(nullptr);
  j["pair_bytes"] = pairs;
  return j;
}

void print_text(const nlohmann::json& j) {
  std::printf("table              %s\n", j["file"].get<std::string>().c_str());
  std::printf("format             %s, %zu bytes (header %u), crc32 0x%08x\n",
              j["format_version"].get<std::string>().c_str(), j["total_bytes"].get<std::size_t>(),
              j["header_bytes"].get<unsigned>(), j["crc32"].get<unsigned>());
  std::printf("spacecraft         %s (hash %s)\n", j["spacecraft_name"].get<std::string>().c_str(),
              j["spacecraft_hash"].get<std::string>().c_str());
  std::printf("generator          %s\n", j["generator_version"].get<std::string>().c_str());
  std::printf("fuel fraction      %.6g\ntotal mass         %.9g kg\n",
              j["fuel_fraction"].get<double>(), j["total_mass_kg"].get<double>());
  std::printf(
      "error budget       measured by the generator on %u check points, against the goals\n",
      j["budget"]["samples"].get<unsigned>());
  for (const auto& b : j["budget_goals"])
    std::printf("  %-16s %9.2e %-3s  goal %-7.0e %s\n", b["quantity"].get<std::string>().c_str(),
                b["achieved"].get<double>(), b["unit"].get<std::string>().c_str(),
                b["goal"].get<double>(), b["met"].get<bool>() ? "ok" : "MISSED");
  const auto& sg = j["single_break_goal_bytes"];
  if (sg.is_null())
    std::printf("single-break       %zu bytes\n", j["single_break_bytes"].get<std::size_t>());
  else
    std::printf(
        "single-break       %zu bytes (goal <= %zu for the shipped spacecraft: %s)\n",
        j["single_break_bytes"].get<std::size_t>(), sg.get<std::size_t>(),
        j["single_break_bytes"].get<std::size_t>() <= sg.get<std::size_t>() ? "ok" : "MISSED");
  for (const auto& s : j["booms"])
    std::printf("  boom %u           %6u bytes at %6u: %u knots, %u parts, L = %.6g m\n",
                s["boom"].get<unsigned>(), s["bytes"].get<unsigned>(), s["offset"].get<unsigned>(),
                s["knots"].get<unsigned>(), s["parts"].get<unsigned>(),
                s["length_m"].get<double>());
  std::printf("pair grids         %zu (%zu bytes)\n", j["pairs"].size(),
              j["pair_bytes"].get<std::size_t>());
  for (const auto& s : j["pairs"])
    std::printf("  booms %u,%u %-10s/%-10s %3ux%-3u %6u bytes at %u\n",
                s["booms"][0].get<unsigned>(), s["booms"][1].get<unsigned>(),
                s["modes"][0].get<std::string>().c_str(), s["modes"][1].get<std::string>().c_str(),
                s["grid"][0].get<unsigned>(), s["grid"][1].get<unsigned>(),
                s["bytes"].get<unsigned>(), s["offset"].get<unsigned>());
  std::printf("compact pair grids %zu (%zu bytes; two-boom tilt only)\n", j["compact_pairs"].size(),
              j["compact_pair_bytes"].get<std::size_t>());
  for (const auto& s : j["compact_pairs"])
    std::printf("  booms %u,%u %-10s/%-10s rank %u %6u bytes at %u\n",
                s["booms"][0].get<unsigned>(), s["booms"][1].get<unsigned>(),
                s["modes"][0].get<std::string>().c_str(), s["modes"][1].get<std::string>().c_str(),
                s["rank"].get<unsigned>(), s["bytes"].get<unsigned>(), s["offset"].get<unsigned>());
}

}  // namespace

void add_inspect(CLI::App& app) {
  auto* sub = app.add_subcommand("inspect",
                                 "Print a table's header, sections, knot counts and error budget");
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  sub->add_option("table", *path, "table file (.btab)")->required();
  sub->add_flag("--json", *json, "print JSON");
  sub->callback([path, json] {
    std::vector<unsigned char> bytes;
    bt_table t;
    load_table_file("inspect", *path, bytes, &t);
    const nlohmann::json j = describe(t, *path);
    if (*json)
      std::printf("%s\n", j.dump(2).c_str());
    else
      print_text(j);
  });
}

}  // namespace boomtab::cli
