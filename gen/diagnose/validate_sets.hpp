// Data sets of the validation: a truth (effects of the vocabulary, or one
// out of it), rows on a mission timeline (time tags, fuel falling with
// time, spin rates), the truth's amplitude scaled to a target noise-free gap
// chi2, and the observations synthesised from it. Also the further rows a
// diagnosis recommends, synthesised from the same truth.
#pragma once
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"

namespace boomtab::diag {

constexpr double kSigmaDeg = 0.001;  // the issues' gap chi2 are stated at this sigma

struct Truth {
  std::vector<Effect> vocab;  // effects of the vocabulary
  std::string oov;            // or one outside it (oov.hpp), "" if none
  std::vector<double> oov_params;
  double t0 = 0, t1 = 0;  // the time span the truth refers to (epochs, drifts)
  bool empty() const { return vocab.empty() && oov.empty(); }
  std::string describe(const Spacecraft& sc) const;
};

// The noise-free MPA of `row` under the truth.
Vector3d truth_mpa(const Spacecraft& sc, const Truth& t, const ObsRow& row);
// Noise-free gap chi2 of the truth against the nominal model at `sigma_deg`.
double gap_chi2(const Spacecraft& sc, const Truth& t, const std::vector<ObsRow>& rows,
                double sigma_deg = kSigmaDeg);
// Observations: the truth plus N(0, noise) per transverse axis.
void synth_truth(const Spacecraft& sc, const Truth& t, std::vector<ObsRow>& rows, double noise_deg,
                 std::mt19937_64& rng);

struct SetSpec {
  std::string kind;                // single, none, two, oov
  std::vector<std::string> names;  // vocabulary effects, or the one oov effect
  std::vector<double> targets;     // gap chi2 per effect
  uint64_t seed = 0;
};

struct MadeSet {
  Truth truth;
  std::vector<ObsRow> rows;  // observed
  bool narrow = false, broken_heavy = false;
  double gap = 0;
  std::vector<double> gap_each;
};

MadeSet make_set(const Spacecraft& sc, const SetSpec& spec);

// The rows of a plan step at its state (fuel drawn in its band), after the
// last time tag, observed from the truth with kSigmaDeg noise.
std::vector<ObsRow> further_rows(const Spacecraft& sc, const Truth& t, const PlanStep& step,
                                 const std::vector<ObsRow>& existing, std::mt19937_64& rng);

// NAME.truth.json as written by `synth --truth` or validate-diagnosis --dump.
Truth read_truth(const Spacecraft& sc, const std::string& path);
std::string truth_json_text(const Spacecraft& sc, const Truth& t, double gap);

}  // namespace boomtab::diag
