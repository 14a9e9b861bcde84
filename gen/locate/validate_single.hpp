// Monte-Carlo check of the single-boom break location (bt_locate) with the
// full model (solve()) as truth and the tables as the estimator's model, for
// any spacecraft: breaks stratified over the regions of locate/regions.hpp
// (every boom that has the region, both modes), the true fuel drawn around
// the nominal one, noisy MPAs before and after; and pure-noise trials (no
// break) for false break calls.  A trial that throws or that the library
// refuses is a failure: it counts against every rate and is reported.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/progress.hpp"
#include "locate/table_set.hpp"
#include "model/solver.hpp"

namespace boomtab {

struct SingleValidationOptions {
  int trials = 15000, noise_trials = 2000, threads = 2;
  double fuel = 0.3, fuel_sigma = 0.01;
  double sigma_rad = 1.7453292519943295e-5;  // MPA 1-sigma per transverse axis (0.001 deg)
  unsigned seed = 20240611;
  int width_bins = 7;  // bins over boom 1's first part for the width-vs-X medians
};

struct RegionStats {
  std::string name;
  double lo_m = 0, hi_m = 0;  // on the first boom that has the region
  bool tip = false;           // the tip hardware (excluded from the boom goal)
  int n = 0, failed = 0, boom_right = 0, covered = 0, mode_sure = 0, mode_right = 0;
  double median_width_m = 0, median_crb_fuel_m = 0, median_crb_m = 0;
};

struct WidthBin {  // boom 1, first part
  double x_m = 0;
  int n = 0;
  double median_width_m = 0, median_crb_fuel_m = 0, median_crb_m = 0;
};

struct ValidationGoal {
  std::string name;
  double measured = 0, lo = 0, hi = 0;  // met iff lo <= measured <= hi
  int n = 0;                            // trials behind the figure
  std::string unit;                     // "%" or "x" (a ratio)
  bool met() const { return measured >= lo && measured <= hi; }
};

struct SingleValidation {
  SingleValidationOptions opt;
  std::string spacecraft;
  uint64_t hash = 0;
  size_t n_tables = 0;
  double model_sigma_rad = 0;
  std::vector<RegionStats> regions;
  RegionStats all;
  int beyond_tip_n = 0, beyond_tip_right = 0;  // breaks that remove more than the tip hardware
  int noise_n = 0, noise_false = 0, noise_failed = 0;
  std::vector<WidthBin> bins;
  // Boom identified, coverage per region, width per region, false breaks.
  std::vector<ValidationGoal> goals() const;
  bool met() const;
};

// The tables must be of `sc` (checked) and bracket opt.fuel.
SingleValidation validate_single(const Spacecraft& sc, const Loaded& L,
                                 const SingleValidationOptions& opt,
                                 io::Progress* progress = nullptr);

// The report validate-locate prints: the region table, the goals with
// met/missed, the width-vs-X medians.
std::string single_validation_text(const SingleValidation& v);

// The same as JSON: options, regions, goals (with "met"), bins.
nlohmann::json single_validation_json(const SingleValidation& v);

// The width-vs-X medians for locate-plots: "x_m median_width_m
// median_crb3s_fuel_m median_crb3s_m" per bin.
std::string width_csv_text(const SingleValidation& v);

}  // namespace boomtab
