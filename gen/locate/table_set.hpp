// Table sets for `locate`, `validate-locate` and `locate-plots`: loading
// several fuel states, the tables around a nominal fuel, the model sigma
// from their budgets, and the Cramer-Rao width of a break location.
#pragma once
#include <string>
#include <vector>

#include "boomtab.h"

namespace boomtab {

struct Loaded {  // table bytes and views; views point into the bytes
  std::vector<std::vector<unsigned char>> bytes;
  std::vector<bt_table> t;
  std::vector<const bt_table*> ptr;
};

void load(Loaded& L, const std::vector<std::string>& files);

// Largest fit budget (tilt) of the tables, rad.
double budget_sigma(const Loaded& L);

// `on`: the table nearest `fuel`; lo/hi: its neighbours below/above (or
// `on` itself at an end).
void fuel_neighbours(const Loaded& L, double fuel, size_t& on, size_t& lo, size_t& hi);

// Cramer-Rao 3-sigma full width of X for boom k, mode m at x from the
// tables at the nominal fuel: I = d'^T C^-1 d', C = s2 I + vf g g^T (g from
// the neighbouring tables); with and without the fuel term, capped at L.
void crb(const Loaded& L, size_t on, size_t lo, size_t hi, int k, int m, double x, double s2,
         double vf, double& w_fuel, double& w_nofuel);

}  // namespace boomtab
