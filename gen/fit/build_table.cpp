#include "fit/build_table.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "fit/hermite_fit.hpp"

namespace boomtab {

const char* const kGeneratorVersion = "boomtab 0.1.0";

namespace {

constexpr double kRad2Deg = 180.0 / M_PI;

SolveOptions table_solve() {
  SolveOptions o;
  o.tol_rad = 1e-11;  // far below the tilt budget, smooth for the fits
  return o;
}

// Linear mass density at the start (right = true) or end of a part.
double edge_density(const Part& p, bool start) {
  switch (p.kind) {
    case PartKind::Rod: return p.linear_density;
    case PartKind::Cylinder: return p.mass_kg / p.length_m;
    case PartKind::Sphere: return 0.0;  // a cap grows as h^2 at either pole
  }
  (void)start;
  return 0.0;
}

std::array<double, TQ_COUNT> from_massprops(const Spacecraft& sc, int boom, const MassProps& mp,
                                            const Vector3d& intact_mpa) {
  std::array<double, TQ_COUNT> q{};
  const Tilt t = tilt_angles(sc, mp.mpa, boom);
  q[TQ_TAU1] = std::tan(t.phi1_deg / kRad2Deg);
  q[TQ_TAU2] = std::tan(t.phi2_deg / kRad2Deg);
  q[TQ_PHI] = angle_between(mp.mpa, intact_mpa);
  for (int c = 0; c < 3; ++c) q[TQ_CMX + c] = mp.cm[c];
  const Matrix3d& J = mp.inertia;
  q[TQ_JXX] = J(0, 0); q[TQ_JYY] = J(1, 1); q[TQ_JZZ] = J(2, 2);
  q[TQ_JXY] = J(0, 1); q[TQ_JXZ] = J(0, 2); q[TQ_JYZ] = J(1, 2);
  return q;
}

// Residual scale per quantity: what one unit of the budget is.
double quantity_scale(int q) {
  if (q <= TQ_PHI) return 1e-6;   // rad
  if (q <= TQ_CMZ) return 1e-7;   // m
  return 1e-4;                    // kg m^2
}

}  // namespace

std::string table_stem(const std::string& name, double fuel) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "-f%.2f", fuel);
  return name + buf;
}

std::array<double, TQ_COUNT> model_quantities(const Spacecraft& sc, double fuel, int boom, int mode, double x_m,
                                              const Vector3d& intact_mpa) {
  State st = intact_state(sc, fuel);
  const double L = sc.booms[boom].parts.length();
  st.booms[boom].fraction = std::clamp(x_m / L, 0.0, 1.0);
  st.booms[boom].mode = mode == TM_UNDEPLOYED ? BoomMode::Undeployed : BoomMode::Severed;
  return from_massprops(sc, boom, solve(sc, st, table_solve()), intact_mpa);
}

std::vector<double> boom_knots(const BoomParts& bp, const GenOptions& opt, const std::vector<int>& steep_right) {
  std::vector<double> k;
  const std::vector<double> b = bp.boundaries();
  int rods = 0;
  const double eps = 1e-5;
  for (size_t i = 0; i < bp.parts.size(); ++i) {
    const Part& p = bp.parts[i];
    int n = 0;
    switch (p.kind) {
      case PartKind::Rod: n = (rods++ == 0) ? opt.knots_main_wire : opt.knots_thin_wire; break;
      case PartKind::Cylinder: n = opt.knots_cylinder; break;
      case PartKind::Sphere: n = opt.knots_sphere; break;
    }
    double a = b[i], e = b[i + 1];
    if (i > 0 && steep_right[i]) { k.push_back(a); a += eps; }
    k.push_back(a);
    const bool dbl_end = i + 1 < bp.parts.size() && !steep_right[i + 1];
    const double e_in = dbl_end ? e - eps : e;
    for (int j = 1; j <= n; ++j) k.push_back(a + (e_in - a) * j / (n + 1));
    if (dbl_end) k.push_back(e_in);
  }
  k.push_back(b.back());
  std::sort(k.begin(), k.end());
  k.erase(std::unique(k.begin(), k.end()), k.end());
  return k;
}

TableImage build_table(const Spacecraft& sc, double fuel, const GenOptions& opt, GenReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  TableImage img;
  img.spacecraft_name = sc.name;
  img.spacecraft_hash = spacecraft_hash(sc);
  img.fuel_fraction = fuel;
  img.generator_version = kGeneratorVersion;
  int solves = 0;

  const MassProps intact = solve(sc, intact_state(sc, fuel), table_solve());
  ++solves;
  img.total_mass_kg = intact.total_mass;
  for (int c = 0; c < 3; ++c) img.intact_cm_m[c] = intact.cm[c];
  const Matrix3d& J0 = intact.inertia;
  img.intact_inertia = {J0(0, 0), J0(1, 1), J0(2, 2), J0(0, 1), J0(0, 2), J0(1, 2)};
  img.intact_tilt = {intact.mpa.x() / intact.mpa.z(), intact.mpa.y() / intact.mpa.z()};
  const double jscale = J0.cwiseAbs().maxCoeff();

  ErrorBudget& bud = img.budget;
  for (size_t k = 0; k < sc.booms.size(); ++k) {
    const BoomParts& bp = sc.booms[k].parts;
    BoomSection sec;
    sec.length_m = bp.length();
    for (int c = 0; c < 3; ++c) sec.attachment_m[c] = sc.booms[k].attachment_m[c];
    const std::vector<double> bounds = bp.boundaries();
    sec.part_ends_m.assign(bounds.begin() + 1, bounds.end());
    std::vector<int> steep_right(bp.parts.size(), 0);
    for (size_t i = 1; i < bp.parts.size(); ++i)
      steep_right[i] = edge_density(bp.parts[i], true) > edge_density(bp.parts[i - 1], false);
    sec.knots_m = boom_knots(bp, opt, steep_right);
    const std::vector<double>& kn = sec.knots_m;

    for (int m = 0; m < TM_COUNT; ++m) {
      // Fit samples: the knots and evenly spaced points inside each interval.
      std::vector<double> xs;
      for (size_t i = 0; i + 1 < kn.size(); ++i)
        for (int j = 0; j < opt.fit_per_interval; ++j) xs.push_back(kn[i] + (kn[i + 1] - kn[i]) * j / opt.fit_per_interval);
      xs.push_back(kn.back());
      std::vector<std::array<double, TQ_COUNT>> ys;
      for (double x : xs) ys.push_back(model_quantities(sc, fuel, int(k), m, x, intact.mpa));
      solves += int(xs.size());

      for (int q = 0; q < TQ_COUNT; ++q) {
        FitSamples s;
        s.x = xs;
        for (const auto& y : ys) s.y.push_back(y[q]);
        // Monotone where the model is: decide from the samples themselves.
        int mono = 0;
        if (q <= TQ_PHI) {
          bool up = true, down = true;
          for (size_t j = 1; j < s.y.size(); ++j) {
            up = up && s.y[j] >= s.y[j - 1];
            down = down && s.y[j] <= s.y[j - 1];
          }
          mono = down ? -1 : (up ? +1 : 0);
        }
        // Start a monotone fit from the free least-squares fit (linear, so
        // its optimum is found exactly), which is monotone almost everywhere.
        HermiteCurve start = hermite_start(kn, s);
        if (mono != 0) start = fit_hermite(kn, s, 0, quantity_scale(q), start);
        // PHI is exactly 0 at X = L (the intact state) and nowhere negative.
        if (q == TQ_PHI) start.y.back() = 0.0;
        sec.mode[m].q[q] = fit_hermite(kn, s, mono, quantity_scale(q), start, q == TQ_PHI);
      }
      // Budget on samples between the fit samples, ten or more per knot interval.
      for (size_t i = 0; i + 1 < kn.size(); ++i) {
        for (int j = 0; j < opt.check_per_interval; ++j) {
          const double x = kn[i] + (kn[i + 1] - kn[i]) * (j + 0.5) / opt.check_per_interval;
          const auto y = model_quantities(sc, fuel, int(k), m, x, intact.mpa);
          ++solves;
          ++bud.samples;
          auto H = [&](int q) { return hermite_eval(kn, sec.mode[m].q[q], x); };
          for (int q : {TQ_TAU1, TQ_TAU2}) {
            const double e = std::fabs(std::atan(H(q)) - std::atan(y[q])) * kRad2Deg;
            if (std::getenv("BT_FITDEBUG") && e > 3e-4)
              std::fprintf(stderr, "boom %zu mode %d q %d x %.6f err %.2e mono %d\n", k, m, q, x, e, sec.mode[m].q[q].monotone);
            bud.tilt_deg = std::max(bud.tilt_deg, e);
          }
          bud.tilt_deg = std::max(bud.tilt_deg, std::fabs(H(TQ_PHI) - y[TQ_PHI]) * kRad2Deg);
          const double dcm = std::sqrt(std::pow(H(TQ_CMX) - y[TQ_CMX], 2) + std::pow(H(TQ_CMY) - y[TQ_CMY], 2) +
                                       std::pow(H(TQ_CMZ) - y[TQ_CMZ], 2));
          bud.cm_m = std::max(bud.cm_m, dcm);
          for (int q = TQ_JXX; q <= TQ_JYZ; ++q)
            bud.inertia_rel = std::max(bud.inertia_rel, std::fabs(H(q) - y[q]) / jscale);
        }
      }
    }
    img.booms.push_back(std::move(sec));
  }
  if (report) {
    report->budget = bud;
    report->solves = solves;
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return img;
}

}  // namespace boomtab
