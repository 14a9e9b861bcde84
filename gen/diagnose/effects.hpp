// The shared vocabulary of unmodelled effects (formats README sec. 5): names,
// parameters, and how each one changes the nominal spacecraft, the boom
// state or the observed direction. Synth and diagnose both go through
// `apply_effects` + `predict_mpa`, so what is generated is what is searched.
#pragma once
#include <Eigen/Dense>
#include <string>
#include <vector>

#include "model/solver.hpp"

namespace boomtab::diag {

using Eigen::Vector2d;

// Vocabulary order (also the order of the report's ties); "none" last.
const std::vector<std::string>& effect_names();
bool is_effect(const std::string& name);
// Parameter names of an effect for this spacecraft (fuel_asymmetry: d1..dK).
std::vector<std::string> effect_param_names(const std::string& name, const Spacecraft& sc);
// Typical magnitude of each parameter: fits work in units of it, and it sets
// what "small" means for a parameter the data do not constrain. Derived from
// the spacecraft's dry body where the parameter has units (m, kg m^2).
std::vector<double> effect_param_scales(const std::string& name, const Spacecraft& sc);
// Mass scales and tank fractions: physical only above -1 (fits keep > -0.9).
bool effect_bounded(const std::string& name);
// False when the effect cannot change anything on this spacecraft (a tank
// asymmetry with one tank, tip hardware on booms without any).
bool effect_applicable(const std::string& name, const Spacecraft& sc);
// Number of free parameters (fuel_asymmetry: K-1, the last dk is -sum).
int effect_free_dim(const std::string& name, const Spacecraft& sc);
// Full parameter vector from the free one, and its Jacobian (full x free).
std::vector<double> full_from_free(const std::string& name, const Spacecraft& sc,
                                   const double* free);
Eigen::MatrixXd full_from_free_jacobian(const std::string& name, const Spacecraft& sc);

struct Effect {
  std::string name;
  std::vector<double> params;  // physical, full list in effect_param_names order
};

// The nominal spacecraft with effects applied. Throws InputError on
// parameters that make no physical sense (negative masses, sum of d != 0).
struct Applied {
  Spacecraft sc;
  bool all_undeployed = false;    // undeployed_on_spool
  double bx_rad = 0, by_rad = 0;  // mpa_bias
};
Applied apply_effects(const Spacecraft& nominal, const std::vector<Effect>& effects);

// The state as observed: fractions and the known undeployed booms.
struct ObsState {
  double fuel = 0;
  std::vector<double> f;
  std::vector<int> undeployed;  // 0-based
};
State to_state(const Spacecraft& sc, const ObsState& s, bool all_undeployed = false);

// MPA the model predicts as observed (bias included). Throws the solver's errors.
Vector3d predict_mpa(const Applied& a, const ObsState& s, const SolveOptions& opt = {});

// 2-D tangent-plane residual (rad) of `obs` about `model`: components along
// the images of X and Y under the shortest rotation taking Z onto `model`.
// Axes are unsigned: `obs` is flipped to the model's hemisphere.
Vector2d tangent_residual(const Vector3d& model, const Vector3d& obs);
// Inverse: the unit vector at tangent offset (a1, a2) rad from `m`.
Vector3d tangent_offset(const Vector3d& m, double a1, double a2);

// Short description "name(k=v, ...)".
std::string describe(const Effect& e, const Spacecraft& sc);

}  // namespace boomtab::diag
