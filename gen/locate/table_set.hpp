// Table sets for `locate`, `validate-locate` and `locate-plots`: loading
// several fuel states of one spacecraft (checked: one spacecraft hash, one
// boom geometry, distinct fuels, and -- when a spacecraft is given -- its
// hash), the tables around a nominal fuel, the model sigma from their
// budgets, the shift a boom's tables predict, and the Cramer-Rao width of a
// break location.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "boomtab.h"
#include "model/spacecraft.hpp"

namespace boomtab {

struct Loaded {  // table bytes and views; views point into the bytes
  std::vector<std::string> files;
  std::vector<std::vector<unsigned char>> bytes;
  std::vector<bt_table> t;
  std::vector<const bt_table*> ptr;
  double fuel_min() const;
  double fuel_max() const;
};

// Loads every file and checks that they make one set: same spacecraft hash
// and boom geometry, distinct fuel fractions.  Throws "<cmd>: ..." naming
// the two files that disagree.
void load(Loaded& L, const std::vector<std::string>& files, const std::string& cmd = "locate");

// Throws unless every table was made of `sc`: "<cmd>: <file> was made for
// spacecraft 'a' (hash 0x...), not for 'b' (hash 0x...) of <source>".
void require_spacecraft(const Loaded& L, const Spacecraft& sc, const std::string& source,
                        const std::string& cmd);

// Throws unless `fuel` lies within the tables' fuel fractions (no
// extrapolation), naming the range and the option.
void require_fuel_inside(const Loaded& L, double fuel, const std::string& option,
                         const std::string& cmd);

// Largest fit budget (tilt) of the tables, rad.
double budget_sigma(const Loaded& L);

// `on`: the table nearest `fuel`; lo/hi: its neighbours below/above (or
// `on` itself at an end).
void fuel_neighbours(const Loaded& L, double fuel, size_t& on, size_t& lo, size_t& hi);

// The OCS tilt shift of boom k (0-based) broken at X in mode m, from one
// table's curves (bt_locate's single-break shift).
void table_shift(const bt_table& t, int k, int m, double x, double d[2]);

// Part boundaries of boom k in a table: 0, each part's end, the boom's
// length (as the model's BoomParts::boundaries()).
std::vector<double> table_boundaries(const bt_table& t, int k);

// A per-table prediction: n shift components from one table.
using TableShift = std::function<void(const bt_table&, double*)>;

// The fuel combination of the library's bt_locate for any per-table
// prediction `shift` of n components: d at the nominal fuel (linear between
// the tables that bracket it) and its slope g = dd/dfuel (between the
// bracketing tables, or on a table between its neighbours; 0 with one
// table).
void fuel_blend(const Loaded& L, double fuel, int n, const TableShift& shift, double* d, double* g);

// The OCS tilt shift d the tables predict for boom k (0-based), mode m, at
// X, at the nominal fuel (linear between the tables that bracket it, as
// bt_locate), and its slope g = dd/dfuel (0 with one table).
void predicted_shift(const Loaded& L, double fuel, int k, int m, double x, double d[2],
                     double g[2]);

// Cramer-Rao 3-sigma full width of X for boom k, mode m at x from the
// tables at the nominal fuel: I = d'^T C^-1 d', C = s2 I + vf g g^T (g from
// the neighbouring tables); with and without the fuel term, capped at L.
void crb(const Loaded& L, size_t on, size_t lo, size_t hi, int k, int m, double x, double s2,
         double vf, double& w_fuel, double& w_nofuel);

}  // namespace boomtab
