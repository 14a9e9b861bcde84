// Where residuals lie: rows grouped by fuel band, intact or broken, which
// boom is broken and where it is cut (the region names come from each
// boom's own parts), the cell (state x fuel band) and, when the rows carry
// time tags, the quarter of the time span. Also the time axis: a linear
// trend of the residuals and the most likely single change point.
#pragma once
#include <Eigen/Dense>
#include <functional>
#include <string>
#include <vector>

#include "diagnose/diagnosis.hpp"

namespace boomtab::diag {

// "fuel 0.2-0.4" (width 0.2, the regime bands) or another width.
std::string fuel_band(double f, double width = 0.2);
// "intact" or "boom 1 cut in main wire" (& further booms, "(undeployed)").
std::string state_class(const Spacecraft& sc, const ObsState& s);
// A time as written back to a user: ISO 8601 (UTC, to the second) or a number.
std::string format_time(double t, bool iso);

// Per-row inputs of a regime table: chi2 and dof of each row's residual and
// its squared size (rad^2); optional time tags (has_time[i]).
struct RowTerms {
  std::vector<double> chi2, dof, sq;
  std::vector<double> t;
  std::vector<bool> has_time;
  bool iso = false;
};

// Groups sorted by excess chi2 (chi2 - dof), so most of the gap comes first.
std::vector<RegimeStat> by_regime(const Spacecraft& sc, const std::vector<ObsState>& states,
                                  const RowTerms& terms);

// Residuals r (rad, 2-D) with weights W_i (rad^-2, 2x2) of the rows that
// carry a time tag: trend and change point (TimeAxis). Fewer than 6 timed
// rows give has_time false.
TimeAxis time_axis(const std::vector<double>& t, const std::vector<bool>& has_time, bool iso,
                   const std::vector<Vector2d>& r, const std::vector<Eigen::Matrix2d>& W);

// The best split of rows sorted by time `t`: gain(k) is the chi2 gained by
// splitting before row k, `dof` its degrees of freedom. At least 3 rows on
// each side; epochs only between distinct times.
ChangePoint scan_change(const std::vector<double>& t, const std::function<double(int)>& gain,
                        int dof);

}  // namespace boomtab::diag
