// Table sets for the locate subcommands (locate_tables.hpp).
#include "locate/table_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tables/table_file.hpp"

namespace boomtab {

void load(Loaded& L, const std::vector<std::string>& files) {
  L.bytes.resize(files.size());
  L.t.resize(files.size());
  for (size_t i = 0; i < files.size(); i++)
    load_table_file("locate", files[i], L.bytes[i], &L.t[i]);
  for (auto& t : L.t) L.ptr.push_back(&t);
}

double budget_sigma(const Loaded& L) {
  double m = 0;
  for (const auto& t : L.t) m = std::max(m, t.budget.tilt_deg);
  return m * 0.017453292519943295;
}

void fuel_neighbours(const Loaded& L, double fuel, size_t& on, size_t& lo, size_t& hi) {
  on = 0;
  for (size_t i = 0; i < L.t.size(); i++)
    if (std::fabs(L.t[i].fuel_fraction - fuel) < std::fabs(L.t[on].fuel_fraction - fuel)) on = i;
  lo = hi = on;
  for (size_t i = 0; i < L.t.size(); i++) {
    const double f = L.t[i].fuel_fraction;
    if (f < L.t[on].fuel_fraction && (lo == on || f > L.t[lo].fuel_fraction)) lo = i;
    if (f > L.t[on].fuel_fraction && (hi == on || f < L.t[hi].fuel_fraction)) hi = i;
  }
}

void crb(const Loaded& L, size_t on, size_t lo, size_t hi, int k, int m, double x, double s2,
         double vf, double& w_fuel, double& w_nofuel) {
  auto tilt_d = [&](const bt_table& t, double xx, double d[2], double dd[2]) {
    double t1, t2, d1, d2;
    bt_curve_eval(&t, k, m, BT_Q_TAU1, xx, &t1, &d1);
    bt_curve_eval(&t, k, m, BT_Q_TAU2, xx, &t2, &d2);
    const auto& b = t.boom[k];
    d[0] = t1 * b.u[0] + t2 * b.v[0] - t.intact_tilt[0];
    d[1] = t1 * b.u[1] + t2 * b.v[1] - t.intact_tilt[1];
    dd[0] = d1 * b.u[0] + d2 * b.v[0];
    dd[1] = d1 * b.u[1] + d2 * b.v[1];
  };
  double d[2], dd[2], da[2], db[2], tmp[2];
  tilt_d(L.t[on], x, d, dd);
  tilt_d(L.t[lo], x, da, tmp);
  tilt_d(L.t[hi], x, db, tmp);
  const double df = L.t[hi].fuel_fraction - L.t[lo].fuel_fraction;
  const double g0 = df > 0 ? (db[0] - da[0]) / df : 0.0, g1 = df > 0 ? (db[1] - da[1]) / df : 0.0;
  const double i0 = (dd[0] * dd[0] + dd[1] * dd[1]) / s2;
  const double gg = g0 * g0 + g1 * g1, gd = g0 * dd[0] + g1 * dd[1];
  const double i1 = i0 - vf * gd * gd / (s2 * (s2 + vf * gg));
  const double L0 = L.t[on].boom[k].length_m;
  w_nofuel = i0 > 0 ? std::min(6.0 / std::sqrt(i0), L0) : L0;
  w_fuel = i1 > 0 ? std::min(6.0 / std::sqrt(i1), L0) : L0;
}

}  // namespace boomtab
