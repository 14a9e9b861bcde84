// From the model to a TableImage: sample every boom's break location in both
// modes, fit monotone/free cubic Hermite curves (tables/hermite_fit), measure
// the achieved error budget on samples ten times denser than the knots.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "tables/table_image.hpp"
#include "model/solver.hpp"

namespace boomtab {

extern const char* const kGeneratorVersion;

struct GenOptions {
  // Interior knots per part kind (rods: first rod / later rods).
  int knots_main_wire = 6, knots_cylinder = 1, knots_thin_wire = 1, knots_sphere = 3;
  int fit_per_interval = 10;    // fit samples per knot interval
  int check_per_interval = 20;  // validation samples per interval (between fit samples)
  bool pairs = false;           // two-boom interaction grids (severed, severed)
  int pair_nodes = 8;           // grid nodes per boom axis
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
  ErrorBudget budget;
  int solves = 0;
  double seconds = 0;
};

TableImage build_table(const Spacecraft& sc, double fuel, const GenOptions& opt,
                       GenReport* report = nullptr);

// Canonical file stem of a table: "<name>-f0.30".
std::string table_stem(const std::string& name, double fuel);

}  // namespace boomtab
