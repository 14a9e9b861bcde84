#include "diagnose/validate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "diagnose/bench.hpp"
#include "diagnose/diagnose.hpp"
#include "diagnose/oov.hpp"
#include "diagnose/parallel.hpp"
#include "diagnose/synth.hpp"
#include "io/files.hpp"
#include "io/progress.hpp"

namespace boomtab::diag {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The job list, drawn from the validation seed alone.
std::vector<SetSpec> job_list(const Spacecraft& sc, const ValidateOptions& opt) {
  std::vector<std::string> single;
  for (const auto& e : effect_names())
    if (e != "none" && effect_applicable(e, sc)) single.push_back(e);
  const int per_effect = opt.quick ? 2 : 12, n_none = opt.quick ? 4 : 32,
            n_two = opt.quick ? 4 : 24, per_oov = opt.quick ? 2 : 10;
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> U(0, 1);
  auto loguni = [&](double a, double b) { return a * std::pow(b / a, U(rng)); };
  std::vector<SetSpec> jobs;
  for (const auto& e : single)
    for (int k = 0; k < per_effect; ++k) {
      // Every sixth set is a large one; the rest are log-uniform over [10, 300].
      const double t = (k % 6 == 5) ? loguni(1000, 10000) : loguni(10, 300);
      jobs.push_back({"single", {e}, {t}, rng()});
    }
  for (int k = 0; k < n_none; ++k) jobs.push_back({"none", {}, {}, rng()});
  auto param_free = [&](const std::string& e) { return effect_param_names(e, sc).empty(); };
  for (int k = 0; k < n_two && single.size() >= 2; ++k) {
    std::string a, b;
    do {
      a = single[std::uniform_int_distribution<size_t>(0, single.size() - 1)(rng)];
      b = single[std::uniform_int_distribution<size_t>(0, single.size() - 1)(rng)];
      // Two parameter-free effects would fight over the same rows' lever.
    } while (a == b || (param_free(a) && param_free(b)));
    jobs.push_back({"two", {a, b}, {loguni(30, 300), loguni(30, 300)}, rng()});
  }
  for (const auto& e : oov_effects())
    if (oov_applicable(e, sc))
      for (int k = 0; k < per_oov; ++k)
        jobs.push_back({"oov", {e.name}, {loguni(30, 3000)}, rng()});
  return jobs;
}

DiagnoseOptions set_options(const ValidateOptions& opt) {
  DiagnoseOptions o;
  o.threads = 1;  // the sets run in parallel
  o.prov.tool_version = opt.tool_version;
  return o;
}

// Noise-free chi2 of the final model against the truth on the rows.
double remaining_gap(const Spacecraft& sc, const SetResult& r, const std::vector<ObsRow>& rows) {
  const Applied fin = apply_effects(sc, r.d.final_effects());
  const double s = kSigmaDeg * M_PI / 180;
  double c = 0;
  for (const auto& row : rows)
    c += tangent_residual(predict_mpa(fin, row.state), truth_mpa(sc, r.truth, row)).squaredNorm() /
         (s * s);
  return c;
}

ObsSet read_back(const Spacecraft& sc, const std::vector<ObsRow>& rows, const std::string& name);

// The diagnosis of the noise-free truth: its final model is the closest the
// vocabulary comes, and what it leaves is the part of the gap outside it.
double beyond_vocabulary(const Spacecraft& sc, const ValidateOptions& opt, const MadeSet& m) {
  std::vector<ObsRow> rows = m.rows;
  for (ObsRow& r : rows) r.mpa = truth_mpa(sc, m.truth, r);
  const Diagnosis d = diagnose(sc, read_back(sc, rows, "noise-free.csv"), set_options(opt));
  return d.adequacy.insample_chi2;
}

ObsSet read_back(const Spacecraft& sc, const std::vector<ObsRow>& rows, const std::string& name) {
  const std::string text =
      write_obs_text(rows, sc.booms.size(), {hash_comment(spacecraft_hash(sc))});
  ReadOptions ro;
  ro.check_hash = true;
  ro.expect_hash = spacecraft_hash(sc);
  return read_obs_text(text, name, sc.booms.size(), ro);
}

// The recommended rows, synthesised from the truth, added to a confused set.
void check_next(const Spacecraft& sc, const ValidateOptions& opt, const std::vector<ObsRow>& rows,
                uint64_t seed, SetResult& r) {
  if (!opt.check_next || (r.kind != "single" && r.kind != "two") ||
      r.d.verdict.confused_with.empty())
    return;
  r.next_tried = true;
  if (r.d.next.plan.empty()) {
    r.next_error = "no plan";
    return;
  }
  try {
    std::mt19937_64 rng(seed ^ 0x5eedfull);
    std::vector<ObsRow> more = rows;
    for (const PlanStep& step : r.d.next.plan) {
      for (auto& x : further_rows(sc, r.truth, step, more, rng)) more.push_back(x);
      r.next_rows += step.rows;
    }
    const Diagnosis d2 = diagnose(sc, read_back(sc, more, "validation+next.csv"), set_options(opt));
    const auto& g = r.d.next.group;
    r.next_verdict = d2.verdict.effect;
    r.next_ok = true;
    bool apart = std::find(g.begin(), g.end(), d2.verdict.effect) != g.end();
    for (const auto& c : d2.verdict.confused_with)
      apart = apart && std::find(g.begin(), g.end(), c) == g.end();
    r.next_separated = apart;
    r.next_exact = !r.truth.vocab.empty() && d2.verdict.effect == r.truth.vocab[0].name &&
                   d2.verdict.confused_with.empty();
  } catch (const std::exception& e) {
    r.next_error = e.what();
  }
}

void dump_set(const Spacecraft& sc, const std::string& dir, int index, const MadeSet& m) {
  char name[32];
  std::snprintf(name, sizeof name, "/set_%03d", index);
  io::write_file_atomic(dir + name + ".csv", write_obs_text(m.rows, sc.booms.size(),
                                                            {hash_comment(spacecraft_hash(sc))}));
  io::write_file_atomic(dir + name + ".truth.json", truth_json_text(sc, m.truth, m.gap));
}

SetResult run_generated(const Spacecraft& sc, const ValidateOptions& opt, const SetSpec& spec,
                        int index) {
  SetResult r;
  r.index = index;
  r.kind = spec.kind;
  r.spec = spec;
  try {
    const MadeSet m = make_set(sc, spec);
    r.truth = m.truth;
    r.n = int(m.rows.size());
    r.narrow = m.narrow;
    r.broken_heavy = m.broken_heavy;
    r.gap = m.gap;
    r.gap_each = m.gap_each;
    if (!opt.dump_dir.empty()) dump_set(sc, opt.dump_dir, index, m);
    // Blind: the diagnosis sees only the observation text, read back exactly
    // as `boomtab diagnose --obs` reads a file.
    r.d = diagnose(sc, read_back(sc, m.rows, "validation.csv"), set_options(opt));
    r.remaining_gap = remaining_gap(sc, r, m.rows);
    if (r.kind == "oov") r.beyond_vocab = beyond_vocabulary(sc, opt, m);
    r.ok = true;
    check_next(sc, opt, m.rows, spec.seed, r);
  } catch (const std::exception& e) {
    r.ok = false;
    r.error = e.what();
  }
  return r;
}

// A set made elsewhere: NAME.csv (boomtab.obs/1) and NAME.truth.json. The
// truth is read only to score; the gap chi2 is recomputed from it.
SetResult run_file(const Spacecraft& sc, const ValidateOptions& opt, const std::string& csv,
                   int index) {
  SetResult r;
  r.index = index;
  r.file = csv;
  r.kind = "none";
  try {
    r.truth = read_truth(sc, csv.substr(0, csv.size() - 4) + ".truth.json");
    r.kind = !r.truth.oov.empty()        ? "oov"
             : r.truth.vocab.empty()     ? "none"
             : r.truth.vocab.size() == 1 ? "single"
                                         : "two";
    ReadOptions ro;
    ro.check_hash = true;
    ro.expect_hash = spacecraft_hash(sc);
    ro.expect_name = sc.name;
    const ObsSet obs = read_obs_file(csv, sc.booms.size(), ro);
    r.n = int(obs.rows.size());
    double lo = 1, hi = 0;
    int broken = 0;
    for (const auto& row : obs.rows) {
      lo = std::min(lo, row.state.fuel);
      hi = std::max(hi, row.state.fuel);
      for (double f : row.state.f) broken += f < 1;
    }
    r.narrow = hi - lo <= 0.1;
    r.broken_heavy = broken * 2 > r.n;
    const double sig = obs.rows[0].sigma_deg;
    r.gap = gap_chi2(sc, r.truth, obs.rows, sig);
    for (const auto& e : r.truth.vocab)
      r.gap_each.push_back(gap_chi2(sc, Truth{{e}, "", {}, 0, 0}, obs.rows, sig));
    r.d = diagnose(sc, obs, set_options(opt));
    r.remaining_gap = remaining_gap(sc, r, obs.rows) * std::pow(kSigmaDeg / sig, 2);
    r.ok = true;
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  return r;
}

std::vector<std::string> set_files(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& de : std::filesystem::directory_iterator(dir, ec))
    if (de.path().extension() == ".csv") files.push_back(de.path().string());
  if (ec) throw InputError(dir + ": cannot list the directory (" + ec.message() + ")");
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir + ": no .csv observation files");
  return files;
}

// The plots of an out-of-vocabulary set the diagnosis flagged: a body CM
// offset appearing mid-mission (the first one with a gap chi2 >= 300).
std::vector<std::string> unexplained_plots(const Spacecraft& sc, const ValidateOptions& opt,
                                           const ValidationResult& res) {
  for (const SetResult& r : res.sets) {
    if (r.kind != "oov" || r.truth.oov != "late_cm_shift" || r.gap < 300 || !flagged(r)) continue;
    const MadeSet m = make_set(sc, r.spec);
    const ObsSet obs = read_back(sc, m.rows, "validation.csv");
    return write_plots(sc, obs, diagnose(sc, obs, set_options(opt)), opt.plots_dir,
                       "diagnosis_unexplained");
  }
  return {};
}

// The 60-row diagnosis against the whole vocabulary, best of two at 1 and
// 2 threads, and the plots of that diagnosis.
void timing_and_plots(const Spacecraft& sc, const ValidateOptions& opt, ValidationResult& res) {
  const ObsSet obs = timing_set(sc, 60, opt.seed ^ 0x9e3779b97f4a7c15ULL);
  res.solve_us = time_one_solve(sc, obs) * 1e6;
  Diagnosis last;
  for (int th = 1; th <= 2; ++th) {
    res.diag60_s[th - 1] = 1e30;
    for (int rep = 0; rep < 2; ++rep) {
      DiagnoseOptions o;
      o.threads = th;
      const auto t0 = Clock::now();
      last = diagnose(sc, obs, o);
      res.diag60_s[th - 1] = std::min(res.diag60_s[th - 1], seconds_since(t0));
    }
  }
  if (opt.plots_dir.empty()) return;
  res.plots = write_plots(sc, obs, last, opt.plots_dir);
  for (const auto& p : unexplained_plots(sc, opt, res)) res.plots.push_back(p);
}

}  // namespace

double time_one_solve(const Spacecraft& sc, const ObsSet& obs) {
  const Applied a = apply_effects(sc, {});
  const auto t0 = Clock::now();
  int n = 0;
  double sink = 0;
  while (n < 2000 || seconds_since(t0) < 0.2) {
    sink += predict_mpa(a, obs.rows[n % obs.rows.size()].state).z();
    ++n;
  }
  const double s = seconds_since(t0);
  return sink > 0 ? s / n : s / n;  // `sink` keeps the loop from being optimised away
}

ValidationResult run_validation(const ValidateOptions& opt) {
  const Spacecraft sc =
      opt.spacecraft_path.empty() ? default_spacecraft() : load_spacecraft(opt.spacecraft_path);
  ValidationResult res;
  res.spacecraft = sc.name;
  res.spacecraft_hash = spacecraft_hash(sc);
  res.seed = opt.seed;
  res.quick = opt.quick;
  res.sets_dir = opt.sets_dir;
  res.threads = opt.threads;
  std::vector<SetSpec> jobs;
  std::vector<std::string> files;
  if (!opt.sets_dir.empty())
    files = set_files(opt.sets_dir);
  else
    jobs = job_list(sc, opt);
  const int total = int(files.empty() ? jobs.size() : files.size());
  std::vector<int> which;
  for (int i = 0; i < total; ++i)
    if (opt.only < 0 || opt.only == i) which.push_back(i);
  if (opt.only >= total)
    throw InputError("--only " + std::to_string(opt.only) + ": there are " + std::to_string(total) +
                     " sets");
  if (!opt.dump_dir.empty()) std::filesystem::create_directories(opt.dump_dir);
  res.sets.resize(which.size());
  const auto t0 = Clock::now();
  {
    io::Progress progress("validate-diagnosis", long(which.size()));
    parallel_for(long(which.size()), opt.threads, [&](long k) {
      const int i = which[k];
      res.sets[k] =
          files.empty() ? run_generated(sc, opt, jobs[i], i) : run_file(sc, opt, files[i], i);
      progress.step();
    });
  }
  res.wall_s = seconds_since(t0);
  res.goals = score_goals(res);
  if (opt.only < 0) timing_and_plots(sc, opt, res);
  return res;
}

}  // namespace boomtab::diag
