// Single-boom break-location Monte Carlo (validate_single.hpp).
#include "locate/validate_single.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

#include "locate/monte_carlo.hpp"
#include "locate/regions.hpp"
#include "tables/table_file.hpp"

namespace boomtab {
namespace {

constexpr double kDeg = 57.29577951308232;

struct Trial {
  int region = -1, boom = 0, mode = 0;
  double x = 0;
  bool failed = false, beyond_tip = false;
  bool boom_right = false, covered = false, mode_right = false, mode_sure = false;
  double width = 0, crb = 0, crb_nofuel = 0;
};

// What every trial shares.
struct Context {
  const Spacecraft* sc;
  const Loaded* L;
  SingleValidationOptions opt;
  std::vector<RegionInfo> regions;
  std::vector<std::vector<BoomRegion>> boom_regions;  // per boom
  double msig = 0;
  size_t on = 0, lo = 0, hi = 0;

  bt_locate_options lib_options() const {
    bt_locate_options o;
    bt_locate_options_init(&o);
    o.mpa_sigma_rad = opt.sigma_rad;
    o.fuel_fraction = opt.fuel;
    o.fuel_sigma = opt.fuel_sigma;
    o.model_sigma_rad = msig;
    return o;
  }
  int locate(const Vector3d& b, const Vector3d& a, bt_locate_result& r) const {
    const bt_locate_options o = lib_options();
    return bt_locate(L->ptr.data(), static_cast<uint32_t>(L->ptr.size()), b.data(), a.data(), &o,
                     &r);
  }
};

// Scores one bt_locate answer against the true boom, mode and X.
void score(const Context& c, const bt_locate_result& r, Trial& t) {
  double pb[BT_MAX_BOOMS] = {0};
  for (uint32_t i = 0; i < r.n_candidates; i++)
    pb[r.candidate[i].boom] += r.candidate[i].probability;
  const int nb = static_cast<int>(c.sc->booms.size());
  const int best = static_cast<int>(std::max_element(pb, pb + nb) - pb);
  t.boom_right = best == t.boom && pb[best] > r.no_break_probability;
  for (uint32_t i = 0; i < r.n_candidates; i++) {
    const bt_locate_candidate& cd = r.candidate[i];
    if (static_cast<int>(cd.boom) != t.boom) continue;
    if (static_cast<int>(cd.mode) == t.mode) {
      for (uint32_t s = 0; s < cd.n_segments; s++) {
        t.width += cd.segment_m[s][1] - cd.segment_m[s][0];
        if (t.x >= cd.segment_m[s][0] && t.x <= cd.segment_m[s][1]) t.covered = true;
      }
    } else {
      const double pother = cd.probability / std::max(pb[t.boom], 1e-300);
      t.mode_sure = pother < 0.1 || pother > 0.9;
      t.mode_right = pother < 0.5;
    }
  }
}

// Break trial i: region i % R, a boom that has it, a mode, X uniform in
// the region; throws if the model or the library fails.
void break_trial(const Context& c, int i, std::mt19937_64& rng, Trial& t) {
  std::normal_distribution<double> nf(0.0, c.opt.fuel_sigma);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  t.region = i % static_cast<int>(c.regions.size());
  const std::vector<int>& booms = c.regions[t.region].booms;
  t.boom = booms[static_cast<size_t>(u(rng) * booms.size()) % booms.size()];
  t.mode = u(rng) < 0.5 ? BT_MODE_SEVERED : BT_MODE_UNDEPLOYED;
  const BoomRegion* g = find_region(c.boom_regions[t.boom], t.region);
  t.x = g->lo_m + u(rng) * (g->hi_m - g->lo_m);
  const BoomParts& bp = c.sc->booms[t.boom].parts;
  t.beyond_tip = bp.parts.size() < 2 || t.x < bp.part_start(bp.parts.size() - 1);
  const double ftrue = std::clamp(c.opt.fuel + nf(rng), 0.0, 1.0);
  State st = intact_state(*c.sc, ftrue);
  const Vector3d b = noisy_mpa(solve(*c.sc, st).mpa, rng, c.opt.sigma_rad);
  st.booms[t.boom] = {t.x / bp.length(), t.mode ? BoomMode::Undeployed : BoomMode::Severed};
  const Vector3d a = noisy_mpa(solve(*c.sc, st).mpa, rng, c.opt.sigma_rad);
  bt_locate_result r;
  const int rc = c.locate(b, a, r);
  if (rc != BT_OK && rc != BT_E_NO_FIT)
    throw std::runtime_error(std::string("bt_locate: ") + bt_strerror(rc));
  score(c, r, t);
  const double s2 = 2 * c.opt.sigma_rad * c.opt.sigma_rad + c.msig * c.msig;
  crb(*c.L, c.on, c.lo, c.hi, t.boom, t.mode, t.x, s2, c.opt.fuel_sigma * c.opt.fuel_sigma, t.crb,
      t.crb_nofuel);
}

// Pure-noise trial: true if "no break" loses (a false break call).
bool noise_trial(const Context& c, std::mt19937_64& rng) {
  std::normal_distribution<double> nf(0.0, c.opt.fuel_sigma);
  const double ftrue = std::clamp(c.opt.fuel + nf(rng), 0.0, 1.0);
  const Vector3d m = solve(*c.sc, intact_state(*c.sc, ftrue)).mpa;
  const Vector3d b = noisy_mpa(m, rng, c.opt.sigma_rad), a = noisy_mpa(m, rng, c.opt.sigma_rad);
  bt_locate_result r;
  const int rc = c.locate(b, a, r);
  if (rc != BT_OK && rc != BT_E_NO_FIT)
    throw std::runtime_error(std::string("bt_locate: ") + bt_strerror(rc));
  return r.no_break_probability < 0.5;
}

// Counts and medians of the trials `keep` selects (failures included in
// every count, left out of the medians).
template <class Keep>
RegionStats summarise(const std::vector<Trial>& trials, Keep keep) {
  RegionStats s;
  std::vector<double> w, c1, c0;
  for (const Trial& t : trials) {
    if (t.region < 0 || !keep(t)) continue;
    s.n++;
    if (t.failed) {
      s.failed++;
      continue;
    }
    s.boom_right += t.boom_right;
    s.covered += t.covered;
    s.mode_sure += t.mode_sure;
    s.mode_right += t.mode_sure && t.mode_right;
    w.push_back(t.width);
    c1.push_back(t.crb);
    c0.push_back(t.crb_nofuel);
  }
  s.median_width_m = median(w);
  s.median_crb_fuel_m = median(c1);
  s.median_crb_m = median(c0);
  return s;
}

void aggregate(const Context& c, const std::vector<Trial>& trials, SingleValidation& v) {
  for (size_t r = 0; r < c.regions.size(); ++r) {
    RegionStats s = summarise(trials, [&](const Trial& t) { return t.region == int(r); });
    s.name = c.regions[r].name;
    s.tip = c.regions[r].tip;
    const BoomRegion* g = find_region(c.boom_regions[c.regions[r].booms[0]], int(r));
    s.lo_m = g->lo_m;
    s.hi_m = g->hi_m;
    v.regions.push_back(s);
  }
  v.all = summarise(trials, [](const Trial&) { return true; });
  v.all.name = "all";
  for (const Trial& t : trials)
    if (t.region >= 0 && t.beyond_tip) {
      v.beyond_tip_n++;
      v.beyond_tip_right += !t.failed && t.boom_right;
    }
  const double l1 = c.sc->booms[0].parts.part_start(1);
  for (int b = 0; b < c.opt.width_bins; ++b) {
    const double x0 = l1 * b / c.opt.width_bins, x1 = l1 * (b + 1) / c.opt.width_bins;
    RegionStats s =
        summarise(trials, [&](const Trial& t) { return t.boom == 0 && t.x >= x0 && t.x < x1; });
    v.bins.push_back(
        {0.5 * (x0 + x1), s.n - s.failed, s.median_width_m, s.median_crb_fuel_m, s.median_crb_m});
  }
}

}  // namespace

SingleValidation validate_single(const Spacecraft& sc, const Loaded& L,
                                 const SingleValidationOptions& opt, io::Progress* progress) {
  if (opt.trials < 0 || opt.noise_trials < 0 || !(opt.sigma_rad > 0) || !(opt.fuel_sigma >= 0))
    throw InputError("validate-locate: trials must be >= 0, sigma > 0, fuel sigma >= 0");
  require_spacecraft(L, sc, "the spacecraft given", "validate-locate");
  require_fuel_inside(L, opt.fuel, "--fuel", "validate-locate");
  Context c{&sc, &L, opt, spacecraft_regions(sc), {}, budget_sigma(L)};
  for (const Boom& b : sc.booms) c.boom_regions.push_back(boom_regions(b.parts));
  fuel_neighbours(L, opt.fuel, c.on, c.lo, c.hi);
  std::vector<Trial> trials(opt.trials);
  std::vector<int> noise(opt.noise_trials, 0);  // 1 false call, 2 failed
  parallel_for(opt.trials + opt.noise_trials, opt.threads, [&](int i) {
    std::mt19937_64 rng(opt.seed * 1000003ull + static_cast<unsigned long long>(i));
    try {
      if (i < opt.trials)
        break_trial(c, i, rng, trials[i]);
      else
        noise[i - opt.trials] = noise_trial(c, rng) ? 1 : 0;
    } catch (const std::exception&) {  // counted: a failed trial is a failure
      if (i < opt.trials)
        trials[i].failed = true;
      else
        noise[i - opt.trials] = 2;
    }
    if (progress) progress->step();
  });
  SingleValidation v;
  v.opt = opt;
  v.spacecraft = sc.name;
  v.hash = spacecraft_hash(sc);
  v.n_tables = L.t.size();
  v.model_sigma_rad = c.msig;
  aggregate(c, trials, v);
  for (int x : noise) {
    v.noise_n++;
    v.noise_false += x != 0;  // a failed noise trial counts as a false call
    v.noise_failed += x == 2;
  }
  return v;
}

std::vector<ValidationGoal> SingleValidation::goals() const {
  std::vector<ValidationGoal> g;
  auto pct = [](int k, int n) { return n > 0 ? 100.0 * k / n : NAN; };
  g.push_back({"boom identified where the break removes more than the tip hardware",
               pct(beyond_tip_right, beyond_tip_n), 99.9, 100.0, beyond_tip_n, "%"});
  for (const RegionStats& r : regions)
    g.push_back({"99.73 % set coverage, " + r.name, pct(r.covered, r.n), 99.43, 100.0, r.n, "%"});
  for (const RegionStats& r : regions)
    g.push_back({"median width / Cramer-Rao width with fuel, " + r.name,
                 r.median_width_m / r.median_crb_fuel_m, 0.0, 1.2, r.n - r.failed, "x"});
  g.push_back(
      {"false break calls on pure noise", pct(noise_false, noise_n), 0.0, 0.3, noise_n, "%"});
  return g;
}

bool SingleValidation::met() const {
  for (const ValidationGoal& g : goals())
    if (g.n > 0 && !g.met()) return false;
  return true;
}

std::string single_validation_text(const SingleValidation& v) {
  std::string o;
  char b[512];
  auto add = [&](const char* fmt, auto... a) {
    std::snprintf(b, sizeof b, fmt, a...);
    o += b;
  };
  add("validate-locate: spacecraft %s (%s), %d break trials stratified over %zu regions (every "
      "boom "
      "that has the region, both modes), %d pure-noise trials\n",
      v.spacecraft.c_str(), hash_text(v.hash).c_str(), v.opt.trials, v.regions.size(),
      v.opt.noise_trials);
  add("truth: full model solve(); estimator: bt_locate on %zu tables; nominal fuel %.3f, true fuel "
      "~ "
      "N(nominal, %.3f)\n",
      v.n_tables, v.opt.fuel, v.opt.fuel_sigma);
  add("MPA noise %.6f deg, 1 sigma per transverse axis per observation; table model sigma %.2e "
      "deg\n\n",
      v.opt.sigma_rad * kDeg, v.model_sigma_rad * kDeg);
  add("%-30s %-19s %6s %6s %9s %8s %9s %10s %10s %10s %10s\n", "region", "X on first boom (m)", "n",
      "failed", "boom_ok%", "cover%", "mode_ok%", "mode_sure%", "med_w_m", "crb3s_f_m", "crb3s_m");
  auto row = [&](const RegionStats& r, const std::string& span) {
    const int n = std::max(r.n, 1);
    add("%-30s %-19s %6d %6d %9.3f %8.3f %9.3f %10.3f %10.4g %10.4g %10.4g\n", r.name.c_str(),
        span.c_str(), r.n, r.failed, 100.0 * r.boom_right / n, 100.0 * r.covered / n,
        100.0 * r.mode_right / std::max(r.mode_sure, 1), 100.0 * r.mode_sure / n, r.median_width_m,
        r.median_crb_fuel_m, r.median_crb_m);
  };
  for (const RegionStats& r : v.regions) {
    char span[64];
    std::snprintf(span, sizeof span, "%.3f-%.3f", r.lo_m, r.hi_m);
    row(r, span);
  }
  row(v.all, "");
  o += "\ngoals (failed trials count as misses):\n";
  for (const ValidationGoal& g : v.goals())
    add("  %-72s %8.4g %-2s of %6d  (goal %g..%g %s)  %s\n", g.name.c_str(), g.measured,
        g.unit.c_str(), g.n, g.lo, g.hi, g.unit.c_str(),
        g.n == 0 ? "n/a" : (g.met() ? "met" : "MISSED"));
  add("\nwidth vs position on boom 1's first part (median per bin; crb3s_f: Cramer-Rao 3-sigma "
      "full "
      "width with fuel uncertainty, crb3s: without):\n%8s %6s %10s %10s %10s\n",
      "X_m", "n", "med_w_m", "crb3s_f_m", "crb3s_m");
  for (const WidthBin& w : v.bins)
    add("%8.2f %6d %10.4g %10.4g %10.4g\n", w.x_m, w.n, w.median_width_m, w.median_crb_fuel_m,
        w.median_crb_m);
  return o;
}

nlohmann::json single_validation_json(const SingleValidation& v) {
  auto fin = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  auto region = [&](const RegionStats& r) {
    return nlohmann::json{{"name", r.name},
                          {"first_boom_span_m", {r.lo_m, r.hi_m}},
                          {"tip_hardware", r.tip},
                          {"n", r.n},
                          {"failed", r.failed},
                          {"boom_right", r.boom_right},
                          {"covered", r.covered},
                          {"mode_sure", r.mode_sure},
                          {"mode_right", r.mode_right},
                          {"median_width_m", fin(r.median_width_m)},
                          {"median_crb3s_fuel_m", fin(r.median_crb_fuel_m)},
                          {"median_crb3s_m", fin(r.median_crb_m)}};
  };
  nlohmann::json j;
  j["spacecraft"] = {{"name", v.spacecraft}, {"hash", hash_text(v.hash)}};
  j["options"] = {{"trials", v.opt.trials},
                  {"noise_trials", v.opt.noise_trials},
                  {"fuel", v.opt.fuel},
                  {"fuel_sigma", v.opt.fuel_sigma},
                  {"sigma_deg", v.opt.sigma_rad * kDeg},
                  {"seed", v.opt.seed},
                  {"tables", v.n_tables},
                  {"model_sigma_deg", v.model_sigma_rad * kDeg}};
  for (const RegionStats& r : v.regions) j["regions"].push_back(region(r));
  j["all"] = region(v.all);
  j["noise"] = {{"n", v.noise_n}, {"false_calls", v.noise_false}, {"failed", v.noise_failed}};
  for (const ValidationGoal& g : v.goals())
    j["goals"].push_back({{"name", g.name},
                          {"measured", fin(g.measured)},
                          {"range", {g.lo, g.hi}},
                          {"unit", g.unit},
                          {"n", g.n},
                          {"met", g.n == 0 ? nlohmann::json(nullptr) : nlohmann::json(g.met())}});
  j["met"] = v.met();
  for (const WidthBin& w : v.bins)
    j["width_bins"].push_back({{"x_m", w.x_m},
                               {"n", w.n},
                               {"median_width_m", fin(w.median_width_m)},
                               {"median_crb3s_fuel_m", fin(w.median_crb_fuel_m)}});
  return j;
}

std::string width_csv_text(const SingleValidation& v) {
  std::string o =
      "# x_bin_centre_m median_width_m median_crb3s_fuel_m median_crb3s_m (validate-locate, " +
      v.spacecraft + ", boom 1, " + std::to_string(v.opt.trials) + " trials)\n";
  char b[160];
  for (const WidthBin& w : v.bins)
    if (w.n > 0) {
      std::snprintf(b, sizeof b, "%.6g %.6g %.6g %.6g\n", w.x_m, w.median_width_m,
                    w.median_crb_fuel_m, w.median_crb_m);
      o += b;
    }
  return o;
}

}  // namespace boomtab
