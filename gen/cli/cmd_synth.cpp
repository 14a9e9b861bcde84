// boomtab synth: synthetic `boomtab.obs/1` observations from the nominal
// spacecraft plus effects of the shared vocabulary, with Gaussian MPA noise.
#include <cstdio>
#include <fstream>
#include <random>

#include "cli/common.hpp"
#include "cli/commands.hpp"
#include "diagnose/synth.hpp"

namespace boomtab::cli {

void add_synth(CLI::App& app) {
  auto* sub =
      app.add_subcommand("synth", "Synthetic observations (boomtab.obs/1) with unmodelled effects");
  struct Args {
    std::string spacecraft, states, out, truth, fuel_range = "0.1,0.95";
    std::vector<std::string> effects, params;
    int random = 0;
    double noise_deg = 0.001, p_broken = 0.5;
    uint64_t seed = 1;
  };
  auto a = std::make_shared<Args>();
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
  sub->add_option("--fuel-range", a->fuel_range, "--random: fill fraction range lo,hi");
  sub->add_option("--broken-fraction", a->p_broken,
                  "--random: share of rows with a shortened boom");
  sub->add_option("--noise-deg", a->noise_deg, "1 sigma MPA noise per transverse axis (deg)");
  sub->add_option("--seed", a->seed, "Random seed");
  sub->add_option("--out", a->out, "Output observation file")->required();
  sub->add_option("--truth", a->truth, "Also write the effects and parameters used (JSON)");
  sub->callback([a] {
    using namespace diag;
    const Spacecraft sc =
        a->spacecraft.empty() ? default_spacecraft() : load_spacecraft(a->spacecraft);
    std::vector<Effect> effects = effects_from_args(sc, a->effects, a->params);
    std::mt19937_64 rng(a->seed);
    std::vector<ObsRow> rows;
    if (!a->states.empty()) {
      ReadOptions ro;
      ro.require_mpa = false;
      rows = read_obs_file(a->states, sc.booms.size(), ro).rows;
    } else if (a->random > 0) {
      StateDraw d;
      const std::vector<double> fr = parse_list(a->fuel_range, "--fuel-range");
      if (fr.size() != 2 || !(fr[0] >= 0 && fr[0] <= fr[1] && fr[1] <= 1))
        throw InputError("--fuel-range: expected lo,hi with 0 <= lo <= hi <= 1");
      if (!(a->p_broken >= 0 && a->p_broken <= 1))
        throw InputError("--broken-fraction: must be in [0, 1]");
      d.fuel_lo = fr[0];
      d.fuel_hi = fr[1];
      d.p_broken = a->p_broken;
      rows = random_rows(sc, a->random, d, rng);
    } else {
      throw InputError("synth: give --states FILE or --random N");
    }
    synth_rows(sc, effects, rows, a->noise_deg, rng);
    std::ofstream f(a->out, std::ios::binary);
    if (!f) throw InputError(a->out + ": cannot write");
    f << write_obs_text(rows, sc.booms.size(),
                        {"boomtab.obs/1 written by boomtab synth (effects withheld)"});
    if (!f) throw InputError(a->out + ": write failed");
    if (!a->truth.empty()) {
      nlohmann::json t = nlohmann::json::array();
      for (const Effect& e : effects) {
        nlohmann::json p = nlohmann::json::object();
        const auto names = effect_param_names(e.name, sc);
        for (size_t k = 0; k < names.size(); ++k) p[names[k]] = e.params[k];
        t.push_back({{"name", e.name}, {"params", p}});
      }
      std::ofstream tf(a->truth);
      tf << nlohmann::json{{"effects", t}, {"noise_deg", a->noise_deg}, {"seed", a->seed}}.dump(2)
         << "\n";
    }
    std::printf("synth: %zu observations -> %s\n", rows.size(), a->out.c_str());
  });
}

}  // namespace boomtab::cli
