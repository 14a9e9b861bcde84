// boomtab diagnose: where the sim-to-real gap lies, which unmodelled effect
// causes it, how far it shrinks; and validate-diagnosis, the blind check of
// the method on synthetic data sets.
#include <chrono>
#include <memory>
#include <cstdio>
#include <sstream>

#include "cli/common.hpp"
#include "cli/commands.hpp"
#include "diagnose/diagnose.hpp"
#include "diagnose/validate.hpp"
#include "io/files.hpp"

namespace boomtab::cli {

void add_diagnose(CLI::App& app) {
  auto* sub =
      app.add_subcommand("diagnose", "Sim-to-real gap diagnosis of observed MPA directions");
  struct Args {
    std::string spacecraft, obs, effects, json, plots;
    bool skip = false, bench = false;
    int folds = 10, threads = default_threads(), max_added = 2;
  };
  auto a = std::make_shared<Args>();
  sub->add_option("--spacecraft", a->spacecraft,
                  "Spacecraft description; default: built-in MMS-like");
  sub->add_option("--obs", a->obs, "Observations (boomtab.obs/1)")->required();
  sub->add_option("--effects", a->effects,
                  "Comma-separated candidate effects (default: the whole vocabulary)");
  sub->add_option("--json", a->json, "Write the boomtab.diagnosis/1 report here");
  sub->add_option("--plots", a->plots, "Write residual plots (PNG) into this directory");
  sub->add_flag("--skip-bad-rows", a->skip, "Drop bad rows (and report them) instead of failing");
  sub->add_option("--folds", a->folds,
                  "Cross-validation folds, stratified by regime (>= rows: leave-one-out)");
  sub->add_option("--threads", a->threads,
                  "Parallel candidate fits (default: the hardware threads)")
      ->check(threads());
  sub->add_option("--max-added", a->max_added, "Forward-selection steps after the first effect");
  sub->add_flag("--bench", a->bench,
                "Print the diagnosis time and its ratio to one full model solve");
  sub->callback([a] {
    using namespace diag;
    const Spacecraft sc =
        a->spacecraft.empty() ? default_spacecraft() : load_spacecraft(a->spacecraft);
    if (!a->json.empty()) check_output_file("--json", a->json);
    std::unique_ptr<OutputDir> plot_dir;  // created and locked before the work
    if (!a->plots.empty()) plot_dir = std::make_unique<OutputDir>("diagnose", a->plots);
    ReadOptions ro;
    ro.skip_bad_rows = a->skip;
    const ObsSet obs = read_obs_file(a->obs, sc.booms.size(), ro);
    if (!obs.dropped.empty()) {
      std::fprintf(stderr, "diagnose: dropped %zu bad row(s):\n", obs.dropped.size());
      for (const auto& m : obs.dropped) std::fprintf(stderr, "  %s\n", m.c_str());
    }
    DiagnoseOptions opt;
    if (!a->effects.empty()) {
      std::stringstream ss(a->effects);
      for (std::string e; std::getline(ss, e, ',');) opt.effects.push_back(e);
    }
    opt.folds = a->folds;
    opt.threads = a->threads;
    opt.max_added = a->max_added;
    const auto t0 = std::chrono::steady_clock::now();
    const Diagnosis d = diagnose(sc, obs, opt);
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%s", d.summary.c_str());
    if (!obs.dropped.empty())
      std::printf("(%zu bad row(s) dropped, listed on stderr)\n", obs.dropped.size());
    if (!a->json.empty()) {
      nlohmann::json j = d.json;
      if (!obs.dropped.empty()) j["x-dropped_rows"] = obs.dropped;
      io::write_file_atomic(a->json, j.dump(2) + "\n");
    }
    if (!a->plots.empty())
      for (const auto& p : write_plots(sc, obs, d, a->plots)) std::printf("plot: %s\n", p.c_str());
    if (a->bench) {
      const double solve_s = time_one_solve(sc, obs);
      std::printf(
          "bench: diagnose %.3f s for %zu observations; one full solve %.2f us; ratio %.3g\n", secs,
          obs.rows.size(), solve_s * 1e6, secs / solve_s);
    }
  });

  auto* val = app.add_subcommand("validate-diagnosis",
                                 "Blind validation of diagnose on synthetic data sets");
  auto v = std::make_shared<diag::ValidateOptions>();
  val->add_option("--seed", v->seed,
                  "Seed of the validation stream (kept apart from development seeds)");
  val->add_flag("--quick", v->quick, "A small run (a few sets per class)");
  v->threads = default_threads();
  val->add_option("--threads", v->threads,
                  "Data sets diagnosed in parallel (default: the hardware threads)")
      ->check(threads());
  val->add_option("--plots", v->plots_dir, "Write the plots of one diagnosed set here");
  val->add_option("--json", v->json_out, "Write per-set results (JSON)");
  val->add_option("--sets", v->sets_dir,
                  "Score data sets made elsewhere: NAME.csv + NAME.truth.json (synth --truth)");
  val->add_option("--only", v->only, "Run only the set with this index (debugging)");
  val->add_option("--dump", v->dump_dir,
                  "Write every generated set here (set_NNN.csv + set_NNN.truth.json)");
  val->callback([v] {
    if (diag::run_validation(*v) != 0)
      throw std::runtime_error("validate-diagnosis: goals not met (see above)");
  });
}

}  // namespace boomtab::cli
