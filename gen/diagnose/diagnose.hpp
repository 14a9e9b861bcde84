// Sim-to-real gap diagnosis: where the residual of the nominal model lies
// (regimes and time), which effects of the vocabulary explain it (select.hpp),
// how far the gap shrinks on held-out rows, whether anything is left
// (adequacy.hpp), what to observe next (next_obs.hpp) and where the fitted
// correction can be trusted (domain.hpp). The result is typed
// (diagnosis.hpp); report.hpp writes it as JSON and text.
#pragma once
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"
#include "io/progress.hpp"

namespace boomtab::diag {

struct DiagnoseOptions {
  std::vector<std::string> effects;  // candidates; empty: the whole vocabulary
  int max_added = 2;                 // effects beyond the first in the final model
  int folds = 10;                    // cross-validation folds (stratified by regime), 2 .. rows
  int threads = 1;                   // model solves in parallel, >= 1
  double alpha = 0.01;  // family-wise false-detection rate of the selection (and the time note)
  // Family-wise level of the explained-or-not tests (adequacy.hpp): the rate
  // at which a model that does explain the gap is flagged "not explained".
  // Apart from the selection's alpha: a false flag costs a second look, a
  // false effect a wrong answer, and the validation allows 5 % of the first
  // (measured on development seeds 101 and 202: 5 of 280 in-vocabulary and
  // `none` sets, the tests being conservative).
  double adequacy_alpha = 0.05;
  io::Progress* progress = nullptr;  // steps: model solves
  Provenance prov;  // tool version, inputs, spacecraft source (name and hash are filled in)
};

// Only from the observation rows: nothing else about the data is used.
// Throws InputError for options or data that cannot be diagnosed.
Diagnosis diagnose(const Spacecraft& sc, const ObsSet& obs, const DiagnoseOptions& opt = {});

// About how many model solves a diagnosis of `n_rows` makes (for progress).
long expected_solves(const Spacecraft& sc, size_t n_rows, const DiagnoseOptions& opt);

// PNG plots (gnuplot) of a diagnosis: residual directions before and after,
// the candidates compared, residual size against fuel and time, residuals
// against break location per boom. Returns the files written; throws
// std::runtime_error when gnuplot fails (io/gnuplot.hpp). Files are
// DIR/PREFIX_directions.png etc., with their data and script beside them.
std::vector<std::string> write_plots(const Spacecraft& sc, const ObsSet& obs, const Diagnosis& d,
                                     const std::string& dir,
                                     const std::string& prefix = "diagnosis");

}  // namespace boomtab::diag
