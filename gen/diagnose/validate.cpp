#include "diagnose/validate.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "diagnose/diagnose.hpp"
#include "diagnose/synth.hpp"

namespace boomtab::diag {

double time_one_solve(const Spacecraft& sc, const ObsSet& obs) {
  const Applied a = apply_effects(sc, {});
  const auto t0 = std::chrono::steady_clock::now();
  int n = 0;
  double sink = 0;
  while (n < 2000 ||
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 0.2) {
    sink += predict_mpa(a, obs.rows[n % obs.rows.size()].state).z();
    ++n;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sink > 0 ? s / n : s / n;  // `sink` keeps the loop from being optimised away
}

namespace {

constexpr double kSigmaDeg = 0.001;  // the gap chi2 is stated at this sigma
constexpr double kMaxAmp =
    50;  // amplitude cap, in effect scales, before rows are made more sensitive

// Noise-free gap chi2 of `truth` against the nominal model on `rows`.
double gap_chi2(const Spacecraft& sc, const std::vector<Effect>& truth,
                const std::vector<ObsRow>& rows) {
  const Applied t = apply_effects(sc, truth), n = apply_effects(sc, {});
  const double s = kSigmaDeg * M_PI / 180;
  double c = 0;
  for (const auto& r : rows)
    c += tangent_residual(predict_mpa(n, r.state), predict_mpa(t, r.state)).squaredNorm() / (s * s);
  return c;
}

bool is_broken(const ObsState& s) {
  for (double f : s.f)
    if (f < 1) return true;
  return false;
}

// A state with one boom cut inside its preamplifier or sphere.
ObsState hardware_cut_state(const Spacecraft& sc, const ObsState& base, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  ObsState s = base;
  s.f.assign(sc.booms.size(), 1.0);
  s.undeployed.clear();
  const int b = std::uniform_int_distribution<int>(0, (int)sc.booms.size() - 1)(rng);
  const BoomParts& bp = sc.booms[b].parts;
  std::vector<size_t> hw;
  for (size_t i = 0; i < bp.parts.size(); ++i)
    if (bp.parts[i].kind != PartKind::Rod) hw.push_back(i);
  if (hw.empty()) return s;
  const size_t p = hw[std::uniform_int_distribution<size_t>(0, hw.size() - 1)(rng)];
  s.f[b] = (bp.part_start(p) + bp.parts[p].length_m * (0.05 + 0.9 * U(rng))) / bp.length();
  return s;
}

// Draws the effect's parameters (or, for parameter-free effects, adjusts the
// rows) so that its noise-free gap chi2 on the rows is about `target`.
Effect calibrate(const Spacecraft& sc, const std::string& name, double target,
                 std::vector<ObsRow>& rows, std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0, 1);
  const auto scales = effect_param_scales(name, sc);
  if (!scales.empty()) {
    std::vector<double> v(scales.size());
    double nn = 0, mean = 0;
    for (double& x : v) {
      x = N(rng);
      mean += x / v.size();
    }
    if (name == "fuel_asymmetry")
      for (double& x : v) x -= mean;  // sum zero
    for (double x : v) nn += x * x;
    for (double& x : v) x /= std::sqrt(nn);
    auto make = [&](double a) {
      Effect e{name, {}};
      for (size_t k = 0; k < v.size(); ++k) e.params.push_back(a * v[k] * scales[k]);
      return e;
    };
    for (int tries = 0; tries < 40; ++tries) {
      double a = 1;
      for (int it = 0; it < 4; ++it) {
        const double g = gap_chi2(sc, {make(a)}, rows);
        if (g <= 0) {
          a = INFINITY;
          break;
        }
        a *= std::sqrt(target / g);
        if (a > kMaxAmp) break;
      }
      if (a <= kMaxAmp) return make(a);
      // Too weak on these rows (e.g. a boom effect on intact rows): break a boom somewhere.
      std::vector<size_t> intact;
      for (size_t i = 0; i < rows.size(); ++i)
        if (!is_broken(rows[i].state)) intact.push_back(i);
      if (intact.empty()) break;
      StateDraw d;
      d.p_broken = 1;
      d.fuel_lo = d.fuel_hi = rows[intact[0]].state.fuel;
      ObsRow& r = rows[intact[std::uniform_int_distribution<size_t>(0, intact.size() - 1)(rng)]];
      d.fuel_lo = d.fuel_hi = r.state.fuel;
      r.state = random_state(sc, d, rng);
    }
    return make(kMaxAmp);
  }
  const Effect e{name, {}};
  if (name == "none") return e;
  // Parameter-free: the knob is the data. First make enough rows sensitive ...
  auto sensitive = [&](const ObsState& s) {
    if (name == "lumped_hardware") {
      for (size_t b = 0; b < s.f.size(); ++b) {
        const BoomParts& bp = sc.booms[b].parts;
        const std::string reg = bp.region_name(s.f[b] * bp.length());
        if (s.f[b] < 1 && (reg == "preamplifier" || reg == "sphere")) return true;
      }
      return false;
    }
    for (size_t b = 0; b < s.f.size(); ++b)
      if (s.f[b] < 1 &&
          std::find(s.undeployed.begin(), s.undeployed.end(), (int)b) == s.undeployed.end())
        return true;
    return false;
  };
  for (int tries = 0; tries < 60 && gap_chi2(sc, {e}, rows) < target; ++tries) {
    size_t i = std::uniform_int_distribution<size_t>(0, rows.size() - 1)(rng);
    for (int k = 0; k < 20 && sensitive(rows[i].state); ++k)
      i = std::uniform_int_distribution<size_t>(0, rows.size() - 1)(rng);
    if (name == "lumped_hardware") {
      rows[i].state = hardware_cut_state(sc, rows[i].state, rng);
    } else {
      StateDraw d;
      d.p_broken = 1;
      d.p_known_undeployed = 0;
      d.fuel_lo = d.fuel_hi = rows[i].state.fuel;
      rows[i].state = random_state(sc, d, rng);
    }
  }
  // ... then shrink the effect's lever continuously to reach the target:
  // undeployed_on_spool: the missing length of every shortened boom;
  // lumped_hardware: the distance of each hardware cut from its part's edge.
  const std::vector<ObsRow> base = rows;
  auto shrink = [&](double c) {
    for (size_t i = 0; i < rows.size(); ++i)
      for (size_t b = 0; b < rows[i].state.f.size(); ++b) {
        const double f = base[i].state.f[b];
        if (f >= 1) continue;
        const BoomParts& bp = sc.booms[b].parts;
        if (name == "undeployed_on_spool") {
          rows[i].state.f[b] = 1 - c * (1 - f);
        } else {
          const double x = f * bp.length();
          for (size_t p = 0; p < bp.parts.size(); ++p) {
            const double s0 = bp.part_start(p), s1 = bp.part_start(p + 1);
            if (bp.parts[p].kind == PartKind::Rod || x < s0 || x >= s1) continue;
            const double edge = (x - s0 < s1 - x) ? s0 : s1;
            rows[i].state.f[b] = (edge + c * (x - edge)) / bp.length();
          }
        }
      }
  };
  if (gap_chi2(sc, {e}, rows) > target) {
    double lo = -8, hi = 0;  // log10 c
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (lo + hi);
      shrink(std::pow(10, mid));
      (gap_chi2(sc, {e}, rows) > target ? hi : lo) = mid;
    }
    shrink(std::pow(10, 0.5 * (lo + hi)));
  }
  (void)U;
  return e;
}

struct SetResult {
  std::string kind;  // single, none, two
  std::vector<Effect> truth;
  int n = 0;
  bool narrow = false, broken_heavy = false;
  double gap = 0;
  std::vector<double> gap_each;
  Diagnosis d;
  std::string error;
};

// Diagnoses one set, single-threaded (the sets run in parallel).  Reading
// or diagnosing may throw; that is the set's result ("error"), not the end
// of the run.
template <class ReadObs>
void diagnose_set(const Spacecraft& sc, ReadObs read, SetResult& r) {
  try {
    const ObsSet obs = read();
    DiagnoseOptions opt;
    opt.threads = 1;
    r.d = diagnose(sc, obs, opt);
  } catch (const std::exception& e) {
    r.error = e.what();
    r.d.verdict = "error";
  }
}

nlohmann::json truth_json(const Spacecraft& sc, const std::vector<Effect>& truth) {
  nlohmann::json t = nlohmann::json::array();
  for (const Effect& e : truth) {
    nlohmann::json p = nlohmann::json::object();
    const auto names = effect_param_names(e.name, sc);
    for (size_t k = 0; k < names.size(); ++k) p[names[k]] = e.params[k];
    t.push_back({{"name", e.name}, {"params", p}});
  }
  return t;
}

SetResult make_and_diagnose(const Spacecraft& sc, const std::string& kind,
                            const std::vector<std::string>& names,
                            const std::vector<double>& targets, uint64_t seed,
                            const std::string& dump) {
  SetResult r;
  r.kind = kind;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  r.n = std::uniform_int_distribution<int>(20, 60)(rng);
  r.narrow = U(rng) < 0.5;
  r.broken_heavy = U(rng) < 0.5;
  StateDraw d;
  if (r.narrow) {
    const double c = 0.125 + 0.8 * U(rng);
    d.fuel_lo = c - 0.025;
    d.fuel_hi = c + 0.025;
  }
  d.p_broken = r.broken_heavy ? 0.7 : 0.15;
  d.p_tip_cut = 0.3;
  std::vector<ObsRow> rows = random_rows(sc, r.n, d, rng);
  // Parameter-free effects adjust the rows, so they go first.
  std::vector<size_t> order(names.size());
  for (size_t i = 0; i < names.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return effect_param_names(names[a], sc).size() < effect_param_names(names[b], sc).size();
  });
  r.truth.resize(names.size());
  for (size_t i : order) r.truth[i] = calibrate(sc, names[i], targets[i], rows, rng);
  for (const auto& e : r.truth) r.gap_each.push_back(gap_chi2(sc, {e}, rows));
  r.gap = gap_chi2(sc, r.truth, rows);
  synth_rows(sc, r.truth, rows, kSigmaDeg, rng);
  // Blind: the diagnosis sees only the observation text, read back exactly
  // as `boomtab diagnose --obs` reads a file.
  const std::string text = write_obs_text(rows, sc.booms.size());
  if (!dump.empty()) {
    std::ofstream(dump + ".csv") << text;
    std::ofstream(dump + ".truth.json") << nlohmann::json{{"effects", truth_json(sc, r.truth)},
                                                          {"noise_deg", kSigmaDeg},
                                                          {"gap_chi2", r.gap}}
                                               .dump(2)
                                        << "\n";
  }
  diagnose_set(
      sc, [&] { return read_obs_text(text, "validation.csv", sc.booms.size()); }, r);
  return r;
}

// A set made elsewhere: NAME.csv (boomtab.obs/1) and NAME.truth.json as
// written by `boomtab synth --truth` ({"effects": [{"name", "params"}]}).
// The truth is read only to score; the gap chi2 is recomputed from it.
SetResult load_and_diagnose(const Spacecraft& sc, const std::string& csv) {
  SetResult r;
  const std::string tpath = csv.substr(0, csv.size() - 4) + ".truth.json";
  std::ifstream tf(tpath);
  if (!tf) throw InputError(tpath + ": cannot open (every set needs its truth to be scored)");
  nlohmann::json t;
  try {
    tf >> t;
  } catch (const std::exception& e) {
    throw InputError(tpath + ": not JSON (" + e.what() + ")");
  }
  for (const auto& e : t.at("effects")) {
    Effect x{e.at("name").get<std::string>(), {}};
    if (x.name == "none") continue;
    for (const auto& pn : effect_param_names(x.name, sc))
      x.params.push_back(e.at("params").at(pn).get<double>());
    r.truth.push_back(x);
  }
  r.kind = r.truth.empty() ? "none" : r.truth.size() == 1 ? "single" : "two";
  const ObsSet obs = read_obs_file(csv, sc.booms.size());
  r.n = (int)obs.rows.size();
  double lo = 1, hi = 0;
  int broken = 0;
  for (const auto& row : obs.rows) {
    lo = std::min(lo, row.state.fuel);
    hi = std::max(hi, row.state.fuel);
    broken += is_broken(row.state);
  }
  r.narrow = hi - lo <= 0.1;
  r.broken_heavy = broken * 2 > r.n;
  const double s2 = std::pow(obs.rows[0].sigma_deg / kSigmaDeg, 2);
  r.gap = gap_chi2(sc, r.truth, obs.rows) / s2;
  for (const auto& e : r.truth) r.gap_each.push_back(gap_chi2(sc, {e}, obs.rows) / s2);
  diagnose_set(
      sc, [&] { return obs; }, r);
  return r;
}

bool in(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

bool found_single(const SetResult& r) {
  const std::string& t = r.truth[0].name;
  return r.d.verdict != "none" && r.d.verdict != "error" &&
         (r.d.verdict == t || in(r.d.confused_with, t));
}

bool found_any(const SetResult& r, const std::string& t) {
  if (r.d.verdict == "none" || r.d.verdict == "error") return false;
  if (r.d.verdict == t || in(r.d.confused_with, t)) return true;
  for (size_t k = 0; k < r.d.added.size(); ++k)
    if (r.d.added[k] == t || in(r.d.added_confused_with[k], t)) return true;
  return false;
}

// Every fitted parameter of the verdict within 3 sigma of the truth.
int params_within(const SetResult& r, const Spacecraft&) {
  if (r.d.final_effects.empty() || r.truth[0].params.empty()) return -1;  // nothing to check
  const Effect& f = r.d.final_effects[0];
  for (size_t k = 0; k < f.params.size(); ++k) {
    const double s = r.d.final_sigma[0][k];
    if (!(std::fabs(f.params[k] - r.truth[0].params[k]) <= 3 * s)) return 0;
  }
  return 1;
}

std::string pct(int a, int b) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%5.1f %% (%d/%d)", b ? 100.0 * a / b : 0.0, a, b);
  return buf;
}

}  // namespace

int run_validation(const ValidateOptions& opt) {
  const Spacecraft sc = default_spacecraft();
  std::vector<std::string> single;
  for (const auto& e : effect_names())
    if (e != "none") single.push_back(e);
  const int per_effect = opt.quick ? 2 : 12, n_none = opt.quick ? 4 : 32,
            n_two = opt.quick ? 4 : 24;

  // The job list is drawn from the validation seed alone.
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> U(0, 1);
  auto loguni = [&](double a, double b) { return a * std::pow(b / a, U(rng)); };
  struct Job {
    std::string kind;
    std::vector<std::string> names;
    std::vector<double> targets;
    uint64_t seed;
    std::string file;
  };
  std::vector<Job> jobs;
  if (!opt.sets_dir.empty()) {
    std::vector<std::string> files;
    for (const auto& de : std::filesystem::directory_iterator(opt.sets_dir))
      if (de.path().extension() == ".csv") files.push_back(de.path().string());
    std::sort(files.begin(), files.end());
    if (files.empty()) throw InputError(opt.sets_dir + ": no .csv observation files");
    for (const auto& f : files) jobs.push_back({"file", {}, {}, 0, f});
  } else {
    for (const auto& e : single)
      for (int k = 0; k < per_effect; ++k) {
        // Every sixth set is a large one; the rest are log-uniform over [10, 300].
        const double t = (k % 6 == 5) ? loguni(1000, 10000) : loguni(10, 300);
        jobs.push_back({"single", {e}, {t}, rng()});
      }
    for (int k = 0; k < n_none; ++k) jobs.push_back({"none", {}, {}, rng()});
    for (int k = 0; k < n_two; ++k) {
      std::string a, b;
      do {
        a = single[std::uniform_int_distribution<size_t>(0, single.size() - 1)(rng)];
        b = single[std::uniform_int_distribution<size_t>(0, single.size() - 1)(rng)];
        // Two parameter-free effects would fight over the same rows' lever.
      } while (a == b || (effect_param_names(a, sc).empty() && effect_param_names(b, sc).empty()));
      jobs.push_back({"two", {a, b}, {loguni(30, 300), loguni(30, 300)}, rng()});
    }
  }

  if (opt.only >= 0) {
    if (opt.only >= (int)jobs.size()) throw InputError("--only: no such set");
    jobs = {jobs[opt.only]};
  }
  if (!opt.sets_dir.empty())
    std::printf("validate-diagnosis: %zu data sets from %s (scored against their truth files)\n",
                jobs.size(), opt.sets_dir.c_str());
  else
    std::printf(
        "validate-diagnosis: %zu data sets (seed %llu%s), sigma %.3g deg per axis, 20-60 rows "
        "each\n",
        jobs.size(), (unsigned long long)opt.seed, opt.quick ? ", quick" : "", kSigmaDeg);
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  if (!opt.dump_dir.empty()) std::filesystem::create_directories(opt.dump_dir);
  std::vector<SetResult> res(jobs.size());
  std::atomic<size_t> next{0}, done{0};
  const int threads =
      opt.threads > 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  auto worker = [&] {
    for (size_t i; (i = next++) < jobs.size();) {
      char name[32];
      std::snprintf(name, sizeof name, "/set_%03zu", i);
      if (!jobs[i].file.empty()) {
        try {
          res[i] = load_and_diagnose(sc, jobs[i].file);
        } catch (const std::exception& e) {
          res[i].kind = "none";
          res[i].error = e.what();
          res[i].d.verdict = "error";
        }
        ++done;
        continue;
      }
      res[i] = make_and_diagnose(sc, jobs[i].kind, jobs[i].names, jobs[i].targets, jobs[i].seed,
                                 opt.dump_dir.empty() ? "" : opt.dump_dir + name);
      ++done;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // ---- confusion matrix (single-effect and none sets): truth x verdict
  std::vector<std::string> cols = effect_names();
  cols.push_back("error");
  std::map<std::string, std::map<std::string, int>> cm;
  for (const auto& r : res)
    if (r.kind != "two") cm[r.kind == "none" ? "none" : r.truth[0].name][r.d.verdict]++;
  auto abbrev = [](const std::string& s) { return s.substr(0, 6); };
  std::printf("\nconfusion matrix (rows: withheld effect, columns: verdict)\n%-20s", "");
  for (const auto& c : cols) std::printf(" %6s", abbrev(c).c_str());
  std::printf("\n");
  for (const auto& t : effect_names()) {
    std::printf("%-20s", t.c_str());
    for (const auto& c : cols) std::printf(" %6d", cm[t][c]);
    std::printf("\n");
  }

  // ---- detection vs gap chi2 (single-effect sets)
  struct Bin {
    const char* name;
    double lo, hi;
    int n = 0, found = 0, exact = 0;
  };
  std::vector<Bin> bins{{"10-30", 10, 30},
                        {"30-100", 30, 100},
                        {"100-300", 100, 300},
                        {">300", 300, 1e300},
                        {"<10", 0, 10}};
  int f30 = 0, e30 = 0, n30 = 0, spurious = 0, nsingle = 0, floor_ok = 0, nfound = 0, pin = 0,
      npar = 0;
  std::map<std::string, std::array<int, 3>> per_effect_stats;  // n, found, exact (gap >= 30)
  for (const auto& r : res) {
    if (r.kind != "single") continue;
    ++nsingle;
    const bool f = found_single(r), x = r.d.verdict == r.truth[0].name;
    for (auto& b : bins)
      if (r.gap >= b.lo && r.gap < b.hi) {
        b.n++;
        b.found += f;
        b.exact += x;
      }
    if (r.gap >= 30) {
      ++n30;
      f30 += f;
      e30 += x;
      auto& s = per_effect_stats[r.truth[0].name];
      s[0]++;
      s[1] += f;
      s[2] += x;
    }
    spurious += !r.d.added.empty();
    if (f) {
      ++nfound;
      floor_ok += r.d.heldout_after_deg <= 1.2 * r.d.noise_floor_deg * std::sqrt(2.0);
    }
    if (x) {
      const int p = params_within(r, sc);
      if (p >= 0) {
        ++npar;
        pin += p;
      }
    }
  }
  std::printf("\ndetection vs noise-free gap chi2 (single-effect sets, sigma %.3g deg)\n",
              kSigmaDeg);
  std::printf("  %-8s %4s  %-20s %-20s\n", "chi2", "n", "found", "exact");
  for (const auto& b : bins)
    if (b.n)
      std::printf("  %-8s %4d  %-20s %-20s\n", b.name, b.n, pct(b.found, b.n).c_str(),
                  pct(b.exact, b.n).c_str());
  {
    // Exactness by data-set type: which effects the data can tell apart
    // depends on the spread of fill fractions and of boom states.
    std::map<std::string, std::array<int, 3>> by_type;
    for (const auto& r : res) {
      if (r.kind != "single" || r.gap < 30) continue;
      auto& s = by_type[std::string(r.narrow ? "narrow fuel band" : "spread fuel") + ", " +
                        (r.broken_heavy ? "many broken" : "intact-heavy")];
      s[0]++;
      s[1] += found_single(r);
      s[2] += r.d.verdict == r.truth[0].name;
    }
    std::printf("\nby data-set type, gap chi2 >= 30: found / exact\n");
    for (const auto& [k, s] : by_type)
      std::printf("  %-34s %-20s %-20s\n", k.c_str(), pct(s[1], s[0]).c_str(),
                  pct(s[2], s[0]).c_str());
  }
  std::printf("\nper effect, gap chi2 >= 30: found / exact\n");
  for (const auto& [e, s] : per_effect_stats)
    std::printf("  %-20s %-20s %-20s\n", e.c_str(), pct(s[1], s[0]).c_str(),
                pct(s[2], s[0]).c_str());

  int none_ok = 0, nnone = 0, two_ok = 0, ntwo = 0, two_floor = 0;
  for (const auto& r : res) {
    if (r.kind == "none") {
      ++nnone;
      none_ok += r.d.verdict == "none" && r.d.added.empty();
    }
    if (r.kind == "two") {
      ++ntwo;
      const bool both = found_any(r, r.truth[0].name) && found_any(r, r.truth[1].name);
      two_ok += both;
      two_floor += both && r.d.heldout_after_deg <= 1.2 * r.d.noise_floor_deg * std::sqrt(2.0);
    }
  }

  // ---- goals
  struct Goal {
    std::string what;
    int a, b;
    double need;
  };
  const std::vector<Goal> goals{
      {"found, gap chi2 >= 30 (single)", f30, n30, 0.98},
      {"exact, gap chi2 >= 30 (single)", e30, n30, 0.85},
      {"none sets: none, nothing added", none_ok, nnone, 0.95},
      {"two-effect sets: both found", two_ok, ntwo, 0.75},
      {"held-out RMS after <= 1.2 x floor (found)", floor_ok, nfound, 0.90},
      {"parameters within 3 sigma (exact)", pin, npar, 0.95},
  };
  std::printf("\ngoals\n");
  bool all = true;
  for (const auto& g : goals) {
    const bool ok = g.b > 0 && g.a >= g.need * g.b;
    all = all && ok;
    std::printf("  %-44s %-20s goal >= %4.0f %%  %s\n", g.what.c_str(), pct(g.a, g.b).c_str(),
                100 * g.need, ok ? "met" : "MISSED");
  }
  const bool spur_ok = spurious <= 0.05 * nsingle;
  all = all && spur_ok;
  std::printf("  %-44s %-20s goal <= %4.0f %%  %s\n", "spurious second effect (single)",
              pct(spurious, nsingle).c_str(), 5.0, spur_ok ? "met" : "MISSED");
  std::printf("  (two-effect sets with both found and held-out RMS <= 1.2 x floor: %s)\n",
              pct(two_floor, ntwo).c_str());

  // ---- failures, for the record
  std::printf("\nmisses (single, gap chi2 >= 30) and other failures\n");
  for (const auto& r : res) {
    const bool bad =
        (r.kind == "single" && r.gap >= 30 && r.d.verdict != r.truth[0].name) ||
        (r.kind == "none" && (r.d.verdict != "none" || !r.d.added.empty())) ||
        (r.kind == "two" && !(found_any(r, r.truth[0].name) && found_any(r, r.truth[1].name))) ||
        !r.error.empty();
    if (!bad) continue;
    std::string t;
    for (const auto& e : r.truth) t += (t.empty() ? "" : "+") + describe(e, sc);
    if (t.empty()) t = "none";
    std::string v = r.d.verdict;
    if (!r.d.confused_with.empty()) {
      v += " [~";
      for (const auto& c : r.d.confused_with) v += " " + c;
      v += "]";
    }
    for (const auto& a : r.d.added) v += " + " + a;
    std::printf("  %-5s gap %8.1f n=%2d %s %s  truth %s -> %s%s%s\n", r.kind.c_str(), r.gap, r.n,
                r.narrow ? "narrow" : "spread", r.broken_heavy ? "broken" : "intact", t.c_str(),
                v.c_str(), r.error.empty() ? "" : "  error: ", r.error.c_str());
  }

  // ---- timing: one 60-observation set against the whole vocabulary
  {
    std::mt19937_64 brng(opt.seed ^ 0x9e3779b97f4a7c15ULL);
    StateDraw d;
    std::vector<ObsRow> rows = random_rows(sc, 60, d, brng);
    std::vector<Effect> truth{calibrate(sc, "body_cm_offset", 200, rows, brng)};
    synth_rows(sc, truth, rows, kSigmaDeg, brng);
    const ObsSet obs =
        read_obs_text(write_obs_text(rows, sc.booms.size()), "bench.csv", sc.booms.size());
    const double solve_s = time_one_solve(sc, obs);
    double best[2] = {1e30, 1e30};
    Diagnosis last;
    for (int th = 1; th <= 2; ++th)
      for (int rep = 0; rep < 2; ++rep) {
        DiagnoseOptions o;
        o.threads = th;
        const auto a = std::chrono::steady_clock::now();
        last = diagnose(sc, obs, o);
        best[th - 1] =
            std::min(best[th - 1],
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
      }
    std::printf(
        "\ntiming: diagnose of 60 observations, whole vocabulary: %.3f s (1 thread), %.3f s (2 "
        "threads); "
        "one full model solve %.2f us; ratio diagnose/solve %.3g (2 threads); goal < 10 s %s\n",
        best[0], best[1], solve_s * 1e6, best[1] / solve_s, best[1] < 10 ? "met" : "MISSED");
    std::printf("validation wall time %.1f s on %d threads\n", wall, threads);
    if (!opt.plots_dir.empty())
      for (const auto& p : write_plots(sc, obs, last, opt.plots_dir))
        std::printf("plot: %s\n", p.c_str());
  }

  if (!opt.json_out.empty()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& r : res) {
      nlohmann::json t = nlohmann::json::array();
      for (const auto& e : r.truth) t.push_back({{"name", e.name}, {"params", e.params}});
      j.push_back({{"kind", r.kind},
                   {"truth", t},
                   {"n", r.n},
                   {"narrow", r.narrow},
                   {"broken_heavy", r.broken_heavy},
                   {"gap_chi2", r.gap},
                   {"gap_chi2_each", r.gap_each},
                   {"error", r.error},
                   {"diagnosis", r.d.json}});
    }
    std::ofstream f(opt.json_out);
    f << j.dump(1) << "\n";
  }
  return all ? 0 : 1;
}

}  // namespace boomtab::diag
