// The typed result of a diagnosis (computed by diagnose.hpp, written by
// report.hpp): where the nominal model misses, which effects explain it,
// how far the gap shrinks on held-out rows, whether anything is left, when
// the gap appeared, what to observe next, and where the fitted correction
// can be trusted. Angles in degrees unless a name says otherwise.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "diagnose/obs.hpp"

namespace boomtab::diag {

// Residuals of one group of rows ("fuel 0.2-0.4", "boom 2 cut in main wire").
struct RegimeStat {
  std::string dimension;  // fuel, state, boom, region, cell, time
  std::string regime;
  int n = 0;
  double rms_deg = 0, chi2 = 0, dof = 0, chi2_per_dof = 0;
  double gap_share = 0;  // share of the total excess chi2 (chi2 - dof) held here
  double p_value = 1;    // chi2 against its dof
};

// A change at one epoch: the most likely split of the timed rows, with the
// interval of epochs whose likelihood is within chi2 4 of the best (about
// 95 %), and its p-value after Bonferroni over the candidate epochs.
struct ChangePoint {
  bool found = false;
  double epoch = 0, epoch_lo = 0, epoch_hi = 0;
  int n_before = 0, n_after = 0;
  double chi2 = 0, p_value = 1;
  int dof = 0;
  Vector2d shift_deg = Vector2d::Zero();         // step: mean after minus mean before
  double rms_before_deg = 0, rms_after_deg = 0;  // size: residual RMS on either side
};

// The residuals against time: a linear trend of the mean residual, a step
// in the mean (a direction that changes at once), a step in the size (a gap
// that appears or grows at once, whatever its direction per row), and, for
// the final model, whether its parameters differ before and after an epoch
// (a Chow test on the linear model, with a constant tilt among them).
struct TimeAxis {
  bool has_time = false;
  bool iso = false;  // tags were ISO 8601 (values below in seconds since 1970)
  int n = 0;         // rows with a time tag
  double first = 0, last = 0;
  // trend: residual = a + b (t - t_mid); b per time unit (per day for ISO
  // 8601 tags) and its 1 sigma
  Vector2d slope_deg = Vector2d::Zero(), slope_sigma_deg = Vector2d::Zero();
  double trend_chi2 = 0, trend_p = 1;
  ChangePoint step, size, model;
  // the smallest p of the tests above, times their number
  double p_value() const;
};

struct Where {
  double rms_deg = 0, chi2 = 0, dof = 0, chi2_per_dof = 0;
  std::vector<RegimeStat> by_regime;  // most of the gap first
  TimeAxis time;
};

// One effect alone on top of the nominal model.
struct EffectScore {
  std::string name;
  Effect fitted;              // physical parameters
  std::vector<double> sigma;  // 1 sigma per parameter (inf: not constrained by the rows)
  int n_params = 0;
  bool ok = false;     // solvable, physical
  bool refit = false;  // the nonlinear fit (Ceres) was needed beyond the linear step
  double chi2 = 0, delta_bic = 0, p_value = 1;
  double heldout_chi2 = 0, heldout_rms_before_deg = 0, heldout_rms_after_deg = 0, shrink = 0;
  double heldout_gain = 0;  // held-out chi2 of the nominal minus this one's
  bool beats_noise = false;
  int heldout_rank = 0;
  std::vector<std::string> confused_with;
  std::string error;
};

// A member of the final model, in order of importance.
struct Member {
  std::string name;
  Effect fitted;
  std::vector<double> sigma;
  double delta_bic = 0, p_value = 1;  // against the members before it
  double heldout_before_deg = 0, heldout_after_deg = 0;
  std::vector<std::string> confused_with;
};

// One test of the final model's residuals against smooth functions of one
// regime axis (a score test: the chi2 the functions would remove).
struct StructureTest {
  std::string axis;  // "fuel, degree <= 3", "boom 2 cut", "the model x time" ...
  int dof = 0;
  double chi2 = 0, p_value = 1;  // p: this test alone
};

// All structure tests together; p_value is the family-wise p of the
// smallest one, from simulated noise through the same tests.
struct StructureScan {
  std::vector<StructureTest> tests;
  int worst = -1;  // index of the smallest p, -1 when no test ran
  double p_value = 1;
  int simulations = 0;
};

// Are the remaining held-out residuals consistent with noise?
struct Adequacy {
  bool explained = true;
  std::string reason;  // which test failed, in words ("" when explained)
  // held-out residuals weighted by their predictive covariance (noise plus
  // the fold fit's parameter uncertainty); rows a fold cannot predict drop out
  double heldout_chi2 = 0, dof = 0, p_value = 1;
  double insample_chi2 = 0, insample_dof = 0, insample_p = 1;
  std::vector<RegimeStat> remaining_by_regime;  // held-out, most of what is left first
  double regime_p = 1;                          // smallest regime p x number of regimes
  TimeAxis remaining_time;
  // the final model's parameters fitted apart below and above a fuel
  // fraction, and a boom fraction of the cut (a Chow test along each axis)
  ChangePoint fuel_change, cut_change;
  StructureScan structure;    // residuals against smooth functions of the regime axes
  double alpha = 0.05;        // family-wise level of all the tests together (adequacy_alpha)
  double gap_removed = 0;     // fraction of the nominal excess chi2 gone on held-out rows
  double hidden_chi2_95 = 0;  // a gap this large could still hide in the rows (95 %)
  std::vector<std::string> untested_rows;  // ids whose held-out prediction is unconstrained
};

// Which further observations separate the verdict from what it is confused with.
struct PlanStep {
  double fuel = 0;        // centre of the fuel band
  std::string fuel_band;  // "fuel 0.10-0.20"
  std::string state;      // "intact", "boom 2 cut in main wire" ...
  ObsState probe;
  int rows = 0;                 // further rows in this band and state
  bool outside_domain = false;  // the fitted correction was not observed there
};

struct Separation {
  std::string versus;             // the alternative ("a + b" for a model)
  double now_delta_bic = 0;       // |dBIC| between the two on the rows so far
  double expected_delta_bic = 0;  // with the whole plan added
};

struct PairSeparation {
  std::string a, b;               // two alternatives of the group
  double expected_delta_bic = 0;  // with the whole plan added
};

struct NextObservation {
  std::vector<std::string> group;       // verdict and what it is confused with
  std::vector<PlanStep> plan;           // what to observe, in order of need
  std::vector<Separation> against;      // the verdict against each alternative
  std::vector<PairSeparation> between;  // each two alternatives, with the plan added
  int total_rows = 0;
  bool separates_all = false;  // every two of the group reach the target kPlanBic (next_obs.hpp)
  std::string note;
};

// Where the fitted correction rests on data, and how uncertain it is elsewhere.
struct Extrapolation {
  std::string probe;  // "fuel 0.10, intact"
  double fuel = 0;
  bool observed = false;       // inside the data's fuel range and boom states
  double sigma_pred_deg = 0;   // 1 sigma of the corrected model's MPA there (per axis)
  bool unconstrained = false;  // the rows leave the correction free there
  double change_deg = 0;       // corrected minus nominal MPA
};

struct Domain {
  double fuel_lo = 0, fuel_hi = 0;
  std::vector<std::string> states;  // boom states observed
  bool has_time = false;
  std::string time_first, time_last;
  std::vector<Extrapolation> probes;
  std::vector<std::string> warnings;
};

struct RowResult {
  std::string id;
  int line = 0;
  double fuel = 0;
  std::string state, time;
  Vector2d before_deg = Vector2d::Zero();     // nominal model
  Vector2d after_fit_deg = Vector2d::Zero();  // final model, fitted on all rows
  Vector2d after_deg = Vector2d::Zero();      // final model, fitted without the row's fold
  double heldout_chi2 = 0;  // predictive-weighted, the row's part of the adequacy test
  int dof = 2;
};

struct Provenance {
  std::string tool_version;
  std::string spacecraft_name;
  uint64_t spacecraft_hash = 0;
  std::string spacecraft_source;  // file, or "built-in"
  std::vector<std::string> inputs;
  bool obs_declares_hash = false;
  std::vector<std::string> dropped;  // rows dropped by --skip-bad-rows
};

struct Verdict {
  std::string effect =
      "none";  // the first member of the final model (the closest when not explained)
  std::string evidence = "noise";  // decisive, strong, positive, weak, noise, partial, none
  bool explained = true;
  std::vector<std::string> confused_with;
  std::vector<Member> members;  // the final model, most important first
  double delta_bic = 0;         // final model against the nominal
  double heldout_gain = 0;      // held-out chi2 of the nominal minus the final model's
  double heldout_before_deg = 0, heldout_after_deg = 0, shrink = 0;
  double remaining_chi2_per_dof = 0;
  bool time_dependent_gap = false;
  std::string time_note;
  std::string headline;  // one line: "not explained; closest: X, which removes Y %"
};

struct Diagnosis {
  Provenance prov;
  int n_obs = 0;
  double noise_floor_deg = 0;
  int folds = 0;
  Where gap;
  std::vector<EffectScore> effects;  // best BIC first, `none` among them
  Verdict verdict;
  Adequacy adequacy;
  NextObservation next;
  Domain domain;
  std::vector<RowResult> rows;
  double seconds = 0;
  long solves = 0;

  // Plain views for the validation and the plots.
  std::vector<std::string> added() const;
  std::vector<std::vector<std::string>> added_confused_with() const;
  std::vector<Effect> final_effects() const;
  std::vector<std::vector<double>> final_sigma() const;
};

}  // namespace boomtab::diag
