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
  double crb_ratio[2] = {NAN, NAN};  // random sigma / (true noise / sqrt(samples used))
};

struct TrialResult {
  bool ok = false;  // ran to the end
  std::string error;
  int events = 0;
  double time_error_s = NAN, spin_period_s = 0;
  std::vector<SegmentCheck> seg;  // one per truth phase
  bool segmented_right = false;   // as many segments as phases
  bool located = false, boom_right = false, covered = false, beyond_tip = false;
  double x_ml = NAN;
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
