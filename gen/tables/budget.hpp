// The error budget of a table: its goals, where the fit is checked against
// the model, and the worst error of each quantity with where it sits (boom,
// mode, X), so that `gen` can refine where the error peaks and name the
// place when a goal cannot be met.
#pragma once
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "tables/table_image.hpp"

namespace boomtab {

// Goals of the project brief, for any reasonable spacecraft.
struct BudgetGoals {
  double tilt_deg = 3e-4;       // phi1, phi2, PHI
  double cm_m = 1e-6;           // |CM error|
  double inertia_rel = 1e-6;    // max |dJ| / max |J_intact|
  double pair_tilt_deg = 1e-3;  // pair section (two booms at once)
};

// Quantity classes of the budget, in report order.
enum BudgetClass : int { BC_TILT = 0, BC_CM, BC_INERTIA, BC_PAIR_TILT, BC_COUNT };
const char* budget_class_name(int c);  // "tilt", "cm", "inertia", "pair tilt"
const char* budget_class_unit(int c);  // "deg", "m", "rel", "deg"
double budget_goal(const BudgetGoals& g, int c);

// The worst error of one class and where it sits (boom, mode 0-based; the
// pair class gives boom i and j, mode -1).
struct BudgetPeak {
  double error = 0;
  int boom = -1, boom_j = -1, mode = -1;
  double x_m = 0, xj_m = 0;
  void take(double e, int b, int m, double x);  // keeps the larger
  std::string where() const;                    // "boom 2, severed, X = 19.900001 m"
};

struct BudgetPeaks {
  std::array<BudgetPeak, BC_COUNT> peak;
  // The classes over their goals, each "inertia 1.7e-06 rel > goal 1e-06 at
  // boom 2, severed, X = 19.900001 m"; empty when every goal is met.
  std::vector<std::string> misses(const BudgetGoals& g) const;
  ErrorBudget budget(uint32_t samples) const;
};

// Check points of one knot interval [a, b]: `per_interval` evenly spaced
// inside, and 1 um and 1 mm inside each end (when inside the interval), so
// that together with the neighbouring intervals every knot -- and with it
// every part boundary -- is checked on both sides.  The ends themselves are
// the first interval's `a` and every interval's `b`.
std::vector<double> interval_check_points(double a, double b, int per_interval);
// Every check point of a knot vector, ascending, the knots included.
std::vector<double> check_points(const std::vector<double>& knots, int per_interval);

// Model values of one boom and mode at the check points.
struct CheckSet {
  int boom = 0, mode = 0;
  std::vector<double> x;
  std::vector<std::array<double, TQ_COUNT>> y;
};

// Errors of the table at one point against the model, per class (tilt in
// deg, CM in m, inertia relative to `jscale`).  `table(q)` is the tabulated
// value of quantity q there.
std::array<double, BC_COUNT> point_errors(const std::function<double(int)>& table,
                                          const std::array<double, TQ_COUNT>& model, double jscale);

// One line per class: "  tilt      1.20e-04 deg  goal 3e-04  ok    at boom 3, ...";
// the pair class only if `pairs`.
std::string budget_text(const BudgetPeaks& p, const BudgetGoals& g, bool pairs);

// Each check point's error as a fraction of its goal (the largest class).
double goal_fraction(const std::array<double, BC_COUNT>& e, const BudgetGoals& g);

}  // namespace boomtab
