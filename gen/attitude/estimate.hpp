// From attitude telemetry to steady-state MPA estimates: `boomtab attitude`.
//
// What is estimated.  The spacecraft's angular momentum H is fixed in
// inertial space between disturbances.  Its direction in the body frame,
// h_b(t) = R(t)^T H (R: the attitude), is the body's spin axis: it stays on
// the MPA once the nutation has decayed, and cones around the MPA while the
// body nutates.  Every sample gives two numbers, the gnomonic coordinates y
// of h_b about a reference near the MPA, with the star tracker's noise.
// The model of y over a steady segment (between events) is linear in all
// but a few parameters:
//   y(t) = mu                                    the MPA (per segment)
//        + G(t) (dH_k + (t - t_k) dH'_k)         correction of H and a slow drift
//                                                (per block between disturbances;
//                                                G(t) = d y / d H, spins with the body)
//        + sum_j exp(-(t - d_j) / tau_j) [a_j cos phi_j(t) + b_j sin phi_j(t)]
//                                                every nutation since its onset d_j,
//   phi_j(t) = lambda_j (t - d_j) + kappa_j (1 - exp(-2 (t - d_j) / tau_j))
// (kappa: the nutation frequency's drift with the squared amplitude).  So
// the nutating samples inform the MPA as much as the steady ones; nothing
// is thrown away.  The nonlinear lambda, tau, kappa come from a Ceres fit of
// each nutation; the rest is one weighted linear least-squares problem
// (Eigen), with H relinearised until it stops moving.
//
// Segmentation.  A disturbance (an event or a thruster pulse) starts a
// nutation and turns H: windows of about one spin period whose scatter
// about a steady rotation exceeds the noise mark its onset, a change-point
// fit places it between two samples.  Small events with no visible
// nutation are found as steps in the windowed means of the residuals.  A
// disturbance is an event (a break) when the MPA moves across it: the
// Wald chi^2 of the MPA shift (2 dof) above its threshold; otherwise it
// is a nutation without an MPA change (a thruster pulse) and both sides
// share the MPA.
//
// Uncertainty.  The random part comes from the fit's covariance with the
// noise per axis estimated from the residuals (or the file's sigma_arcsec,
// raised if the residuals say the data are noisier); the reported sigma
// adds the star tracker's alignment floor in quadrature.
#pragma once
#include <Eigen/Dense>
#include <cmath>
#include <string>
#include <vector>

#include "attitude/att_file.hpp"

namespace boomtab::att {

struct EstimateOptions {
  double alignment_sigma_deg = 0.001;    // systematic floor, 1-sigma per axis
  double event_chi2 = 13.8;              // MPA-shift chi2 (2 dof) for a break at a visible nutation
  double step_chi2 = 25.0;               // ... for a step found by scanning (look-elsewhere)
  double window_z = 6.0;                 // excess-scatter z of a window to call it nutating
  size_t max_nonlinear_samples = 20000;  // per nutation fit (every k-th sample beyond)
  // When set (a validation knowing the truth): each segment's Cramer-Rao
  // bound of the MPA at this noise per axis, all fitted parameters unknown.
  double crb_noise_arcsec = NAN;
  // The first segment's inertia tensor (kg m^2, body frame, about the CM)
  // when the spacecraft is known (NAN: unknown).  It predicts the body-frame
  // nutation rate, which chooses among the aliases of a nutation faster
  // than the sampling's Nyquist limit; without it the best fit chooses.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Constant(NAN);
  // Threads for the estimate's independent nutation fits (each start of a
  // restart set is fitted on its own; the results are the same for any
  // count).  1 where the caller already runs estimates in parallel
  // (validate-attitude's trials).
  int threads = 2;
};

// Torque-free body-frame nutation rate of a rigid body spinning at `spin`
// (rad/s) about its major axis: spin sqrt((C - A)(C - B) / (A B)), which is
// spin (C - I_t) / I_t for an axisymmetric body.  NAN for an inertia that
// is not finite and positive definite.
double predicted_nutation_rate(const Eigen::Matrix3d& inertia, double spin);

struct Nutation {
  std::string kind;  // "event", "pulse" (no MPA change) or "initial" (present at the start)
  double onset_s = 0;
  double amplitude_deg = 0,
         amplitude_sigma_deg = 0;     // half-angle at the onset (ellipse semi-major)
  double tau_s = 0, tau_sigma_s = 0;  // amplitude e-folding time
  double frequency_rad_s = 0, frequency_sigma_rad_s = 0;  // body-frame nutation frequency
  double kappa_rad = 0;                                   // amplitude-dependent phase drift
  // The frequency's aliases at the sampling rate (|+-f + k 2 pi / dt|):
  // how many were compared, the chi2 of the next best minus the chosen
  // one's (NAN: no other; below ~25 the samples hardly tell them apart),
  // what chose it ("fit", or "model": the spacecraft's predicted rate), and
  // whether it lies above the Nyquist limit pi / dt.
  int aliases = 1;
  double alias_dchi2 = NAN;
  std::string chosen_by = "fit";
  bool above_nyquist = false;
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  // coefficients
};

struct Segment {
  double t_start = 0, t_end = 0;  // first and last sample, s since the epoch
  long n_samples = 0;             // samples used
  long n_steady = 0;              // of which the nutation was below the noise
  // The segment's tangent frame, centred on its MPA: e1 is the projection of
  // OCS X, e2 = ref x e1; mu and cov are gnomonic coordinates in it.
  Eigen::Vector3d ref = Eigen::Vector3d::UnitZ(), e1 = Eigen::Vector3d::UnitX(),
                  e2 = Eigen::Vector3d::UnitY();
  Eigen::Vector2d mu = Eigen::Vector2d::Zero();
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();   // random part, rad^2
  Eigen::Vector3d mpa = Eigen::Vector3d::UnitZ();  // unit, OCS
  double sigma_random_deg[2] = {0, 0};             // per transverse axis (e1, e2)
  double sigma_deg[2] = {0, 0};                    // with the alignment floor
  double correlation = 0;
  double crb_deg[2] = {NAN, NAN};  // Cramer-Rao bound per axis (EstimateOptions::crb_noise_arcsec)
  double spin_rate_rpm = 0, spin_rate_sigma_rpm = 0;  // settled (last steady samples)
  double fuel = NAN;                                  // mean fuel_fraction of the file's rows
  std::vector<int> nutations;                         // indices into Estimate::nutations
};

struct Event {
  // The posterior median of the event time, its standard deviation and its
  // central 68.27 % and 99.73 % intervals (event_time.hpp).
  double time_s = 0, time_sigma_s = 0, time_lo_s = 0, time_hi_s = 0;
  double time_lo3_s = 0, time_hi3_s = 0;
  double shift_deg = 0, shift_sigma_deg = 0, chi2 = 0;
  int nutation = -1;       // index of the nutation it started (-1: none seen)
  bool from_scan = false;  // found as a step, not by its nutation
};

struct Disturbance {  // a nutation onset without an MPA change
  double time_s = 0, time_sigma_s = 0, chi2 = 0;
  int nutation = -1;
};

struct Noise {
  bool estimated = true;               // false: sigma_arcsec column used
  double sigma_arcsec[2] = {0, 0};     // per tangent axis, as used
  double residual_arcsec[2] = {0, 0};  // RMS of the residuals, per axis
  double given_arcsec = NAN;           // median sigma_arcsec of the file
  double chi2_per_dof = 0;
};

struct GyroSummary {
  bool present = false;
  long samples = 0;
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  // rad/s, from the steady samples
  double noise_rad_s = 0;
};

struct Estimate {
  std::string source;
  bool iso_time = false;
  double epoch = 0;
  long n_samples = 0, n_dropped = 0, sign_flips = 0, normalised = 0;
  double median_dt_s = 0, span_s = 0;
  std::vector<std::pair<double, double>> gaps;  // (start, length) s
  double spin_rate_rpm = 0;                     // file median
  // Tangent frame of the per-window series (about the file's median spin axis).
  Eigen::Vector3d ref = Eigen::Vector3d::UnitZ(), e1 = Eigen::Vector3d::UnitX(),
                  e2 = Eigen::Vector3d::UnitY();
  double alignment_sigma_deg = 0;
  Noise noise;
  GyroSummary gyro;
  std::vector<Segment> segments;
  std::vector<Event> events;              // between segments k and k + 1
  std::vector<Disturbance> disturbances;  // nutations without an MPA change
  std::vector<Nutation> nutations;
  std::vector<std::string> notes;  // what the tool decided and why (printed)

  // Series for the plots (one entry per window of about a spin period).
  struct WindowPoint {
    double t = 0;
    Eigen::Vector2d axis = Eigen::Vector2d::Zero();  // local spin axis, gnomonic (rad)
    double nutation_deg = NAN;  // measured RMS nutation half-angle, noise removed (NaN: none)
    double fitted_deg = 0;      // the model's RMS nutation in the window
    double floor_deg = 0;       // the measurement's noise floor
    bool usable = false;
  };
  std::vector<WindowPoint> windows;
  // The body-frame spin axis (direction of H), at most 20000 samples.
  struct TrackPoint {
    double t = 0;
    Eigen::Vector3d dir = Eigen::Vector3d::UnitZ();
  };
  std::vector<TrackPoint> track;
};

// Throws InputError when the data cannot give an answer (too few samples,
// sampling locked to the spin, ...), naming the file and the reason.
Estimate estimate_attitude(const AttData& d, const EstimateOptions& opt = {});

}  // namespace boomtab::att
