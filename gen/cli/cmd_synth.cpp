// boomtab synth: synthetic `boomtab.obs/1` observations from the nominal
// spacecraft plus effects of the shared vocabulary, with Gaussian MPA noise.
// The file declares its spacecraft (`# spacecraft_hash:`); both outputs are
// written atomically and a failed write is an error naming the file.
#include <cstdio>
#include <random>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/diagnose_args.hpp"
#include "diagnose/synth.hpp"
#include "io/files.hpp"

namespace boomtab::cli {

namespace {

struct SynthArgs {
  std::string spacecraft, states, out, truth, fuel_range = "0.1,0.95", spin;
  std::vector<std::string> effects, params;
  int random = 0;
  double noise_deg = 0.001, p_broken = 0.5, time_span = 0;
  uint64_t seed = 1;
};

std::vector<diag::ObsRow> draw_rows(const Spacecraft& sc, const SynthArgs& a,
                                    std::mt19937_64& rng) {
  using namespace diag;
  if (!a.states.empty()) {
    ReadOptions ro;
    ro.require_mpa = false;
    return read_obs_file(a.states, sc.booms.size(), ro).rows;
  }
  if (a.random < 1) throw InputError("synth: give --states FILE or --random N (N >= 1)");
  StateDraw d;
  const std::vector<double> fr = number_pair(a.fuel_range, "--fuel-range");
  if (!(fr[0] >= 0 && fr[0] <= fr[1] && fr[1] <= 1))
    throw InputError("--fuel-range: expected lo,hi with 0 <= lo <= hi <= 1");
  check_range(a.p_broken, 0, 1, "--broken-fraction");
  d.fuel_lo = fr[0];
  d.fuel_hi = fr[1];
  d.p_broken = a.p_broken;
  return random_rows(sc, a.random, d, rng);
}

// Optional time tags (row order, evenly over the span) and spin rates.
void tag_rows(const SynthArgs& a, std::vector<diag::ObsRow>& rows, std::mt19937_64& rng) {
  check_range(a.time_span, 0, 1e12, "--time-span");
  if (a.time_span > 0)
    for (size_t i = 0; i < rows.size(); ++i) {
      rows[i].t = a.time_span * double(i) / double(std::max<size_t>(1, rows.size() - 1));
      char b[32];
      std::snprintf(b, sizeof b, "%.6g", rows[i].t);
      rows[i].time = b;
    }
  if (a.spin.empty()) return;
  const std::vector<double> s = number_pair(a.spin, "--spin-rpm");
  if (!(s[0] >= 0 && s[0] <= s[1]))
    throw InputError("--spin-rpm: expected lo,hi with 0 <= lo <= hi");
  std::uniform_real_distribution<double> U(s[0], s[1]);
  for (auto& r : rows) {
    r.has_spin = true;
    r.spin_rate_rpm = U(rng);
  }
}

std::string truth_text(const Spacecraft& sc, const std::vector<diag::Effect>& effects,
                       const SynthArgs& a) {
  nlohmann::json t = nlohmann::json::array();
  for (const diag::Effect& e : effects) {
    nlohmann::json p = nlohmann::json::object();
    const auto names = diag::effect_param_names(e.name, sc);
    for (size_t k = 0; k < names.size(); ++k) p[names[k]] = e.params[k];
    t.push_back({{"name", e.name}, {"params", p}});
  }
  return nlohmann::json{{"effects", t},
                        {"noise_deg", a.noise_deg},
                        {"seed", a.seed},
                        {"spacecraft", sc.name},
                        {"spacecraft_hash", diag::hex_hash(spacecraft_hash(sc))}}
             .dump(2) +
         "\n";
}

void run_synth(const SynthArgs& a) {
  using namespace diag;
  check_range(a.noise_deg, 1e-12, 90, "--noise-deg");
  const Spacecraft sc = a.spacecraft.empty() ? default_spacecraft() : load_spacecraft(a.spacecraft);
  const std::vector<Effect> effects = effects_from_args(sc, a.effects, a.params);
  std::mt19937_64 rng(a.seed);
  std::vector<ObsRow> rows = draw_rows(sc, a, rng);
  tag_rows(a, rows, rng);
  synth_rows(sc, effects, rows, a.noise_deg, rng);
  io::write_file_atomic(
      a.out, write_obs_text(rows, sc.booms.size(),
                            {"boomtab.obs/1 written by boomtab synth (effects withheld)",
                             "spacecraft: " + sc.name, hash_comment(spacecraft_hash(sc))}));
  if (!a.truth.empty()) io::write_file_atomic(a.truth, truth_text(sc, effects, a));
  std::printf("synth: %zu observations -> %s\n", rows.size(), a.out.c_str());
}

}  // namespace

void add_synth(CLI::App& app) {
  auto* sub =
      app.add_subcommand("synth", "Synthetic observations (boomtab.obs/1) with unmodelled effects");
  auto a = std::make_shared<SynthArgs>();
  sub->add_option("--spacecraft", a->spacecraft,
                  "Spacecraft description; default: built-in MMS-like");
  sub->add_option("--effect", a->effects,
                  "Effect of the vocabulary (repeatable); none for pure noise")
      ->required();
  sub->add_option("--param", a->params, "Effect parameter k=v or effect.k=v (repeatable)");
  auto* st = sub->add_option("--states", a->states,
                             "CSV of states: the obs columns without mpa_* and sigma_deg");
  auto* rn =
      sub->add_option("--random", a->random, "Draw N random states (fuel, boom fractions, modes)");
  st->excludes(rn);
  sub->add_option("--fuel-range", a->fuel_range, "--random: fill fraction range lo,hi")
      ->capture_default_str();
  sub->add_option("--broken-fraction", a->p_broken, "--random: share of rows with a shortened boom")
      ->capture_default_str();
  sub->add_option("--noise-deg", a->noise_deg, "1 sigma MPA noise per transverse axis (deg), > 0")
      ->capture_default_str();
  sub->add_option("--time-span", a->time_span,
                  "Tag the rows with times spread evenly over [0, SPAN] (0: no time column)")
      ->capture_default_str();
  sub->add_option("--spin-rpm", a->spin, "Spin rates drawn uniformly in lo,hi rpm (default: none)");
  sub->add_option("--seed", a->seed, "Random seed")->capture_default_str();
  sub->add_option("--out", a->out, "Output observation file")->required();
  sub->add_option("--truth", a->truth, "Also write the effects and parameters used (JSON)");
  sub->callback([a] { run_synth(*a); });
}

}  // namespace boomtab::cli
