// `boomtab locate`: which boom broke, where, how sure, from MPAs before and
// after, through the C library (bt_locate), so the command line and the
// library cannot drift apart; the two-boom estimate and the consistency of
// the shift with each boom on top (gen/locate/locate).  `boomtab
// validate-locate`: Monte Carlo with the full model (solve()) as truth and
// the tables as the estimator's model (gen/locate/validate_single and
// validate_pairs), for any spacecraft.
//
// --sigma-deg S is, as everywhere in boomtab, the MPA 1-sigma per
// transverse axis of one observation, in degrees.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "attitude/locate_input.hpp"
#include "boomtab.h"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/data_dir.hpp"
#include "io/files.hpp"
#include "io/progress.hpp"
#include "locate/locate.hpp"
#include "locate/table_set.hpp"
#include "locate/validate_pairs.hpp"
#include "locate/validate_single.hpp"
#include "tables/table_file.hpp"

namespace boomtab::cli {
namespace {

constexpr double kRadPerDeg = 0.017453292519943295;

[[noreturn]] void fail(const std::string& cmd, const std::string& what) {
  throw InputError(cmd + ": " + what);
}

Vector3d vec3(const std::string& s, const std::string& field) {
  const auto v = parse_vec3("locate", s, field);
  return Vector3d(v[0], v[1], v[2]);
}

// The spacecraft a table-reading command works with: the file given (it
// must be the tables'), else the shipped default when it is the tables'
// (nullptr when it is not: the tables are of another spacecraft and the
// model is not available).
std::unique_ptr<Spacecraft> tables_spacecraft(const Loaded& L, const std::string& file,
                                              const std::string& cmd) {
  if (!file.empty()) {
    auto sc = std::make_unique<Spacecraft>(load_spacecraft(file));
    require_spacecraft(L, *sc, file, cmd);
    return sc;
  }
  auto sc = std::make_unique<Spacecraft>(default_spacecraft());
  if (spacecraft_hash(*sc) != L.t[0].spacecraft_hash) return nullptr;
  return sc;
}

struct Args {
  std::vector<std::string> tables, after;
  std::string before, spacecraft, pair, att;
  double sigma_deg = NAN, fuel = NAN, fuel_sigma = 0, prior = 0.5, model_sigma_deg = NAN,
         min_prob = 1e-4, prior_two = 0.05;
  bool json = false, two_boom = false;
};

// --att: the before/after MPAs and their sigma estimated from a telemetry
// file (gen/attitude/locate_input.hpp), as `boomtab attitude` gives them;
// the fuel from its fuel_fraction column unless --fuel is given.  A file
// without an event is located as an observed shift of zero (the set of
// breaks it cannot rule out), and says so.
Args from_telemetry(const Args& in, nlohmann::json* info) {
  if (!in.before.empty() || !in.after.empty())
    fail("locate", "--att: gives the MPAs before and after; do not also pass --before/--after");
  Args a = in;
  const att::LocateInput li = att::locate_input_from_file(in.att, att::EstimateOptions{});
  if (li.after.size() > 2)
    fail("locate", "--att: " + in.att + " holds " + std::to_string(li.after.size()) +
                       " events; locate takes one or a sequence of two");
  a.before = att::vec_text(li.before);
  for (const auto& v : li.after) a.after.push_back(att::vec_text(v));
  if (std::isnan(in.sigma_deg)) a.sigma_deg = li.sigma_deg;
  // The MPA depends on the fuel: no silent default from the first table.
  if (std::isnan(in.fuel) && !std::isfinite(li.fuel))
    fail("locate", "--att: " + in.att + " has no fuel_fraction column; give --fuel");
  if (std::isnan(in.fuel)) a.fuel = li.fuel;
  auto v3 = [](const Vector3d& v) {
    const Vector3d u = v.normalized();
    return nlohmann::json::array({u.x(), u.y(), u.z()});
  };
  *info = {{"file", in.att},
           {"before", v3(li.before)},
           {"after", nlohmann::json::array()},
           {"sigma_deg", a.sigma_deg},
           {"event_seen", li.event_seen},
           {"event_time_s", li.event_time_s},
           {"fuel_from_file", std::isnan(in.fuel)}};
  for (const auto& v : li.after) (*info)["after"].push_back(v3(v));
  if (!li.event_seen) {
    (*info)["note"] = li.note;
    std::fprintf(stderr, "locate: %s; fuel %.4f%s\n", li.note.c_str(), a.fuel,
                 std::isnan(in.fuel) ? " (from the file)" : "");
    return a;
  }
  std::fprintf(stderr,
               "locate: %s: %zu event(s), first at %.3f s; MPA before %s; sigma %.3g deg (random "
               "part: the alignment cancels in the shift); fuel %.4f%s\n",
               in.att.c_str(), li.after.size(), li.event_time_s[0], a.before.c_str(), a.sigma_deg,
               a.fuel, std::isnan(in.fuel) ? " (from the file)" : "");
  return a;
}

void run(const Args& given) {
  nlohmann::json att_info;
  const Args a = given.att.empty() ? given : from_telemetry(given, &att_info);
  if (a.before.empty() || a.after.empty()) fail("locate", "--before and --after (or --att FILE)");
  Loaded L;
  load(L, a.tables, "locate");
  const auto sc = tables_spacecraft(L, a.spacecraft, "locate");
  LocateRequest q;
  q.before = vec3(a.before, "--before");
  for (const auto& s : a.after) q.after.push_back(vec3(s, "--after"));
  q.sigma_rad = (std::isnan(a.sigma_deg) ? 0.001 : a.sigma_deg) * kRadPerDeg;
  if (!std::isnan(a.model_sigma_deg)) {
    if (!(a.model_sigma_deg >= 0)) fail("locate", "--model-sigma-deg: must be >= 0");
    q.model_sigma_rad = a.model_sigma_deg * kRadPerDeg;
  }
  q.fuel = a.fuel;
  q.fuel_sigma = a.fuel_sigma;
  q.prior_no_break = a.prior;
  q.prior_two_boom = a.prior_two;
  q.min_probability = a.min_prob;
  q.two_boom = a.two_boom;
  q.spacecraft_file = a.spacecraft;
  if (!a.pair.empty()) {
    const auto ij = parse_int_list({a.pair}, "--pair");
    const int nb = static_cast<int>(L.t[0].boom_count);
    if (ij.size() != 2 || ij[0] < 1 || ij[1] < 1 || ij[0] > nb || ij[1] > nb || ij[0] == ij[1])
      fail("locate", "--pair: two different booms 1.." + std::to_string(nb) + " as i,j");
    q.pair_i = ij[0] - 1;
    q.pair_j = ij[1] - 1;
  }
  const LocateResult r = run_locate(L, sc.get(), q);
  if (r.status == BT_E_NO_FIT && r.two_boom_run && !q.two_boom && q.pair_i < 0)
    std::fprintf(stderr, "locate: %s; tried two booms\n", bt_strerror(r.status));
  if (a.json) {
    nlohmann::json j = locate_json(r);
    if (!att_info.is_null()) j["attitude"] = att_info;
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s", locate_text(r).c_str());
  }
}

void add_locate_command(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "locate", "Which boom broke, where, how sure, from MPAs before/after (C library)");
  auto a = std::make_shared<Args>();
  sub->add_option("--table", a->tables,
                  "table file(s) (.btab) of one spacecraft; several: interpolated by fuel")
      ->required();
  sub->add_option("--before", a->before,
                  "MPA before, x,y,z (need not be unit); required unless --att");
  sub->add_option("--after", a->after,
                  "MPA after, x,y,z (need not be unit); twice: after each of two events")
      ->take_all()
      ->expected(1);
  sub->add_option("--att", a->att,
                  "attitude telemetry (boomtab.att/1) instead of --before/--after: the MPAs and "
                  "their sigma as `boomtab attitude` estimates them");
  sub->add_option("--sigma-deg", a->sigma_deg,
                  "MPA 1-sigma per transverse axis of each observation, deg (default 0.001; with "
                  "--att: the estimate's random part)")
      ->check(positive());
  sub->add_option("--fuel", a->fuel,
                  "nominal fill fraction; required with tables of several fuel states (default: "
                  "the one table's)")
      ->check(fraction());
  sub->add_option("--fuel-sigma", a->fuel_sigma, "1-sigma of the fill fraction, absolute")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--prior-no-break", a->prior, "prior probability of no break")
      ->capture_default_str()
      ->check(open_fraction());
  sub->add_option("--model-sigma-deg", a->model_sigma_deg,
                  "table fit 1-sigma per transverse axis, deg (default: the tables' tilt budget)")
      ->check(non_negative());
  sub->add_option("--min-probability", a->min_prob, "list candidates above this")
      ->capture_default_str()
      ->check(fraction());
  sub->add_flag("--json", a->json, "print JSON");
  sub->add_flag("--two-boom", a->two_boom,
                "also estimate two booms at once (full model, generator)");
  sub->add_option("--pair", a->pair,
                  "two-boom search for this pair only, i,j (1-based; implies --two-boom)")
      ->check(index_list());
  sub->add_option("--prior-two-boom", a->prior_two, "prior probability of two booms at once")
      ->capture_default_str()
      ->check(open_fraction());
  sub->add_option("--spacecraft", a->spacecraft,
                  "spacecraft file of the tables (checked against their hash; the two-boom model "
                  "needs it; default: the shipped one when it is the tables')");
  sub->callback([a] { run(*a); });
}

// ---------------------------------------------------------------- validation
struct VArgs {
  std::vector<std::string> tables;
  std::string spacecraft, width_csv;
  SingleValidationOptions single;
  int pair_trials = 400, pair_search_trials = 80;
  int reference_trials = 40, reference_search_trials = 8;
  double sigma_deg = 0.001;
  bool json = false;
};

void validate(VArgs a) {
  const Spacecraft sc = a.spacecraft.empty() ? default_spacecraft() : load_spacecraft(a.spacecraft);
  if (a.tables.empty()) {
    const std::string dir = data_dir("validate-locate");
    for (const auto& p : fuel_table_paths(dir, sc.name))
      if (std::ifstream(p)) a.tables.push_back(p);
    if (a.tables.empty())
      fail("validate-locate", "no " + dir + "/" + sc.name + "-f*.btab: pass --table");
  }
  Loaded L;
  load(L, a.tables, "validate-locate");
  require_spacecraft(L, sc, a.spacecraft.empty() ? "the shipped default" : a.spacecraft,
                     "validate-locate");
  if (!(a.sigma_deg > 0)) fail("validate-locate", "--sigma-deg: must be > 0");
  a.single.sigma_rad = a.sigma_deg * kRadPerDeg;
  if (a.single.threads <= 0)
    a.single.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  SingleValidation v;
  {
    io::Progress progress("validate-locate, one boom", a.single.trials + a.single.noise_trials);
    v = validate_single(sc, L, a.single, &progress);
  }
  nlohmann::json j = single_validation_json(v);
  if (!a.json) std::printf("%s", single_validation_text(v).c_str());
  if (!a.width_csv.empty()) io::write_file_atomic(a.width_csv, width_csv_text(v));
  PairValidationOptions po;
  po.trials = a.pair_trials;
  po.search_trials = a.pair_search_trials;
  po.threads = a.single.threads;
  po.fuel = a.single.fuel;
  po.fuel_sigma = a.single.fuel_sigma;
  po.sigma_rad = a.single.sigma_rad;
  po.model_sigma_rad = v.model_sigma_rad;
  po.seed = a.single.seed + 1;
  po.reference_trials = a.reference_trials;
  po.reference_search_trials = a.reference_search_trials;
  if (po.trials > 0) {
    io::Progress progress("validate-locate, two booms", po.trials);
    const auto s = validate_pairs(sc, po, &L, &progress);
    j["pairs"] = pair_validation_json(s);
    if (!a.json) std::printf("%s", pair_validation_text(s, po).c_str());
  }
  if (po.search_trials > 0) {
    io::Progress progress("validate-locate, which pair", po.search_trials);
    const auto s = validate_pair_search(sc, po, &L, &progress);
    j["pair_search"] = pair_search_json(s);
    if (!a.json)
      std::printf("%s", pair_search_text(s, po, static_cast<int>(sc.booms.size())).c_str());
  }
  if (a.json) std::printf("%s\n", j.dump(2).c_str());
  std::fflush(stdout);
  if (!v.met()) fail("validate-locate", "single-boom goals missed (see MISSED above)");
}

void add_validate_command(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "validate-locate", "Monte-Carlo check of locate against the full model, for any spacecraft");
  auto a = std::make_shared<VArgs>();
  a->single.threads = 0;
  sub->add_option(
      "--spacecraft", a->spacecraft,
      "spacecraft file (the truth; the tables must be of it; default: the shipped one)");
  sub->add_option("--table", a->tables,
                  "table files (default: <spacecraft name>-f*.btab that exist in the data "
                  "directory, BOOMTAB_DATA)");
  sub->add_option("--trials", a->single.trials, "break trials (stratified over the regions)")
      ->capture_default_str()
      ->check(integer_in(1, 100000000));
  sub->add_option("--noise-trials", a->single.noise_trials, "pure-noise trials")
      ->capture_default_str()
      ->check(integer_in(0, 100000000));
  sub->add_option("--pair-trials", a->pair_trials, "two-boom trials (0: none)")
      ->capture_default_str()
      ->check(integer_in(0, 100000000));
  sub->add_option("--pair-search-trials", a->pair_search_trials,
                  "two-boom trials searching every pair (0: none)")
      ->capture_default_str()
      ->check(integer_in(0, 100000000));
  sub->add_option("--reference-trials", a->reference_trials,
                  "tables with pair sections: two-boom draws also estimated on the full model, "
                  "as the reference")
      ->capture_default_str()
      ->check(integer_in(0, 100000000));
  sub->add_option("--reference-search-trials", a->reference_search_trials,
                  "the same for the draws searching every pair")
      ->capture_default_str()
      ->check(integer_in(0, 100000000));
  sub->add_option("--width-csv", a->width_csv,
                  "write the width-vs-position medians (for locate-plots)");
  sub->add_option("--threads", a->single.threads, "worker threads (default: one per core)")
      ->check(threads());
  sub->add_option("--fuel", a->single.fuel, "nominal fill fraction")
      ->capture_default_str()
      ->check(fraction());
  sub->add_option("--fuel-sigma", a->single.fuel_sigma, "fuel 1-sigma, absolute")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--sigma-deg", a->sigma_deg, "MPA 1-sigma per transverse axis, deg")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--seed", a->single.seed, "random seed")
      ->capture_default_str()
      ->check(integer_in(0, 4294967295LL));
  sub->add_flag("--json", a->json, "print JSON");
  sub->callback([a] {
    if (!a->width_csv.empty()) check_output_file("--width-csv", a->width_csv);
    validate(*a);
  });
}

}  // namespace

void add_locate(CLI::App& app) {
  add_locate_command(app);
  add_validate_command(app);
}

}  // namespace boomtab::cli
