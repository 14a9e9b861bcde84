// Table sets for the locate subcommands (table_set.hpp).
#include "locate/table_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "tables/table_file.hpp"

namespace boomtab {
namespace {

[[noreturn]] void fail(const std::string& cmd, const std::string& what) {
  throw InputError(cmd + ": " + what);
}

std::string fuel_text(double f) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", f);
  return b;
}

}  // namespace

void table_shift(const bt_table& t, int k, int m, double x, double d[2]) {
  double t1, t2, dy;
  bt_curve_eval(&t, static_cast<unsigned>(k), m, BT_Q_TAU1, x, &t1, &dy);
  bt_curve_eval(&t, static_cast<unsigned>(k), m, BT_Q_TAU2, x, &t2, &dy);
  const auto& b = t.boom[k];
  d[0] = t1 * b.u[0] + t2 * b.v[0] - t.intact_tilt[0];
  d[1] = t1 * b.u[1] + t2 * b.v[1] - t.intact_tilt[1];
}

std::vector<double> table_boundaries(const bt_table& t, int k) {
  const bt_boom_view& v = t.boom[k];
  std::vector<double> b{0.0};
  for (uint32_t p = 0; p + 1 < v.n_parts; p++) {  // the last part ends at the tip
    uint64_t u = 0;
    for (int i = 7; i >= 0; i--) u = (u << 8) | t.bytes[v.parts_offset + 8u * p + i];
    double e;
    std::memcpy(&e, &u, sizeof e);
    b.push_back(e);
  }
  b.push_back(v.length_m);
  return b;
}

double Loaded::fuel_min() const {
  double f = INFINITY;
  for (const auto& x : t) f = std::min(f, x.fuel_fraction);
  return f;
}

double Loaded::fuel_max() const {
  double f = -INFINITY;
  for (const auto& x : t) f = std::max(f, x.fuel_fraction);
  return f;
}

void load(Loaded& L, const std::vector<std::string>& files, const std::string& cmd) {
  if (files.empty()) fail(cmd, "--table: no table given");
  L.files = files;
  L.bytes.resize(files.size());
  L.t.resize(files.size());
  for (size_t i = 0; i < files.size(); i++) load_table_file(cmd, files[i], L.bytes[i], &L.t[i]);
  L.ptr.clear();
  for (auto& t : L.t) L.ptr.push_back(&t);
  const bt_table& a = L.t[0];
  for (size_t i = 1; i < L.t.size(); i++) {
    const bt_table& b = L.t[i];
    const std::string pair = files[i] + " and " + files[0];
    if (b.spacecraft_hash != a.spacecraft_hash)
      fail(cmd, pair + " are tables of different spacecraft ('" + b.spacecraft_name + "' " +
                    hash_text(b.spacecraft_hash) + ", '" + a.spacecraft_name + "' " +
                    hash_text(a.spacecraft_hash) + ")");
    bool same = b.boom_count == a.boom_count;
    for (uint32_t k = 0; same && k < a.boom_count; k++)
      for (int c = 0; c < 3; c++)
        same = same && b.boom[k].length_m == a.boom[k].length_m &&
               b.boom[k].attachment_m[c] == a.boom[k].attachment_m[c];
    if (!same) fail(cmd, pair + " have different boom geometry");
    for (size_t j = 0; j < i; j++)
      if (L.t[j].fuel_fraction == b.fuel_fraction)
        fail(cmd, files[i] + " and " + files[j] + " are both at fuel " +
                      fuel_text(b.fuel_fraction) + " (each fuel state once)");
  }
}

void require_spacecraft(const Loaded& L, const Spacecraft& sc, const std::string& source,
                        const std::string& cmd) {
  const uint64_t h = spacecraft_hash(sc);
  for (size_t i = 0; i < L.t.size(); i++)
    if (L.t[i].spacecraft_hash != h)
      fail(cmd, L.files[i] + " was made for spacecraft '" + L.t[i].spacecraft_name + "' (hash " +
                    hash_text(L.t[i].spacecraft_hash) + "), not for '" + sc.name + "' (hash " +
                    hash_text(h) + ") of " + source +
                    " (hash differs: pass --spacecraft with the file the tables were made from)");
}

void require_fuel_inside(const Loaded& L, double fuel, const std::string& option,
                         const std::string& cmd) {
  if (!(fuel >= L.fuel_min() && fuel <= L.fuel_max()))
    fail(cmd, option + " " + fuel_text(fuel) + " is outside the tables' fuel fractions " +
                  fuel_text(L.fuel_min()) + " .. " + fuel_text(L.fuel_max()) +
                  " (no extrapolation: give tables that bracket it)");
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

void fuel_blend(const Loaded& L, double fuel, int n, const TableShift& shift, double* d,
                double* g) {
  // The tables just below and just above the fuel (on a table: that one,
  // its neighbours for the slope only).
  size_t on, lo, hi;
  fuel_neighbours(L, fuel, on, lo, hi);
  size_t a = on, b = on;
  if (L.t[on].fuel_fraction != fuel) {
    if (L.t[on].fuel_fraction < fuel)
      b = hi;
    else
      a = lo;
  }
  std::vector<double> da(n), db(n), ga(n), gb(n);
  shift(L.t[a], da.data());
  shift(L.t[b], db.data());
  const double fa = L.t[a].fuel_fraction, fb = L.t[b].fuel_fraction;
  const double w = b != a ? (fuel - fa) / (fb - fa) : 0.0;
  for (int c = 0; c < n; c++) d[c] = (1 - w) * da[c] + w * db[c];
  const size_t sa = a == b ? lo : a, sb = a == b ? hi : b;
  shift(L.t[sa], ga.data());
  shift(L.t[sb], gb.data());
  const double df = L.t[sb].fuel_fraction - L.t[sa].fuel_fraction;
  for (int c = 0; c < n; c++) g[c] = df > 0 ? (gb[c] - ga[c]) / df : 0.0;
}

void predicted_shift(const Loaded& L, double fuel, int k, int m, double x, double d[2],
                     double g[2]) {
  fuel_blend(
      L, fuel, 2, [&](const bt_table& t, double* s) { table_shift(t, k, m, x, s); }, d, g);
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
