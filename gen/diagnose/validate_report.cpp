// Text and JSON of a validation run (validate.hpp).
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <map>

#include "diagnose/next_obs.hpp"
#include "diagnose/oov.hpp"
#include "diagnose/regimes.hpp"
#include "diagnose/report.hpp"
#include "diagnose/validate.hpp"

#include "io/text.hpp"

namespace boomtab::diag {

namespace {

using io::fmt;

std::string pct(int a, int b) {
  return fmt("%5.1f %% (%d/%d)", b ? 100.0 * a / b : 0.0, a, b);
}

std::string verdict_text(const SetResult& r) {
  if (!r.ok) return "error";
  std::string v = r.d.verdict.effect;
  if (!r.d.verdict.confused_with.empty()) {
    v += " [~";
    for (const auto& c : r.d.verdict.confused_with) v += " " + c;
    v += "]";
  }
  for (const auto& a : r.d.added()) v += " + " + a;
  if (!r.d.verdict.explained) v += " (not explained)";
  return v;
}

void confusion(std::string& out, const ValidationResult& res) {
  std::vector<std::string> cols = effect_names();
  cols.push_back("error");
  std::map<std::string, std::map<std::string, int>> cm;
  for (const auto& r : res.sets)
    if (r.kind == "single" || r.kind == "none")
      cm[r.kind == "none" ? "none" : r.truth.vocab[0].name][r.ok ? r.d.verdict.effect : "error"]++;
  out += "\nconfusion matrix (rows: withheld effect, columns: verdict)\n" + fmt("%-20s", "");
  for (const auto& c : cols) out += fmt(" %6s", c.substr(0, 6).c_str());
  out += "\n";
  for (const auto& t : effect_names()) {
    if (!cm.count(t)) continue;
    out += fmt("%-20s", t.c_str());
    for (const auto& c : cols) out += fmt(" %6d", cm[t][c]);
    out += "\n";
  }
}

void detection(std::string& out, const ValidationResult& res) {
  struct Bin {
    const char* name;
    double lo, hi;
    int n = 0, found = 0, exact = 0;
  };
  std::vector<Bin> bins{{"<10", 0, 10},
                        {"10-30", 10, 30},
                        {"30-100", 30, 100},
                        {"100-300", 100, 300},
                        {">300", 300, 1e300}};
  std::map<std::string, std::array<int, 3>> by_type, per_effect;
  int can = 0, can_exact = 0, cannot = 0, cannot_found = 0;
  for (const auto& r : res.sets) {
    if (r.kind != "single") continue;
    for (auto& b : bins)
      if (r.gap >= b.lo && r.gap < b.hi) {
        b.n++;
        b.found += found_single(r);
        b.exact += exact_single(r);
      }
    if (r.gap < 30) continue;
    auto& t = by_type[std::string(r.narrow ? "narrow fuel band" : "spread fuel") + ", " +
                      (r.broken_heavy ? "many broken" : "intact-heavy")];
    auto& e = per_effect[r.truth.vocab[0].name];
    for (auto* s : {&t, &e}) {
      (*s)[0]++;
      (*s)[1] += found_single(r);
      (*s)[2] += exact_single(r);
    }
    const bool tells = !r.ok || r.d.verdict.confused_with.empty();
    can += tells;
    can_exact += tells && exact_single(r);
    cannot += !tells;
    cannot_found += !tells && found_single(r);
  }
  out +=
      fmt("\ndetection vs noise-free gap chi2 (single-effect sets, sigma %.3g deg)\n", kSigmaDeg);
  out += fmt("  %-8s %4s  %-20s %-20s\n", "chi2", "n", "found", "exact");
  for (const auto& b : bins)
    if (b.n)
      out += fmt("  %-8s %4d  %-20s %-20s\n", b.name, b.n, pct(b.found, b.n).c_str(),
                 pct(b.exact, b.n).c_str());
  out += "\nby data-set type, gap chi2 >= 30: found / exact\n";
  for (const auto& [k, s] : by_type)
    out +=
        fmt("  %-34s %-20s %-20s\n", k.c_str(), pct(s[1], s[0]).c_str(), pct(s[2], s[0]).c_str());
  out += "\nper effect, gap chi2 >= 30: found / exact\n";
  for (const auto& [k, s] : per_effect)
    out +=
        fmt("  %-20s %-20s %-20s\n", k.c_str(), pct(s[1], s[0]).c_str(), pct(s[2], s[0]).c_str());
  out += fmt("\nwhere the data can tell (verdict confused with nothing): exact %s\n",
             pct(can_exact, can).c_str());
  out += fmt("where they cannot (verdict confused with others): the truth among them %s\n",
             pct(cannot_found, cannot).c_str());
}

void oov_table(std::string& out, const ValidationResult& res) {
  std::map<std::string, std::array<int, 4>> t;  // n >= 300, flagged; n < 300, flagged
  // beyond the vocabulary: < 10, 10-30, 30-100, >= 100 (n, flagged); all
  // sets, then those at gap chi2 >= 300 (the goal's population)
  std::array<int, 8> part{}, part300{};
  int epoch_n = 0, epoch_in = 0, quiet_n = 0, quiet_bound = 0;
  for (const auto& r : res.sets) {
    if (r.kind != "oov") continue;
    if (r.ok && !flagged(r)) {  // explained: does its hidden-gap bound cover what is left?
      ++quiet_n;
      quiet_bound += r.d.adequacy.hidden_chi2_95 >= r.beyond_vocab;
    }
    auto& s = t[r.truth.oov];
    const int big = r.gap >= 300 ? 0 : 2;
    s[big]++;
    s[big + 1] += flagged(r);
    const double bv = r.beyond_vocab;
    const int b = bv < 10 ? 0 : bv < 30 ? 2 : bv < 100 ? 4 : 6;
    part[b]++;
    part[b + 1] += flagged(r);
    if (r.gap >= 300) {
      part300[b]++;
      part300[b + 1] += flagged(r);
    }
    if (r.truth.oov == "late_cm_shift" && r.ok && r.gap >= 300) {
      // the nominal gap's change in size: when the offset appeared
      const ChangePoint& c = r.d.gap.time.size;
      const double e = r.truth.t0 + r.truth.oov_params[2] * (r.truth.t1 - r.truth.t0);
      ++epoch_n;
      epoch_in += c.found && e >= c.epoch_lo && e <= c.epoch_hi;
    }
  }
  if (t.empty()) return;
  out += "\nout of vocabulary: flagged \"not explained\" (gap chi2 >= 300 / < 300)\n";
  for (const auto& [k, s] : t)
    out += fmt("  %-20s %-20s %-20s  %s\n", k.c_str(), pct(s[1], s[0]).c_str(),
               pct(s[3], s[2]).c_str(), oov_effect(k).what.c_str());
  auto bins = [&](const std::array<int, 8>& p) {
    return "< 10 " + pct(p[1], p[0]) + ", 10-30 " + pct(p[3], p[2]) + ", 30-100 " +
           pct(p[5], p[4]) + ", >= 100 " + pct(p[7], p[6]);
  };
  out +=
      "  by the part of the gap beyond the vocabulary (noise-free chi2 of the truth against the\n"
      "  closest vocabulary model):\n    all sets      " +
      bins(part) + "\n    gap >= 300    " + bins(part300) + "\n";
  out +=
      fmt("  explained: the hidden-gap bound (95 %%) at least the part beyond the vocabulary %s\n",
          pct(quiet_bound, quiet_n).c_str());
  out += fmt("  late_cm_shift, gap >= 300: true epoch inside the reported interval %s\n",
             pct(epoch_in, epoch_n).c_str());
}

void next_table(std::string& out, const ValidationResult& res) {
  // [0]: every confused set; [1] / [2]: plans that reach / do not reach an
  // expected |dBIC| of kPlanBic against every alternative within
  // kMaxFurtherRows rows; [3] .. [5]: the same at gap chi2 >= 30 (the goal's
  // population).
  int tried[6] = {}, sep[6] = {}, ex = 0, rows = 0;
  for (const auto& r : res.sets)
    if (r.next_tried) {
      const int k = r.d.next.separates_all ? 1 : 2;
      for (int i : {0, k, 3, 3 + k}) {
        if (i >= 3 && !(r.gap >= 30)) continue;
        ++tried[i];
        sep[i] += r.next_separated;
      }
      ex += r.next_exact;
      rows += r.next_rows;
    }
  if (!tried[0]) return;
  out += fmt(
      "\nwhat to observe next (confused in-vocabulary sets, the recommended rows added): "
      "separated %s, then exact %s, %.1f rows added on average\n"
      "  plans that reach an expected |dBIC| of %.0f: separated %s; plans out of reach "
      "(%d rows): %s\n"
      "  gap chi2 >= 30: separated %s; plans that reach %s; out of reach %s\n",
      pct(sep[0], tried[0]).c_str(), pct(ex, tried[0]).c_str(), double(rows) / tried[0], kPlanBic,
      pct(sep[1], tried[1]).c_str(), kMaxFurtherRows, pct(sep[2], tried[2]).c_str(),
      pct(sep[3], tried[3]).c_str(), pct(sep[4], tried[4]).c_str(), pct(sep[5], tried[5]).c_str());
}

bool failed(const SetResult& r) {
  if (!r.ok) return true;
  if (r.kind == "single") return r.gap >= 30 && !exact_single(r);
  if (r.kind == "none") return !r.d.verdict.members.empty() || flagged(r);
  if (r.kind == "two")
    return !(found_effect(r, r.truth.vocab[0].name) && found_effect(r, r.truth.vocab[1].name));
  return r.gap >= 300 && !flagged(r);
}

void misses(std::string& out, const Spacecraft& sc, const ValidationResult& res) {
  out += "\nmisses (single and OOV at gap >= 30 / 300, none, two) and failures\n";
  for (const auto& r : res.sets) {
    if (!failed(r)) continue;
    out += fmt("  %-6s gap %8.1f%s n=%2d %s %s  truth %s -> %s%s%s\n", r.kind.c_str(), r.gap,
               r.beyond_vocab >= 0 ? fmt(" (beyond %.0f)", r.beyond_vocab).c_str() : "", r.n,
               r.narrow ? "narrow" : "spread", r.broken_heavy ? "broken" : "intact",
               r.truth.describe(sc).c_str(), verdict_text(r).c_str(),
               r.ok ? "" : "  error: ", r.error.c_str());
  }
}

}  // namespace

std::string validation_report(const Spacecraft& sc, const ValidationResult& res) {
  std::string out;
  if (!res.sets_dir.empty())
    out +=
        fmt("validate-diagnosis: %zu data sets from %s (scored against their truth files), "
            "spacecraft %s (%s)\n",
            res.sets.size(), res.sets_dir.c_str(), res.spacecraft.c_str(),
            hex_hash(res.spacecraft_hash).c_str());
  else
    out +=
        fmt("validate-diagnosis: %zu data sets (seed %llu%s), spacecraft %s (%s), sigma %.3g "
            "deg per axis, 20-60 rows each\n",
            res.sets.size(), (unsigned long long)res.seed, res.quick ? ", quick" : "",
            res.spacecraft.c_str(), hex_hash(res.spacecraft_hash).c_str(), kSigmaDeg);
  confusion(out, res);
  detection(out, res);
  oov_table(out, res);
  next_table(out, res);
  out += "\ngoals\n";
  for (const auto& g : res.goals)
    out += fmt("  %-50s %-20s goal %s %4.0f %%  %s\n", g.what.c_str(), pct(g.a, g.b).c_str(),
               g.at_most ? "<=" : ">=", 100 * g.need, g.met() ? "met" : "MISSED");
  misses(out, sc, res);
  if (res.diag60_s[0] > 0)
    out +=
        fmt("\ntiming: diagnose of 60 observations, whole vocabulary: %.3f s (1 thread), %.3f s "
            "(2 threads); one full model solve %.2f us; ratio diagnose/solve %.3g (2 threads); "
            "goal < 1 s %s\n",
            res.diag60_s[0], res.diag60_s[1], res.solve_us, res.diag60_s[1] / (res.solve_us * 1e-6),
            res.diag60_s[1] < 1 ? "met" : "MISSED");
  out += fmt("validation wall time %.1f s on %d threads\n", res.wall_s, res.threads);
  for (const auto& p : res.plots) out += "plot: " + p + "\n";
  return out;
}

nlohmann::json validation_json(const Spacecraft& sc, const ValidationResult& res) {
  nlohmann::json sets = nlohmann::json::array(), goals = nlohmann::json::array();
  for (const auto& r : res.sets)
    sets.push_back({{"index", r.index},
                    {"kind", r.kind},
                    {"file", r.file},
                    {"seed", r.spec.seed},
                    {"targets", r.spec.targets},
                    {"truth", r.truth.describe(sc)},
                    {"n", r.n},
                    {"narrow", r.narrow},
                    {"broken_heavy", r.broken_heavy},
                    {"gap_chi2", r.gap},
                    {"gap_chi2_each", r.gap_each},
                    {"remaining_gap_chi2", r.remaining_gap},
                    {"beyond_vocabulary_chi2", r.beyond_vocab},
                    {"error", r.error},
                    {"next",
                     {{"tried", r.next_tried},
                      {"separated", r.next_separated},
                      {"exact", r.next_exact},
                      {"rows", r.next_rows},
                      {"verdict", r.next_verdict},
                      {"error", r.next_error}}},
                    {"diagnosis", r.ok ? to_json(sc, r.d) : nlohmann::json(nullptr)}});
  for (const auto& g : res.goals)
    goals.push_back({{"goal", g.what},
                     {"a", g.a},
                     {"b", g.b},
                     {"need", g.need},
                     {"at_most", g.at_most},
                     {"met", g.met()}});
  return {{"spacecraft", res.spacecraft},
          {"spacecraft_hash", hex_hash(res.spacecraft_hash)},
          {"seed", res.seed},
          {"quick", res.quick},
          {"goals", goals},
          {"diagnose_60_rows_s", {res.diag60_s[0], res.diag60_s[1]}},
          {"solve_us", res.solve_us},
          {"wall_s", res.wall_s},
          {"sets", sets}};
}

}  // namespace boomtab::diag
