// The observation rows under a model of effects: residuals in the tangent
// plane of each row's predicted MPA, evaluated in parallel over rows. A
// model is a list of effect names (vocabulary order not required) and its
// free parameters u, each in units of the effect's typical scale.
#pragma once
#include <atomic>
#include <string>
#include <vector>

#include "diagnose/effects.hpp"
#include "io/progress.hpp"

namespace boomtab::diag {

struct FitData {
  const Spacecraft* sc = nullptr;
  std::vector<ObsState> states;
  std::vector<Vector3d> obs;
  std::vector<double> sigma_rad;
  int threads = 1;
  io::Progress* progress = nullptr;     // one step per model solve, when set
  mutable std::atomic<long> solves{0};  // model solves made for this data
  size_t n() const { return states.size(); }
};

// Number of free parameters of a model made of `effects`.
int model_dim(const Spacecraft& sc, const std::vector<std::string>& effects);

// Effects with physical parameters from free ones (missing entries of u are 0).
std::vector<Effect> model_effects(const Spacecraft& sc, const std::vector<std::string>& effects,
                                  const std::vector<double>& u);

// True if every bounded parameter (mass scales, tank fractions) is above
// -0.9, the limit the fits keep to.
bool model_physical(const Spacecraft& sc, const std::vector<std::string>& effects,
                    const std::vector<double>& u);

// The solver settings of every diagnosis evaluation: 1e-13 rad, far below
// any finite-difference step's effect, so derivatives are smooth.
SolveOptions eval_solve_options();

// Residuals (rad, 2-D) of the rows `rows` (empty: all) of `d` for the model
// at `u`, into out[i] for each row i; false if the model cannot be solved
// there (unphysical parameters, no convergence).
bool model_residuals(const FitData& d, const std::vector<std::string>& effects,
                     const std::vector<double>& u, std::vector<Vector2d>& out,
                     const std::vector<int>& rows = {});

// Several models at once, one task per (model, row): out[m][i].
bool models_residuals(const FitData& d, const std::vector<std::vector<std::string>>& effects,
                      const std::vector<std::vector<double>>& u,
                      std::vector<std::vector<Vector2d>>& out);

// chi2 of residuals over rows (empty: all) in units of each row's sigma.
double chi2_of(const FitData& d, const std::vector<Vector2d>& r, const std::vector<int>& rows = {});

// Index of effect `name`'s free parameters inside a model's free vector.
struct Block {
  int at = 0, k = 0;
};
Block block_of(const Spacecraft& sc, const std::vector<std::string>& model,
               const std::string& name);

}  // namespace boomtab::diag
