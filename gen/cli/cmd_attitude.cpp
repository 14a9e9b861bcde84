// boomtab attitude: steady-state MPA estimates with their sigma, events
// (MPA jumps) and nutations from attitude telemetry (boomtab.att/1), with
// boomtab.obs/1 rows for diagnose and the operator's plots
// (gen/attitude/estimate.hpp).  boomtab validate-attitude: the Monte-Carlo
// check of simulator, estimator and break location together.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "attitude/estimate.hpp"
#include "attitude/plots.hpp"
#include "attitude/report.hpp"
#include "attitude/validate.hpp"
#include "cli/common.hpp"
#include "cli/commands.hpp"
#include "cli/data_dir.hpp"
#include "io/files.hpp"

namespace boomtab::cli {

namespace {

struct Args {
  std::string att, obs_out, plots, booms, spacecraft;
  std::vector<std::string> booms_after, undeployed, undeployed_after;
  double fuel = NAN;
  bool json = false, skip = false;
  att::EstimateOptions opt;
};

State state_from(const Spacecraft& sc, double fuel, const std::string& booms,
                 const std::vector<std::string>& undeployed, const std::string& option) {
  StateArgs s;
  s.fuel = std::isnan(fuel) ? 0 : fuel;
  s.booms = booms;
  s.undeployed = undeployed;
  try {
    return s.state(sc);
  } catch (const InputError& e) {
    throw InputError(option + ": " + e.what());
  }
}

// The second spacecraft of validate-attitude when none is given: the
// project's Cluster-like test spacecraft, found like the tool's other data
// (never relative to the current directory): cluster-like.json in the data
// directory, then the source tree's tests/data/spacecraft beside the build.
std::string other_spacecraft_default() {
  std::error_code ec;
  std::vector<std::string> looked;
  std::string no_data_dir;  // why the data directory was not there, for the error below
  try {
    looked.push_back(data_dir("validate-attitude") + "/cluster-like.json");
  } catch (const std::exception& e) {
    no_data_dir = e.what();
  }
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec)
    looked.push_back(
        (exe.parent_path() / ".." / "tests/data/spacecraft/cluster-like.json").lexically_normal());
  std::string list;
  for (const auto& p : looked) {
    if (std::filesystem::is_regular_file(p, ec)) return p;
    list += (list.empty() ? "" : ", ") + p;
  }
  throw InputError("validate-attitude: no second spacecraft (looked at " +
                   (list.empty() ? std::string("nothing") : list) + ")" +
                   (no_data_dir.empty() ? "" : "; " + no_data_dir) +
                   ": pass --other-spacecraft FILE, or --other-every 0");
}

void run(const Args& a) {
  if (!(a.opt.alignment_sigma_deg >= 0))
    throw InputError("attitude: --alignment-sigma-deg must be >= 0");
  if (!std::isnan(a.fuel) && !(a.fuel >= 0 && a.fuel <= 1))
    throw InputError("attitude: --fuel must be in [0, 1]");
  att::AttReadOptions ro;
  ro.skip_bad_rows = a.skip;
  const att::AttData d = att::read_att_file(a.att, ro);
  if (!d.dropped.empty()) {
    std::fprintf(stderr, "attitude: dropped %zu bad row(s):\n", d.dropped.size());
    for (size_t i = 0; i < d.dropped.size() && i < 50; ++i)
      std::fprintf(stderr, "  %s\n", d.dropped[i].c_str());
    if (d.dropped.size() > 50) std::fprintf(stderr, "  ... (%zu more)\n", d.dropped.size() - 50);
  }
  att::EstimateOptions opt = a.opt;
  if (!a.spacecraft.empty()) {
    // The first segment's inertia predicts the nutation rate (it chooses
    // among aliases above the Nyquist limit); it needs the fuel.
    const double fuel = !std::isnan(a.fuel) ? a.fuel : d.has_fuel ? d.fuel.front() : NAN;
    if (std::isnan(fuel))
      std::fprintf(stderr,
                   "attitude: --spacecraft without --fuel or a fuel_fraction column: no "
                   "predicted nutation rate; aliases are chosen by the fit alone\n");
    else {
      const Spacecraft sc = load_spacecraft(a.spacecraft);
      opt.inertia = solve(sc, state_from(sc, fuel, a.booms, a.undeployed, "--booms")).inertia;
    }
  }
  const att::Estimate e = att::estimate_attitude(d, opt);
  if (a.json)
    std::printf("%s\n", att::estimate_json(e).dump(2).c_str());
  else
    std::printf("%s", att::estimate_text(e).c_str());
  if (!a.obs_out.empty()) {
    const Spacecraft sc =
        a.spacecraft.empty() ? default_spacecraft() : load_spacecraft(a.spacecraft);
    att::ObsRowsOptions o;
    o.fuel = a.fuel;
    o.id_prefix = "att";
    o.first = state_from(sc, a.fuel, a.booms, a.undeployed, "--booms");
    for (const auto& b : a.booms_after)
      o.after.push_back(state_from(sc, a.fuel, b, a.undeployed_after, "--booms-after"));
    std::vector<std::string> skipped;
    const std::string text = att::obs_rows_text(e, sc.booms.size(), o, &skipped);
    for (const auto& s : skipped)
      std::fprintf(stderr, "attitude: --obs-out: no row for %s\n", s.c_str());
    if (skipped.size() == e.segments.size())
      throw InputError("attitude: --obs-out: no segment has a known state and fuel");
    io::write_file_atomic(a.obs_out, text);
  }
  if (!a.plots.empty())
    for (const auto& p : att::write_attitude_plots(e, a.plots))
      std::fprintf(stderr, "attitude: wrote %s\n", p.c_str());
}

}  // namespace

void add_attitude(CLI::App& app) {
  {
    auto* sub = app.add_subcommand(
        "attitude",
        "Steady-state MPA with sigma, events and nutation from attitude telemetry (boomtab.att/1)");
    auto a = std::make_shared<Args>();
    sub->add_option("--att", a->att, "attitude telemetry (boomtab.att/1)")->required();
    sub->add_option("--fuel", a->fuel,
                    "fill fraction for --obs-out (default: the file's fuel_fraction column)")
        ->check(fraction());
    sub->add_option("--spacecraft", a->spacecraft,
                    "spacecraft of --obs-out's boom columns (default: built-in MMS-like)");
    sub->add_option("--alignment-sigma-deg", a->opt.alignment_sigma_deg,
                    "star tracker alignment, 1-sigma per axis, added in quadrature (default: the "
                    "paper's 0.003 deg 3-sigma MPA calibration)")
        ->capture_default_str()
        ->check(non_negative());
    sub->add_flag("--json", a->json, "print JSON (boomtab.attitude/1)");
    sub->add_option("--obs-out", a->obs_out, "write boomtab.obs/1 rows, one per segment");
    sub->add_option("--booms", a->booms, "boom fractions of the first segment (default: all 1)");
    sub->add_option("--undeployed", a->undeployed,
                    "booms of the first segment that are undeployed");
    sub->add_option("--booms-after", a->booms_after,
                    "boom fractions after each event, in order (e.g. from boomtab locate); "
                    "repeatable")
        ->take_all();
    sub->add_option("--undeployed-after", a->undeployed_after,
                    "booms undeployed in the --booms-after states");
    sub->add_option("--plots", a->plots,
                    "write attitude_spin_axis.png, attitude_nutation.png, attitude_mpa.png here");
    sub->add_flag("--skip-bad-rows", a->skip, "drop bad rows (and report them) instead of failing");
    sub->add_option("--event-chi2", a->opt.event_chi2,
                    "MPA-shift chi2 (2 dof) that makes a visible nutation onset a break")
        ->capture_default_str()
        ->check(positive());
    sub->add_option("--step-chi2", a->opt.step_chi2,
                    "scan chi2 for a step without a visible nutation (pays for the search)")
        ->capture_default_str()
        ->check(positive());
    sub->callback([a] { run(*a); });
  }
  {
    auto* sub = app.add_subcommand(
        "validate-attitude",
        "Monte-Carlo check of simulate-attitude, attitude and break location together");
    auto o = std::make_shared<att::ValidateOptions>();
    sub->add_option("--breaks", o->breaks, "files with a break")
        ->capture_default_str()
        ->check(integer_in(0, 1000000));
    sub->add_option("--quiet", o->quiet, "files without an event")
        ->capture_default_str()
        ->check(integer_in(0, 1000000));
    sub->add_option("--kicks", o->kicks, "files with a thruster pulse and no inertia change")
        ->capture_default_str()
        ->check(integer_in(0, 1000000));
    o->other_spacecraft.clear();
    sub->add_option("--other-spacecraft", o->other_spacecraft,
                    "second spacecraft (every --other-every-th trial); default: cluster-like.json "
                    "of the data directory or of the source tree's tests/data/spacecraft");
    sub->add_option("--other-every", o->other_every, "0: never")->capture_default_str();
    sub->add_option("--seed", o->seed, "random seed")->capture_default_str();
    sub->add_option("--threads", o->threads, "worker threads")
        ->capture_default_str()
        ->check(threads());
    sub->add_option("--trials-csv", o->trials_csv, "write one line per trial here");
    sub->add_option("--dump-trial", o->dump_trial,
                    "write trial KIND:INDEX (break, quiet, kick) to --dump-dir instead of running");
    sub->add_option("--dump-dir", o->dump_dir, "directory for --dump-trial")->capture_default_str();
    sub->add_flag("--short", o->short_run,
                  "a few short files, each checked (the version `make test` runs)");
    sub->callback([o] {
      if (o->other_spacecraft.empty() && o->other_every > 0 && !o->short_run)
        o->other_spacecraft = other_spacecraft_default();
      if (!att::validate_attitude(*o)) throw std::runtime_error("validate-attitude: goals missed");
    });
  }
}

}  // namespace boomtab::cli
