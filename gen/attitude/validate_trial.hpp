// One trial of validate-attitude: what is drawn, what is measured.
#pragma once
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "attitude/simulate.hpp"
#include "attitude/validate.hpp"
#include "boomtab.h"

namespace boomtab::att {

enum class TrialKind { Break, Quiet, Kick };

// Shift z above which a break counts as detectable: the scan for a step
// without a visible nutation asks chi2 > 25 (5 sigma); 8 sigma leaves it
// missed with a probability below 1e-3.
constexpr double kDetectableZ = 8;

struct TrialSpec {
  TrialKind kind = TrialKind::Break;
  int sc = 0;  // 0: default, 1: the second spacecraft
  int boom = 0, part = 0;
  double x = 0;
  BoomMode mode = BoomMode::Severed;
  double fuel_nominal = 0.3, fuel_sigma = 0;
  SimOptions sim;
};

struct SegmentCheck {
  double z_total[2] = {NAN, NAN};    // error / reported sigma, per axis
  double z_random[2] = {NAN, NAN};   // error against the misaligned truth / random sigma
  double crb_ratio[2] = {NAN, NAN};  // random sigma / Cramer-Rao bound at the true noise
};

struct TrialResult {
  bool ok = false;  // ran to the end
  std::string error;
  int events = 0;
  double time_error_s = NAN, spin_period_s = 0;
  // The event nearest the truth: its reported intervals hold the true time.
  bool time_in68 = false, time_in997 = false;
  // Its signed error (reported minus true) in units of the half-width of
  // its 68.27 % interval on the side of the truth (1: on the interval's end).
  double time_z68 = NAN, time_width68_s = NAN;
  std::vector<SegmentCheck> seg;  // one per truth phase
  bool segmented_right = false;   // as many segments as phases
  bool located = false, boom_right = false, covered = false, beyond_tip = false;
  double x_ml = NAN;
  // How visible the break is: the true MPA shift and that shift in units
  // of the random sigma of a difference of two estimates (sqrt 2 times the
  // larger segment sigma); a shift of a few sigma cannot be found by any
  // estimator, one above kDetectableZ should always be.
  double shift_deg = NAN, shift_z = NAN;
  std::string region;
  double seconds = 0;
  long samples = 0;
};

// Tables per spacecraft and fuel node, built on first use (thread-safe).
class TableCache {
 public:
  explicit TableCache(std::vector<Spacecraft> sc) : sc_(std::move(sc)) {}
  // Tables at the grid nodes around `fuel` (at most three); budget sigma (rad).
  std::vector<const bt_table*> around(int sc, double fuel, double* budget_rad);
  const Spacecraft& spacecraft(int k) const { return sc_[k]; }

 private:
  struct Entry {
    std::vector<unsigned char> bytes;
    bt_table t;
  };
  const Entry& get(int sc, int node);
  std::vector<Spacecraft> sc_;
  std::mutex mu_;
  std::vector<std::vector<std::unique_ptr<Entry>>> e_;
};

TrialSpec draw_trial(const ValidateOptions& o, const std::vector<Spacecraft>& sc, TrialKind kind,
                     int index);
TrialResult run_trial(const TrialSpec& t, TableCache& tables);

}  // namespace boomtab::att
