// `boomtab locate`: which boom broke, where, how sure, from MPAs before and
// after, through the C library (bt_locate), so the command line and the
// library cannot drift apart.  `boomtab validate-locate`: Monte-Carlo with
// the full model (solve()) as truth and the tables as the estimator's model.
//
// --sigma-deg S is the MPA 1-sigma per axis of ONE observation (unlike
// `invert`, whose S is a 3-sigma): the library uses 2 S^2 per axis for the
// difference.  Several --table: the library picks/interpolates by fuel.
// Two booms (`pairs`): gen/locate/two_boom with the full model, run with
// --two-boom, with a sequence (--after twice) or when no single-boom
// hypothesis fits; the spacecraft must be the one the tables were made of.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "boomtab.h"
#include "cli/commands.hpp"
#include "cli/data_dir.hpp"
#include "tables/table_file.hpp"
#include "cli/common.hpp"
#include "locate/table_set.hpp"
#include "locate/monte_carlo.hpp"
#include "locate/two_boom.hpp"
#include "locate/validate_pairs.hpp"
#include "model/solver.hpp"

namespace boomtab::cli {
namespace {

constexpr double kRadPerDeg = 0.017453292519943295;

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("locate: " + what);
}

std::vector<double> vec3(const std::string& s, const std::string& field) {
  return parse_vec3("locate", s, field);
}

nlohmann::json result_json(const bt_locate_result& r, double min_prob) {
  nlohmann::json j;
  j["no_break_probability"] = r.no_break_probability;
  j["chi2_no_break"] = r.chi2_no_break;
  j["shift_rad"] = {r.shift[0], r.shift[1]};
  j["candidates"] = nlohmann::json::array();
  for (uint32_t i = 0; i < r.n_candidates; i++) {
    const auto& c = r.candidate[i];
    if (c.probability < min_prob && i > 0) continue;
    nlohmann::json s = nlohmann::json::array();
    for (uint32_t k = 0; k < c.n_segments; k++) s.push_back({c.segment_m[k][0], c.segment_m[k][1]});
    nlohmann::json cj;
    cj["boom"] = c.boom + 1;
    cj["mode"] = c.mode == BT_MODE_SEVERED ? "severed" : "undeployed";
    cj["probability"] = c.probability;
    cj["x_m"] = c.x_m;
    cj["f_b"] = c.f_b;
    cj["chi2_min"] = c.chi2_min;
    cj["interval_m"] = c.n_segments == 1 ? s[0] : s;
    cj["segments_merged"] = c.merged != 0;
    j["candidates"].push_back(cj);
  }
  j["pairs"] = nlohmann::json::array();
  return j;
}

const char* mode_name(BoomMode m) {
  return m == BoomMode::Severed ? "severed" : "undeployed";
}

nlohmann::json pair_json(const PairResult& r) {
  auto v2 = [](const Vector2d& v) { return nlohmann::json::array({v(0), v(1)}); };
  auto fin = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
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

// ln of the single-boom mixture (no break + every candidate, with their
// priors), in bt_locate's constant: comparable with PairResult::log_evidence
// for one observation.
double log_single_evidence(const bt_locate_result& r, double prior_no_break) {
  std::vector<double> t{std::log(prior_no_break) - 0.5 * r.chi2_no_break};
  for (uint32_t i = 0; i < r.n_candidates; i++)
    t.push_back(std::log((1 - prior_no_break) / r.n_candidates) + r.candidate[i].log_evidence);
  return log_sum_exp(t);
}

struct Args {
  std::vector<std::string> tables;
  std::string before, spacecraft, pair;
  std::vector<std::string> after;
  double sigma_deg = 0.001, fuel = NAN, fuel_sigma = 0, prior = 0.5, model_sigma_deg = NAN,
         min_prob = 1e-4;
  double prior_two = 0.05;
  bool json = false, two_boom = false;
};

void run(const Args& a) {
  Loaded L;
  load(L, a.tables);
  bt_locate_options o;
  bt_locate_options_init(&o);
  o.mpa_sigma_rad = a.sigma_deg * kRadPerDeg;
  o.fuel_fraction = std::isnan(a.fuel) ? L.t[0].fuel_fraction : a.fuel;
  o.fuel_sigma = a.fuel_sigma;
  o.prior_no_break = a.prior;
  o.model_sigma_rad =
      std::isnan(a.model_sigma_deg) ? budget_sigma(L) : a.model_sigma_deg * kRadPerDeg;
  if (a.after.empty() || a.after.size() > 2)
    fail("--after: give it once (one event) or twice (a sequence of two)");
  if (!(a.prior_two > 0 && a.prior_two < 1)) fail("--prior-two-boom: must be in (0, 1)");
  std::vector<Vector3d> after;
  for (const auto& s : a.after) {
    const auto v = vec3(s, "--after");
    after.emplace_back(v[0], v[1], v[2]);
  }
  const auto b = vec3(a.before, "--before");
  bt_locate_result r;
  const int rc = bt_locate(L.ptr.data(), static_cast<uint32_t>(L.ptr.size()), b.data(),
                           after[0].data(), &o, &r);
  if (rc != BT_OK && rc != BT_E_NO_FIT) fail(bt_strerror(rc));
  const bool sequence = a.after.size() == 2;
  if (rc == BT_E_NO_FIT && !sequence && !a.two_boom && a.pair.empty())
    std::fprintf(stderr, "locate: %s; trying two booms\n", bt_strerror(rc));
  auto j = result_json(r, a.min_prob);
  if (sequence || a.two_boom || !a.pair.empty() || rc == BT_E_NO_FIT) {
    const Spacecraft sc =
        a.spacecraft.empty() ? default_spacecraft() : load_spacecraft(a.spacecraft);
    if (spacecraft_hash(sc) != L.t[0].spacecraft_hash)
      fail("--spacecraft: " +
           (a.spacecraft.empty() ? std::string("the built-in default") : a.spacecraft) +
           " is not the spacecraft of " + a.tables[0] +
           " (hash differs); pass the one the tables were made from");
    TwoBoomObservation obs;
    obs.before = Vector3d(b[0], b[1], b[2]);
    obs.after = after;
    TwoBoomOptions to;
    to.sigma_rad = o.mpa_sigma_rad;
    to.model_sigma_rad = o.model_sigma_rad;
    to.fuel = o.fuel_fraction;
    to.fuel_sigma = a.fuel_sigma;
    int pi = -1, pj = -1;
    if (!a.pair.empty()) {
      const auto ij = parse_int_list({a.pair}, "--pair");
      const int nb = static_cast<int>(sc.booms.size());
      if (ij.size() != 2 || ij[0] < 1 || ij[1] < 1 || ij[0] > nb || ij[1] > nb || ij[0] == ij[1])
        fail("--pair: two different booms 1.." + std::to_string(nb) + " as i,j");
      pi = ij[0] - 1;
      pj = ij[1] - 1;
    }
    const auto pairs = locate_pairs(
        sc, obs, to, pair_hypotheses(static_cast<int>(sc.booms.size()), sequence, pi, pj));
    for (const auto& p : pairs)
      if (p.probability >= a.min_prob || j["pairs"].empty()) j["pairs"].push_back(pair_json(p));
    j["sequence"] = sequence;
    if (!sequence) {  // two booms against no break / one boom, with the prior
      std::vector<double> le;
      for (const auto& p : pairs) le.push_back(p.log_evidence);
      const double l2 =
          std::log(a.prior_two) + log_sum_exp(le) - std::log(static_cast<double>(le.size()));
      const double l1 = std::log(1 - a.prior_two) + log_single_evidence(r, a.prior);
      j["two_boom_probability"] = 1 / (1 + std::exp(l1 - l2));
    }
  }
  if (a.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("no break      p = %.4g  (chi2 %.3g)\n", r.no_break_probability, r.chi2_no_break);
  for (const auto& c : j["candidates"]) {
    std::printf("boom %d %-10s p = %.4g  x = %.4f m  f_b = %.5f  3-sigma %s\n",
                c["boom"].get<int>(), c["mode"].get<std::string>().c_str(),
                c["probability"].get<double>(), c["x_m"].get<double>(), c["f_b"].get<double>(),
                c["interval_m"].dump().c_str());
  }
  if (j.contains("two_boom_probability"))
    std::printf("two booms     p = %.4g  (prior %.3g)\n", j["two_boom_probability"].get<double>(),
                a.prior_two);
  for (const auto& p : j["pairs"]) {
    const bool ident = p["identifiable"].get<bool>();
    const auto& xm = ident ? p["x_m"] : p["best_on_curve_m"];
    std::printf("pair %d+%d %s/%s p = %.4g  %s (%.4f, %.4f) m  chi2 %.3g  Fisher rank %d",
                p["booms"][0].get<int>(), p["booms"][1].get<int>(),
                p["modes"][0].get<std::string>().c_str(), p["modes"][1].get<std::string>().c_str(),
                p["probability"].get<double>(), ident ? "x =" : "best on curve",
                xm[0].get<double>(), xm[1].get<double>(), p["chi2_min"].get<double>(),
                p["fisher"]["rank"].get<int>());
    const auto& c = p["fisher"]["condition"];
    if (c.is_number()) std::printf(" cond %.3g", c.get<double>());
    if (ident) {
      const auto& iv = p["interval_m"];
      std::printf("  3-sigma [%.3f, %.3f] x [%.3f, %.3f] m\n", iv[0][0].get<double>(),
                  iv[0][1].get<double>(), iv[1][0].get<double>(), iv[1][1].get<double>());
    } else {
      std::printf("  not identifiable: consistent curve of %zu points (--json)\n",
                  p["consistent_curve"].size());
    }
  }
}

// ---------------------------------------------------------------- validation
struct VArgs {
  std::vector<std::string> tables;
  int trials = 15000, noise_trials = 2000, threads = 2, pair_trials = 400, pair_search_trials = 80;
  double fuel = 0.3, fuel_sigma = 0.01, sigma_deg = 0.001;
  unsigned seed = 20240611;
  std::string width_csv;  // write the width-vs-position medians here
};

struct Trial {
  int region = 0, boom = 0, mode = 0;
  double x = 0;
  bool ok = false, boom_right = false, covered = false, mode_right = false, mode_sure = false;
  double width = 0, crb = 0, crb_nofuel = 0;
};

const char* kRegion[5] = {"X < 2 m", "2-56 m", "56 m-preamp end", "thin wire", "sphere"};

void validate(const VArgs& a) {
  Loaded L;
  load(L, a.tables);
  const Spacecraft sc = default_spacecraft();
  const auto& parts = sc.booms[0].parts;
  const double Lb = parts.length(), pre_end = parts.part_start(2), wire_end = parts.part_start(3);
  const double edges[6] = {0.0, 2.0, 56.0, pre_end, wire_end, Lb};
  const double sig = a.sigma_deg * kRadPerDeg, msig = budget_sigma(L);
  size_t on = 0, lo = 0, hi = 0;
  fuel_neighbours(L, a.fuel, on, lo, hi);
  std::vector<Trial> trials(a.trials);
  std::vector<int> noise_false(a.noise_trials, -1);
  parallel_for(a.trials + a.noise_trials, a.threads, [&](int i) {
    std::mt19937_64 rng(a.seed * 1000003ull + static_cast<unsigned long long>(i));
    std::normal_distribution<double> nf(0.0, a.fuel_sigma);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double ftrue = std::clamp(a.fuel + nf(rng), 0.0, 1.0);
    bt_locate_options o;
    bt_locate_options_init(&o);
    o.mpa_sigma_rad = sig;
    o.fuel_fraction = a.fuel;
    o.fuel_sigma = a.fuel_sigma;
    o.model_sigma_rad = msig;
    try {
      const State st0 = intact_state(sc, ftrue);
      const MassProps p0 = solve(sc, st0);
      const Vector3d b = noisy_mpa(p0.mpa, rng, sig);
      bt_locate_result r;
      if (i >= a.trials) {
        const Vector3d f = noisy_mpa(p0.mpa, rng, sig);
        const int rc = bt_locate(L.ptr.data(), (uint32_t)L.ptr.size(), b.data(), f.data(), &o, &r);
        noise_false[i - a.trials] =
            (rc == BT_OK || rc == BT_E_NO_FIT) && r.no_break_probability < 0.5;
        return;
      }
      Trial& t = trials[i];
      t.region = i % 5;
      t.boom = static_cast<int>(u(rng) * 4) % 4;
      t.mode = u(rng) < 0.5 ? 0 : 1;
      t.x = edges[t.region] + u(rng) * (edges[t.region + 1] - edges[t.region]);
      State st = st0;
      st.booms[t.boom].fraction = t.x / Lb;
      st.booms[t.boom].mode = t.mode ? BoomMode::Undeployed : BoomMode::Severed;
      const MassProps p1 = solve(sc, st);
      const Vector3d f = noisy_mpa(p1.mpa, rng, sig);
      const int rc = bt_locate(L.ptr.data(), (uint32_t)L.ptr.size(), b.data(), f.data(), &o, &r);
      if (rc != BT_OK && rc != BT_E_NO_FIT) return;
      t.ok = true;
      double pb[BT_MAX_BOOMS] = {0};
      for (uint32_t c = 0; c < r.n_candidates; c++)
        pb[r.candidate[c].boom] += r.candidate[c].probability;
      int best = 0;
      for (int k = 1; k < 4; k++)
        if (pb[k] > pb[best]) best = k;
      t.boom_right = best == t.boom && pb[best] > r.no_break_probability;
      for (uint32_t c = 0; c < r.n_candidates; c++) {
        const auto& cd = r.candidate[c];
        if ((int)cd.boom == t.boom && (int)cd.mode == t.mode) {
          for (uint32_t s = 0; s < cd.n_segments; s++) {
            t.width += cd.segment_m[s][1] - cd.segment_m[s][0];
            if (t.x >= cd.segment_m[s][0] && t.x <= cd.segment_m[s][1]) t.covered = true;
          }
        }
        if ((int)cd.boom == t.boom && (int)cd.mode != t.mode) {
          const double pother = cd.probability / std::max(pb[t.boom], 1e-300);
          t.mode_sure = pother < 0.1 || pother > 0.9;
          t.mode_right = pother < 0.5;
        }
      }
      crb(L, on, lo, hi, t.boom, t.mode, t.x, 2 * sig * sig + msig * msig,
          a.fuel_sigma * a.fuel_sigma, t.crb, t.crb_nofuel);
    } catch (const std::exception&) {
    }
  });

  std::printf(
      "validate-locate: %d break trials (stratified over 5 regions, 4 booms, 2 modes), %d "
      "pure-noise trials\n",
      a.trials, a.noise_trials);
  std::printf(
      "truth: full model solve(); estimator: %zu tables; nominal fuel %.2f, true fuel ~ N(nominal, "
      "%.3f)\n",
      L.t.size(), a.fuel, a.fuel_sigma);
  std::printf("MPA noise %.4f deg per axis 1-sigma per observation; table model sigma %.2e deg\n\n",
              a.sigma_deg, msig / kRadPerDeg);
  std::printf("%-16s %6s %9s %9s %9s %9s %10s %10s %10s\n", "region", "n", "boom_ok%", "cover%",
              "mode_ok%", "mode_sure%", "med_w_m", "crb3s_f_m", "crb3s_m");
  int N = 0, nb = 0, nc = 0, nbig = 0, nbig_ok = 0;
  for (int rg = -1; rg < 5; rg++) {
    int n = 0, bok = 0, cov = 0, mok = 0, msure = 0;
    std::vector<double> w, c1, c0;
    for (const auto& t : trials) {
      if (!t.ok || (rg >= 0 && t.region != rg)) continue;
      n++;
      bok += t.boom_right;
      cov += t.covered;
      if (t.mode_sure) {
        msure++;
        mok += t.mode_right;
      }
      w.push_back(t.width);
      c1.push_back(t.crb);
      c0.push_back(t.crb_nofuel);
      if (rg == -1) {
        N++;
        nb += t.boom_right;
        nc += t.covered;
        if (t.x < pre_end) {
          nbig++;
          nbig_ok += t.boom_right;
        }
      }
    }
    std::printf("%-16s %6d %9.3f %9.3f %9.3f %9.3f %10.4g %10.4g %10.4g\n",
                rg < 0 ? "all" : kRegion[rg], n, 100.0 * bok / std::max(n, 1),
                100.0 * cov / std::max(n, 1), 100.0 * mok / std::max(msure, 1),
                100.0 * msure / std::max(n, 1), median(w), median(c1), median(c0));
  }
  int nf = 0, nn = 0;
  for (int v : noise_false)
    if (v >= 0) {
      nn++;
      nf += v;
    }
  std::printf(
      "\nboom identified, X < preamp end (break removes more than the tip hardware): %.3f %% of %d "
      "(goal >= 99.9)\n",
      100.0 * nbig_ok / std::max(nbig, 1), nbig);
  std::printf("coverage of the 99.73 %% set, all: %.3f %% of %d (goal 99.73 +- 0.3)\n",
              100.0 * nc / std::max(N, 1), N);
  std::printf("false break calls on pure noise: %.3f %% of %d (goal <= 0.3)\n",
              100.0 * nf / std::max(nn, 1), nn);
  std::printf(
      "\nwidth vs position (median over 8 m bins, 0-56 m; crb3s_f: Cramer-Rao 3-sigma full width "
      "with fuel uncertainty, crb3s: without):\n%8s %10s %10s %10s\n",
      "X_m", "med_w_m", "crb3s_f_m", "crb3s_m");
  std::ofstream wcsv;
  if (!a.width_csv.empty()) {
    wcsv.open(a.width_csv);
    if (!wcsv) fail("--width-csv: cannot write " + a.width_csv);
    wcsv << "# x_bin_centre_m median_width_m median_crb3s_fuel_m median_crb3s_m (validate-locate, "
         << a.trials << " trials)\n";
  }
  for (double x0 = 0; x0 < 56; x0 += 8) {
    std::vector<double> w, c1, c0;
    for (const auto& t : trials)
      if (t.ok && t.x >= x0 && t.x < x0 + 8) {
        w.push_back(t.width);
        c1.push_back(t.crb);
        c0.push_back(t.crb_nofuel);
      }
    std::printf("%8.1f %10.4g %10.4g %10.4g\n", x0 + 4, median(w), median(c1), median(c0));
    if (wcsv && !w.empty())
      wcsv << x0 + 4 << " " << median(w) << " " << median(c1) << " " << median(c0) << "\n";
  }
  PairValidationOptions po;
  po.trials = a.pair_trials;
  po.search_trials = a.pair_search_trials;
  po.threads = a.threads;
  po.fuel = a.fuel;
  po.fuel_sigma = a.fuel_sigma;
  po.sigma_rad = sig;
  po.model_sigma_rad = msig;
  po.seed = a.seed + 1;
  if (po.trials > 0) print_pair_validation(validate_pairs(sc, po), po);
  if (po.search_trials > 0) print_pair_search(validate_pair_search(sc, po), po);
}

}  // namespace

void add_locate(CLI::App& app) {
  {
    auto* sub = app.add_subcommand(
        "locate", "Which boom broke, where, how sure, from MPAs before/after (C library)");
    auto a = std::make_shared<Args>();
    sub->add_option("--table", a->tables, "table file(s) (.btab); several: interpolated by fuel")
        ->required();
    sub->add_option("--before", a->before, "MPA before, x,y,z (need not be unit)")->required();
    sub->add_option("--after", a->after,
                    "MPA after, x,y,z (need not be unit); twice: after each of two events")
        ->required()
        ->take_all()
        ->expected(1);
    sub->add_option("--sigma-deg", a->sigma_deg, "MPA 1-sigma per axis of each observation, deg")
        ->capture_default_str();
    sub->add_option("--fuel", a->fuel, "nominal fill fraction (default: the first table's)");
    sub->add_option("--fuel-sigma", a->fuel_sigma, "1-sigma of the fill fraction, absolute")
        ->capture_default_str();
    sub->add_option("--prior-no-break", a->prior, "prior probability of no break")
        ->capture_default_str();
    sub->add_option("--model-sigma-deg", a->model_sigma_deg,
                    "table fit 1-sigma per axis, deg (default: budget)");
    sub->add_option("--min-probability", a->min_prob, "list candidates above this")
        ->capture_default_str();
    sub->add_flag("--json", a->json, "print JSON");
    sub->add_flag("--two-boom", a->two_boom,
                  "also estimate two booms at once (full model, generator)");
    sub->add_option("--pair", a->pair,
                    "two-boom search for this pair only, i,j (1-based; implies --two-boom)");
    sub->add_option("--prior-two-boom", a->prior_two, "prior probability of two booms at once")
        ->capture_default_str();
    sub->add_option("--spacecraft", a->spacecraft,
                    "spacecraft of the tables (two-boom model); default: built-in");
    sub->callback([a] { run(*a); });
  }
  {
    auto* sub =
        app.add_subcommand("validate-locate", "Monte-Carlo check of locate against the full model");
    auto a = std::make_shared<VArgs>();
    sub->add_option("--table", a->tables,
                    "table files (default: the data directory's, BOOMTAB_DATA)");
    sub->add_option("--trials", a->trials, "break trials (stratified over 5 regions)")
        ->capture_default_str();
    sub->add_option("--noise-trials", a->noise_trials, "pure-noise trials")->capture_default_str();
    sub->add_option("--pair-trials", a->pair_trials, "two-boom trials (0: none)")
        ->capture_default_str();
    sub->add_option("--pair-search-trials", a->pair_search_trials,
                    "two-boom trials searching every pair (0: none)")
        ->capture_default_str();
    sub->add_option("--width-csv", a->width_csv,
                    "write the width-vs-position medians (for locate-plots)");
    sub->add_option("--threads", a->threads, "worker threads")->capture_default_str();
    sub->add_option("--fuel", a->fuel, "nominal fill fraction")->capture_default_str();
    sub->add_option("--fuel-sigma", a->fuel_sigma, "fuel 1-sigma, absolute")->capture_default_str();
    sub->add_option("--sigma-deg", a->sigma_deg, "MPA 1-sigma per axis, deg")
        ->capture_default_str();
    sub->add_option("--seed", a->seed, "random seed")->capture_default_str();
    sub->callback([a] {
      if (a->tables.empty()) a->tables = default_table_paths("validate-locate");
      validate(*a);
    });
  }
}

}  // namespace boomtab::cli
