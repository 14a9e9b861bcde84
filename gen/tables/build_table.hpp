// From the model to a TableImage: sample every boom's break location in both
// modes, fit monotone/free cubic Hermite curves (tables/hermite_fit), check
// the fit against the model densely (tables/budget: >= 10 points per knot
// interval, and 1 um and 1 mm on both sides of every knot and part
// boundary), and where a goal is missed add knots where the error peaks,
// until every goal holds or the size cap is reached.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "model/solver.hpp"
#include "tables/budget.hpp"
#include "tables/pair_compact.hpp"
#include "tables/table_image.hpp"

namespace boomtab {

extern const char* const kGeneratorVersion;

struct GenOptions {
  // Interior knots per part kind (rods: first rod / later rods).
  int knots_main_wire = 6, knots_cylinder = 1, knots_thin_wire = 1, knots_sphere = 3;
  double boundary_gap_m = 1e-5;  // the second knot beside an interior part boundary
  int fit_per_interval = 10;     // fit samples per knot interval
  int check_per_interval = 20;   // check points per interval (between the fit samples), >= 10
  bool pairs = false;            // two-boom interaction grids (severed, severed)
  int pair_nodes = 8;            // grid nodes per boom axis
  bool compact_pairs = false;    // every pair and mode, compact tilt grids (FORMAT.md sec. 4b)
  CompactPairOptions compact;
  BudgetGoals goals;
  bool refine = true;   // add knots where a goal is missed
  int max_knots = 128;  // size cap of the refinement: knots per boom (<= BT_MAX_KNOTS)
  int max_rounds = 24;  // refinement rounds per boom
  int threads = 0;      // booms built at once (0: one per core)
};

// Model quantities of table_image.hpp (TQ_*) for boom k (0-based) broken at
// X in `mode`, all other booms intact.
std::array<double, TQ_COUNT> model_quantities(const Spacecraft& sc, double fuel, int boom, int mode,
                                              double x_m, const Vector3d& intact_mpa);

// Knot vector of a boom: part boundaries, interior knots per part, and a
// second knot 10 um beside each interior boundary, on its steeper side, so
// that the slope can jump there (real hardware boundaries are kinks).
std::vector<double> boom_knots(const BoomParts& bp, const GenOptions& opt,
                               const std::vector<int>& steep_right);

struct GenReport {
  ErrorBudget budget;               // as the C library evaluates the table (float32 data)
  BudgetPeaks peaks;                // where each worst error sits
  std::vector<std::string> misses;  // goals not met (empty: all met), with boom, mode and X
  std::vector<int> knots_added;     // per boom, by the refinement
  std::vector<int> compact_ranks;   // per compact pair grid, in table order
  int solves = 0;
  double seconds = 0;
  bool met() const { return misses.empty(); }
};

// Builds the table; the report says whether every goal is met (the image
// holds the measured budget either way, and the caller decides).
TableImage build_table(const Spacecraft& sc, double fuel, const GenOptions& opt,
                       GenReport* report = nullptr);

// Canonical file stem of a table: "<name>-f0.30".
std::string table_stem(const std::string& name, double fuel);

}  // namespace boomtab
