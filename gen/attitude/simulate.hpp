// `boomtab simulate-attitude`: attitude telemetry (boomtab.att/1) of a
// spinning spacecraft with a nutation damper, with the inertia from the
// model (solve()) in each boom state, an optional event (booms shortened)
// and an optional thruster pulse, sensor noise, gaps and a truth record.
//
// At the start the body spins steadily about the MPA of the first state.
// At an event the inertia jumps.  A severed piece leaves without any
// impulse, so the attitude and the body rates are continuous and the piece
// carries away its own momentum: the remaining spacecraft's angular
// momentum jumps from I1 w to I2 w (smaller, and turned by the angle
// between I2 w and w) and is conserved from then on.  A boom that stops
// deploying (all shortened booms --undeployed) keeps its wire on board:
// nothing leaves, so the angular momentum is continuous and the body
// rates jump (I2 w+ = I1 w-, rotor's absolute rate unchanged).  A thruster
// pulse adds |h| tan(kick) to h perpendicular to the MPA: a nutation of
// half-angle `kick` with no inertia change.
#pragma once
#include <Eigen/Dense>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "attitude/att_file.hpp"
#include "attitude/dynamics.hpp"
#include "model/solver.hpp"

namespace boomtab::att {

struct Gap {
  double start_s = 0, length_s = 0;
};

struct SimOptions {
  double fuel = 0.3;
  State before, after;  // after: used when has_event
  bool has_event = false;
  double event_time_s = 0;
  bool has_kick = false;
  double kick_time_s = 0, kick_deg = 0, kick_dir_deg = 0;  // direction in the MPA's tangent plane
  double initial_nutation_deg = 0;                         // nutation present at the start
  double duration_s = 21600, rate_hz = 1, jitter_s = 0;    // jitter: 1-sigma of the time tags
  double spin_rpm = 3, tau_s = 1800;                       // chosen nutation time constant
  double sigma_arcsec = 10;                                // star tracker, 1-sigma per axis
  double misalign_arcsec = 0;  // star tracker alignment error, 1-sigma per axis (drawn)
  bool gyro = false;
  double gyro_noise_rad_s = 1e-5, gyro_bias_rad_s = 5e-6;  // bias: magnitude, random direction
  std::vector<Gap> gaps;
  double sign_flip_prob = 0;  // random sign flips on top of the q_w >= 0 convention
  bool sigma_column = false;  // write sigma_arcsec
  bool fuel_column = false;   // write fuel_fraction
  bool iso_time = false;      // ISO 8601 time tags from `epoch`
  double epoch = 1772366400;  // 2026-03-01T12:00:00Z
  unsigned long long seed = 1;
  double tol = 1e-13;  // integrator error bound per step
};

// One configuration with its linear modes (damper.hpp) and settled motion.
struct PhaseTruth {
  double start_s = 0;
  State state;
  Eigen::Matrix3d inertia;
  Eigen::Vector3d moments, mpa;  // model MPA (OCS, m_z > 0)
  Eigen::Vector3d mpa_measured;  // as the misaligned tracker sees it
  Eigen::Vector3d h_inertial;    // angular momentum in this phase (inertial)
  double spin_settled_rpm = 0;   // |h| / C
  Modes modes;                   // tau, nutation frequency at the settled spin
};

struct SimTruth {
  std::vector<PhaseTruth> phases;  // 1, or 2 with an event
  Damper damper;
  Eigen::Quaterniond misalignment = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  size_t samples = 0;
};

// Noise-free and measured samples.
struct SimSample {
  double t = 0;
  BodyState x;      // true state
  AttRow measured;  // what the file holds (t relative to epoch 0)
};

struct SimResult {
  std::vector<SimSample> samples;
  SimTruth truth;
};

// Throws InputError for options that break a rule (named), ConvergenceError
// from the model.
SimResult simulate(const Spacecraft& sc, const SimOptions& opt);

std::string sim_att_text(const SimResult& r, const SimOptions& opt);
nlohmann::json sim_truth_json(const Spacecraft& sc, const SimResult& r, const SimOptions& opt);

}  // namespace boomtab::att
