// Synthetic observations: nominal spacecraft + effects, Gaussian MPA noise.
#pragma once
#include <map>
#include <random>
#include <string>
#include <vector>

#include "diagnose/obs.hpp"

namespace boomtab::diag {

// How `--random N` (and the validation) draws boom states.
struct StateDraw {
  double fuel_lo = 0.1, fuel_hi = 0.95;  // fill fraction, uniform
  double p_broken = 0.5;                 // a row has a shortened boom
  double p_second = 0.1;                 // ... and a second one
  double p_tip_cut = 0.25;          // a cut lands in the tip hardware (preamp, thin wire, sphere)
  double p_known_undeployed = 0.1;  // a shortened boom is listed as undeployed
};
ObsState random_state(const Spacecraft& sc, const StateDraw& d, std::mt19937_64& rng);
std::vector<ObsRow> random_rows(const Spacecraft& sc, int n, const StateDraw& d,
                                std::mt19937_64& rng);

// Fills mpa and sigma_deg of `rows` from the nominal spacecraft with the
// effects, plus N(0, noise_deg) per transverse axis.
void synth_rows(const Spacecraft& nominal, const std::vector<Effect>& effects,
                std::vector<ObsRow>& rows, double noise_deg, std::mt19937_64& rng);

// "k=v" / "effect.k=v" assignments -> parameter vectors of the named effects.
// Throws InputError for missing, unknown or ambiguous parameters.
std::vector<Effect> effects_from_args(const Spacecraft& sc, const std::vector<std::string>& names,
                                      const std::vector<std::string>& assignments);

}  // namespace boomtab::diag
