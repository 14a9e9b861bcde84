// JSON and text writers of a locate result (locate.hpp).
#include <cmath>
#include <cstdio>

#include "locate/locate.hpp"
#include "tables/table_file.hpp"

namespace boomtab {
namespace {

constexpr double kDeg = 57.29577951308232;

const char* mode_name(int m) {
  return m == BT_MODE_SEVERED ? "severed" : "undeployed";
}
const char* mode_name(BoomMode m) {
  return m == BoomMode::Severed ? "severed" : "undeployed";
}

nlohmann::json fin(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}
nlohmann::json v2(const Eigen::Vector2d& v) {
  return nlohmann::json::array({v(0), v(1)});
}
nlohmann::json v3(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v(0), v(1), v(2)});
}

nlohmann::json provenance_json(const LocateResult& r) {
  nlohmann::json tables = nlohmann::json::array();
  for (size_t i = 0; i < r.table_files.size(); i++)
    tables.push_back({{"file", r.table_files[i]}, {"fuel_fraction", r.table_fuels[i]}});
  nlohmann::json after = nlohmann::json::array();
  for (const auto& a : r.req.after) after.push_back(v3(a));
  return {
      {"tool", r.tool_version},
      {"library_version", r.library_version},
      {"spacecraft", {{"name", r.spacecraft_name}, {"hash", hash_text(r.spacecraft_hash)}}},
      {"spacecraft_file", r.req.spacecraft_file.empty() ? nlohmann::json(nullptr)
                                                        : nlohmann::json(r.req.spacecraft_file)},
      {"tables", tables},
      {"before", v3(r.req.before)},
      {"after", after}};
}

nlohmann::json candidate_json(const bt_locate_candidate& c, const ShiftCheck& k) {
  nlohmann::json s = nlohmann::json::array();
  for (uint32_t i = 0; i < c.n_segments; i++) s.push_back({c.segment_m[i][0], c.segment_m[i][1]});
  return {{"boom", c.boom + 1},
          {"mode", mode_name(c.mode)},
          {"probability", c.probability},
          {"x_m", c.x_m},
          {"f_b", c.f_b},
          {"chi2_min", c.chi2_min},
          {"interval_m", c.n_segments == 1 ? s[0] : s},
          {"segments_merged", c.merged != 0},
          {"consistency", shift_check_json(k)}};
}

nlohmann::json pair_json(const PairResult& r) {
  nlohmann::json p;
  p["booms"] = {r.h.first + 1, r.h.second + 1};
  p["modes"] = {mode_name(r.h.mode_first), mode_name(r.h.mode_second)};
  p["probability"] = r.probability;
  // No point answer where the data cannot tell: the curve is the answer,
  // its best sample is given apart so that nobody reads it as the location.
  p["x_m"] = r.identifiable ? v2(r.x_m) : nlohmann::json(nullptr);
  p["f_b"] = r.identifiable ? v2(r.f_b) : nlohmann::json(nullptr);
  if (!r.identifiable) p["best_on_curve_m"] = v2(r.x_m);
  p["chi2_min"] = r.chi2_min;
  p["identifiable"] = r.identifiable;
  p["fisher"] = {{"rank", r.rank},
                 {"condition", fin(r.condition)},
                 {"eigenvalues_per_m2", v2(r.eigenvalues)},
                 {"sigma_m", {fin(r.sigma_m(0)), fin(r.sigma_m(1))}},
                 {"correlation", r.correlation},
                 {"weak_extent_3sigma_m", fin(r.weak_extent_m)}};
  nlohmann::json sols = nlohmann::json::array();
  for (const auto& s : r.solutions) sols.push_back(v2(s.x_m));
  p["solutions"] = sols;
  if (r.identifiable) {
    p["interval_m"] = {{r.interval_m(0, 0), r.interval_m(0, 1)},
                       {r.interval_m(1, 0), r.interval_m(1, 1)}};
  } else {
    nlohmann::json c = nlohmann::json::array();
    for (const auto& q : r.curve) c.push_back({q.xi, q.xj});
    p["consistent_curve"] = c;
  }
  return p;
}

}  // namespace

nlohmann::json locate_json(const LocateResult& r) {
  nlohmann::json j;
  j["provenance"] = provenance_json(r);
  j["fuel"] = {{"fraction", r.fuel}, {"sigma", r.fuel_sigma}, {"source", r.fuel_source}};
  j["sigma_deg"] = r.req.sigma_rad * kDeg;
  j["sigma_convention"] = "MPA 1-sigma per transverse axis per observation";
  j["model_sigma_deg"] = r.model_sigma_rad * kDeg;
  j["status"] = r.status == BT_OK ? "ok" : bt_strerror(r.status);
  j["no_break_probability"] = r.single.no_break_probability;
  j["chi2_no_break"] = r.single.chi2_no_break;
  j["shift_rad"] = {r.single.shift[0], r.single.shift[1]};
  j["consistent"] = r.consistent;
  j["candidates"] = nlohmann::json::array();
  for (uint32_t i = 0; i < r.single.n_candidates; i++)
    if (i == 0 || r.single.candidate[i].probability >= r.req.min_probability)
      j["candidates"].push_back(candidate_json(r.single.candidate[i], r.checks[i]));
  j["pairs"] = nlohmann::json::array();
  for (const auto& p : r.pairs)
    if (p.probability >= r.req.min_probability || j["pairs"].empty())
      j["pairs"].push_back(pair_json(p));
  if (r.two_boom_run || !r.two_boom_reason.empty()) {
    j["two_boom_reason"] = r.two_boom_reason;
    j["two_boom_source"] = r.two_boom_source;
    j["sequence"] = r.sequence;
  }
  if (std::isfinite(r.two_boom_probability)) j["two_boom_probability"] = r.two_boom_probability;
  j["warnings"] = r.warnings;
  return j;
}

namespace {

void text_pair(std::string& o, const PairResult& p) {
  char b[512];
  const bool id = p.identifiable;
  std::snprintf(
      b, sizeof b, "pair %d+%d %s/%s  p = %.4g  %s (%.3f, %.3f) m  chi2 %.3g  Fisher rank %d",
      p.h.first + 1, p.h.second + 1, mode_name(p.h.mode_first), mode_name(p.h.mode_second),
      p.probability, id ? "x =" : "best on curve", p.x_m(0), p.x_m(1), p.chi2_min, p.rank);
  o += b;
  if (std::isfinite(p.condition)) {
    std::snprintf(b, sizeof b, " cond %.3g", p.condition);
    o += b;
  }
  if (id)
    std::snprintf(b, sizeof b, "  3-sigma [%.3f, %.3f] x [%.3f, %.3f] m\n", p.interval_m(0, 0),
                  p.interval_m(0, 1), p.interval_m(1, 0), p.interval_m(1, 1));
  else
    std::snprintf(b, sizeof b, "  not identifiable: consistent curve of %zu points (--json)\n",
                  p.curve.size());
  o += b;
}

}  // namespace

std::string locate_text(const LocateResult& r) {
  std::string o;
  char b[768];
  auto add = [&](const char* fmt, auto... a) {
    std::snprintf(b, sizeof b, fmt, a...);
    o += b;
  };
  add("spacecraft    %s (hash %s); %s, library %s\n", r.spacecraft_name.c_str(),
      hash_text(r.spacecraft_hash).c_str(), r.tool_version.c_str(), r.library_version.c_str());
  o += "tables       ";
  for (size_t i = 0; i < r.table_files.size(); i++) {
    add(" %s (fuel %.3f)", r.table_files[i].c_str(), r.table_fuels[i]);
  }
  o += "\n";
  add("fuel          %.3f +- %.3f (%s)\n", r.fuel, r.fuel_sigma, r.fuel_source.c_str());
  add("noise         MPA %.6f deg 1-sigma per transverse axis per observation; table model %.6f "
      "deg\n",
      r.req.sigma_rad * kDeg, r.model_sigma_rad * kDeg);
  add("shift         (%.6f, %.6f) deg\n", r.single.shift[0] * kDeg, r.single.shift[1] * kDeg);
  add("no break      p = %.4g  (chi2 %.3g)\n", r.single.no_break_probability,
      r.single.chi2_no_break);
  for (uint32_t i = 0; i < r.single.n_candidates; i++) {
    const bt_locate_candidate& c = r.single.candidate[i];
    if (i > 0 && c.probability < r.req.min_probability) continue;
    add("boom %u %-10s p = %.4g  x = %.3f m  f_b = %.5f  3-sigma", c.boom + 1, mode_name(c.mode),
        c.probability, c.x_m, c.f_b);
    for (uint32_t s = 0; s < c.n_segments; s++)
      add(" [%.3f, %.3f]", c.segment_m[s][0], c.segment_m[s][1]);
    add(" m  %s (chi2 across %.3g)\n", r.checks[i].consistent ? "consistent" : "INCONSISTENT",
        r.checks[i].chi2_across);
  }
  if (!r.consistent) {
    const bt_locate_candidate& c = r.single.candidate[0];
    add("warning       %s: the break is not on boom %u alone\n",
        r.checks[0].why(static_cast<int>(c.boom) + 1).c_str(), c.boom + 1);
  }
  if (std::isfinite(r.two_boom_probability))
    add("two booms     p = %.4g  (prior %.3g)\n", r.two_boom_probability, r.req.prior_two_boom);
  if (r.two_boom_run)
    add("two booms     estimated (%s): %s\n", r.two_boom_source.c_str(), r.two_boom_reason.c_str());
  for (const auto& p : r.pairs)
    if (p.probability >= r.req.min_probability || &p == &r.pairs.front()) text_pair(o, p);
  for (const auto& w : r.warnings) add("warning       %s\n", w.c_str());
  return o;
}

}  // namespace boomtab
