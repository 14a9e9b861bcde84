// boomtab diagnose: where the sim-to-real gap lies, which unmodelled effect
// causes it, how far it shrinks, whether anything is left; validate-diagnosis,
// the blind check of the method on synthetic data sets; bench-diagnose, its
// cost against the number of rows.
#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/diagnose_args.hpp"
#include "diagnose/bench.hpp"
#include "diagnose/diagnose.hpp"
#include "diagnose/report.hpp"
#include "diagnose/validate.hpp"
#include "io/files.hpp"
#include "tables/build_table.hpp"

namespace boomtab::cli {

namespace {

struct DiagnoseArgs {
  std::string spacecraft, obs, effects, json, plots;
  bool skip = false, bench = false, brief = false;
  int folds = 10, threads = default_threads(), max_added = 2;
};

Spacecraft load_or_default(const std::string& path) {
  return path.empty() ? default_spacecraft() : load_spacecraft(path);
}

void run_diagnose(const DiagnoseArgs& a) {
  using namespace diag;
  const Spacecraft sc = load_or_default(a.spacecraft);
  if (!a.json.empty()) check_output_file("--json", a.json);
  std::unique_ptr<OutputDir> plot_dir;  // created and locked before the work
  if (!a.plots.empty()) plot_dir = std::make_unique<OutputDir>("diagnose", a.plots);
  ReadOptions ro;
  ro.skip_bad_rows = a.skip;
  ro.check_hash = true;  // observations of another spacecraft are an error
  ro.expect_hash = spacecraft_hash(sc);
  ro.expect_name = sc.name;
  const ObsSet obs = read_obs_file(a.obs, sc.booms.size(), ro);
  if (!obs.dropped.empty()) {
    std::fprintf(stderr, "diagnose: dropped %zu bad row(s):\n", obs.dropped.size());
    for (const auto& m : obs.dropped) std::fprintf(stderr, "  %s\n", m.c_str());
  }
  DiagnoseOptions opt;
  if (!a.effects.empty()) opt.effects = name_list(a.effects, "--effects");
  opt.folds = a.folds;
  opt.threads = a.threads;
  opt.max_added = a.max_added;
  opt.prov.tool_version = kGeneratorVersion;
  opt.prov.spacecraft_source = a.spacecraft.empty() ? "built-in default" : a.spacecraft;
  opt.prov.inputs = {a.obs};
  io::Progress progress("diagnose", expected_solves(sc, obs.rows.size(), opt));
  opt.progress = &progress;
  const Diagnosis d = diagnose(sc, obs, opt);
  std::printf("%s", (a.brief ? brief_report(d) : full_report(sc, d)).c_str());
  if (!obs.dropped.empty())
    std::printf("(%zu bad row(s) dropped, listed on stderr)\n", obs.dropped.size());
  if (!a.json.empty()) io::write_file_atomic(a.json, to_json(sc, d).dump(2) + "\n");
  if (!a.plots.empty())
    for (const auto& p : write_plots(sc, obs, d, a.plots)) std::printf("plot: %s\n", p.c_str());
  if (a.bench) {
    const double solve_s = time_one_solve(sc, obs);
    std::printf(
        "bench: diagnose %.3f s for %zu observations (%ld model solves); one full solve "
        "%.2f us; ratio %.3g\n",
        d.seconds, obs.rows.size(), d.solves, solve_s * 1e6, d.seconds / solve_s);
  }
}

void add_diagnose_command(CLI::App& app) {
  auto* sub =
      app.add_subcommand("diagnose", "Sim-to-real gap diagnosis of observed MPA directions");
  auto a = std::make_shared<DiagnoseArgs>();
  sub->add_option("--spacecraft", a->spacecraft,
                  "Spacecraft description; default: built-in MMS-like");
  sub->add_option("--obs", a->obs, "Observations (boomtab.obs/1)")->required();
  sub->add_option("--effects", a->effects,
                  "Comma-separated candidate effects (default: the whole vocabulary)");
  sub->add_option("--json", a->json, "Write the boomtab.diagnosis/2 report here");
  sub->add_option("--plots", a->plots, "Write the residual plots (PNG) into this directory");
  sub->add_flag("--skip-bad-rows", a->skip, "Drop bad rows (and report them) instead of failing");
  sub->add_option("--folds", a->folds,
                  "Cross-validation folds, stratified by regime, 2 .. rows (rows: leave-one-out)")
      ->capture_default_str()
      ->check(CLI::Range(2, 1 << 30));
  sub->add_option("--threads", a->threads, "Model solves in parallel, 1 .. 4 x hardware threads")
      ->capture_default_str()
      ->check(threads());
  sub->add_option("--max-added", a->max_added, "Effects beyond the first the final model may hold")
      ->capture_default_str()
      ->check(CLI::Range(0, 8));
  sub->add_flag("--brief", a->brief, "Print the brief report (verdict, how far, what next)");
  sub->add_flag("--bench", a->bench,
                "Print the diagnosis time and its ratio to one full model solve");
  sub->callback([a] { run_diagnose(*a); });
}

void add_validate_command(CLI::App& app) {
  auto* val = app.add_subcommand("validate-diagnosis",
                                 "Blind validation of diagnose on synthetic data sets");
  auto v = std::make_shared<diag::ValidateOptions>();
  v->threads = default_threads();
  val->add_option("--seed", v->seed,
                  "Seed of the validation stream (kept apart from development seeds)")
      ->capture_default_str();
  val->add_option("--spacecraft", v->spacecraft_path,
                  "Spacecraft description; default: built-in MMS-like");
  val->add_flag("--quick", v->quick, "A small run (a few sets per class)");
  val->add_option("--threads", v->threads, "Data sets diagnosed in parallel, 1 .. 4 x hardware")
      ->capture_default_str()
      ->check(threads());
  val->add_option("--plots", v->plots_dir, "Write the plots of the timing set's diagnosis here");
  val->add_option("--json", v->json_out, "Write per-set results (JSON)");
  val->add_option("--sets", v->sets_dir,
                  "Score data sets made elsewhere: NAME.csv + NAME.truth.json (synth --truth)");
  val->add_option("--only", v->only, "Run only the set with this index (debugging)")
      ->check(CLI::NonNegativeNumber);
  val->add_option("--dump", v->dump_dir,
                  "Write every generated set here (set_NNN.csv + set_NNN.truth.json)");
  val->callback([v] {
    v->tool_version = kGeneratorVersion;
    const Spacecraft sc = load_or_default(v->spacecraft_path);
    const diag::ValidationResult r = diag::run_validation(*v);
    std::printf("%s", diag::validation_report(sc, r).c_str());
    if (!v->json_out.empty())
      io::write_file_atomic(v->json_out, diag::validation_json(sc, r).dump(1) + "\n");
    // A single set (--only, for debugging) has no population to meet goals on.
    if (v->only < 0 && !r.all_met())
      throw std::runtime_error("validate-diagnosis: goals not met (see above)");
  });
}

void add_bench_command(CLI::App& app) {
  auto* b =
      app.add_subcommand("bench-diagnose", "Diagnosis time against the number of rows (ratios)");
  struct Args {
    std::string spacecraft, rows = "100,1000,10000";
    int threads = default_threads();
    uint64_t seed = 12;
  };
  auto a = std::make_shared<Args>();
  b->add_option("--spacecraft", a->spacecraft, "Spacecraft description; default: built-in");
  b->add_option("--rows", a->rows, "Set sizes")->capture_default_str();
  b->add_option("--threads", a->threads, "Model solves in parallel")
      ->capture_default_str()
      ->check(threads());
  b->add_option("--seed", a->seed, "Seed of the timing sets")->capture_default_str();
  b->callback([a] {
    const std::vector<int> sizes = count_list(a->rows, "--rows");
    const Spacecraft sc = load_or_default(a->spacecraft);
    std::printf("%s",
                diag::bench_report(diag::bench_diagnose(sc, sizes, a->threads, a->seed)).c_str());
  });
}

}  // namespace

void add_diagnose(CLI::App& app) {
  add_diagnose_command(app);
  add_validate_command(app);
  add_bench_command(app);
}

}  // namespace boomtab::cli
