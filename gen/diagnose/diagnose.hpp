// Sim-to-real gap diagnosis: where the residual of the nominal model lies
// (regimes), which effect of the vocabulary explains it (Ceres fits ranked by
// BIC and cross-validated held-out error, forward selection for further
// effects), and how far the gap shrinks on held-out rows.
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diagnose/obs.hpp"

namespace boomtab::diag {

struct DiagnoseOptions {
  std::vector<std::string> effects;  // candidates; empty: the whole vocabulary
  int max_added = 2;                 // forward-selection steps after the first effect
  int folds = 10;       // cross-validation folds (stratified by regime); >= n gives leave-one-out
  int threads = 0;      // candidate fits in parallel; 0: hardware concurrency
  double alpha = 0.01;  // family-wise false-detection rate of one selection step
};

struct Diagnosis {
  nlohmann::json json;  // boomtab.diagnosis/1
  std::string summary;  // human-readable
  // The same answer in plain fields (validation, tests).
  std::string verdict;
  std::vector<std::string> confused_with;
  std::vector<std::string> added;
  std::vector<std::vector<std::string>> added_confused_with;
  std::vector<Effect> final_effects;  // fitted, verdict then added
  std::vector<std::vector<double>> final_sigma;
  double noise_floor_deg = 0;
  double heldout_before_deg = 0, heldout_after_deg = 0;
  // Per-row data for plots: residual magnitudes (deg) before and after.
  std::vector<double> before_deg, after_deg;
};

// Only from the observation rows: nothing else about the data is used.
Diagnosis diagnose(const Spacecraft& sc, const ObsSet& obs, const DiagnoseOptions& opt = {});

// PNG plots (gnuplot) of the residuals before and after against fuel
// fraction and break location. Returns the files written; throws
// std::runtime_error when gnuplot fails (io/gnuplot.hpp).
std::vector<std::string> write_plots(const Spacecraft& sc, const ObsSet& obs, const Diagnosis& d,
                                     const std::string& dir);

}  // namespace boomtab::diag
