#include "tables/build_table.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

#include "tables/hermite_fit.hpp"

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
    case PartKind::Rod:
      return p.linear_density;
    case PartKind::Cylinder:
      return p.mass_kg / p.length_m;
    case PartKind::Sphere:
      return 0.0;  // a cap grows as h^2 at either pole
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
  q[TQ_JXX] = J(0, 0);
  q[TQ_JYY] = J(1, 1);
  q[TQ_JZZ] = J(2, 2);
  q[TQ_JXY] = J(0, 1);
  q[TQ_JXZ] = J(0, 2);
  q[TQ_JYZ] = J(1, 2);
  return q;
}

// Residual scale per quantity: what one unit of the budget is.
double quantity_scale(int q) {
  if (q <= TQ_PHI) return 1e-6;  // rad
  if (q <= TQ_CMZ) return 1e-7;  // m
  return 1e-4;                   // kg m^2
}

}  // namespace

std::string table_stem(const std::string& name, double fuel) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "-f%.2f", fuel);
  return name + buf;
}

std::array<double, TQ_COUNT> model_quantities(const Spacecraft& sc, double fuel, int boom, int mode,
                                              double x_m, const Vector3d& intact_mpa) {
  State st = intact_state(sc, fuel);
  const double L = sc.booms[boom].parts.length();
  st.booms[boom].fraction = std::clamp(x_m / L, 0.0, 1.0);
  st.booms[boom].mode = mode == TM_UNDEPLOYED ? BoomMode::Undeployed : BoomMode::Severed;
  return from_massprops(sc, boom, solve(sc, st, table_solve()), intact_mpa);
}

std::vector<double> boom_knots(const BoomParts& bp, const GenOptions& opt,
                               const std::vector<int>& steep_right) {
  std::vector<double> k;
  const std::vector<double> b = bp.boundaries();
  int rods = 0;
  const double eps = 1e-5;
  for (size_t i = 0; i < bp.parts.size(); ++i) {
    const Part& p = bp.parts[i];
    int n = 0;
    switch (p.kind) {
      case PartKind::Rod:
        n = (rods++ == 0) ? opt.knots_main_wire : opt.knots_thin_wire;
        break;
      case PartKind::Cylinder:
        n = opt.knots_cylinder;
        break;
      case PartKind::Sphere:
        n = opt.knots_sphere;
        break;
    }
    double a = b[i], e = b[i + 1];
    if (i > 0 && steep_right[i]) {
      k.push_back(a);
      a += eps;
    }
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

namespace {

using PairVec = std::array<double, PQ_COUNT>;

PairVec pair_vec(const MassProps& mp) {
  PairVec v{};
  v[PQ_TX] = mp.mpa.x() / mp.mpa.z();
  v[PQ_TY] = mp.mpa.y() / mp.mpa.z();
  for (int c = 0; c < 3; ++c) v[PQ_CMX + c] = mp.cm[c];
  const Matrix3d& J = mp.inertia;
  v[PQ_JXX] = J(0, 0);
  v[PQ_JYY] = J(1, 1);
  v[PQ_JZZ] = J(2, 2);
  v[PQ_JXY] = J(0, 1);
  v[PQ_JXZ] = J(0, 2);
  v[PQ_JYZ] = J(1, 2);
  return v;
}

// Model pair quantities with booms i and j (severed) cut at xi, xj.
PairVec pair_model(const Spacecraft& sc, double fuel, int i, int j, double xi, double xj) {
  State st = intact_state(sc, fuel);
  st.booms[i].fraction = std::clamp(xi / sc.booms[i].parts.length(), 0.0, 1.0);
  st.booms[j].fraction = std::clamp(xj / sc.booms[j].parts.length(), 0.0, 1.0);
  return pair_vec(solve(sc, st, table_solve()));
}

// One-sided difference direction and step at node a: into the larger
// neighbouring interval (nodes doubled at hardware boundaries have a tiny
// interval on one side, across which the slope jumps).
void fd_side(const std::vector<double>& x, size_t a, double& dir, double& h) {
  const double left = a > 0 ? x[a] - x[a - 1] : 0, right = a + 1 < x.size() ? x[a + 1] - x[a] : 0;
  dir = right >= left ? 1.0 : -1.0;
  h = std::min(1e-3, 0.05 * std::max(left, right));
}

double bicubic(const PairGrid& g, int q, double xi, double xj) {
  auto seg = [](const std::vector<double>& x, double v, size_t& k, double& t, double& h) {
    v = std::clamp(v, x.front(), x.back());
    k = std::min(size_t(std::upper_bound(x.begin(), x.end(), v) - x.begin()), x.size() - 1) - 1;
    h = x[k + 1] - x[k];
    t = (v - x[k]) / h;
  };
  size_t ki, kj;
  double ti, hi, tj, hj;
  seg(g.xi_m, xi, ki, ti, hi);
  seg(g.xj_m, xj, kj, tj, hj);
  auto basis = [](double t, double h, double v[2], double d[2]) {
    const double t2 = t * t, t3 = t2 * t;
    v[0] = 2 * t3 - 3 * t2 + 1;
    v[1] = -2 * t3 + 3 * t2;
    d[0] = (t3 - 2 * t2 + t) * h;
    d[1] = (t3 - t2) * h;
  };
  double vi[2], di[2], vj[2], dj[2], sum = 0;
  basis(ti, hi, vi, di);
  basis(tj, hj, vj, dj);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const double* c = &g.d[q][4 * ((ki + a) * g.xj_m.size() + kj + b)];
      sum +=
          vi[a] * vj[b] * c[0] + di[a] * vj[b] * c[1] + vi[a] * dj[b] * c[2] + di[a] * dj[b] * c[3];
    }
  return sum;
}

// Single-boom curves of the table in pair-quantity order (OCS tilt).
PairVec single_from_table(const BoomSection& b, double x) {
  PairVec v{};
  auto H = [&](int q) { return hermite_eval(b.knots_m, b.mode[TM_SEVERED].q[q], x); };
  const Vector3d A(b.attachment_m[0], b.attachment_m[1], 0);
  const Vector3d u = A.normalized(), w = Vector3d::UnitZ().cross(u);
  const double t1 = H(TQ_TAU1), t2 = H(TQ_TAU2);
  v[PQ_TX] = t1 * u.x() + t2 * w.x();
  v[PQ_TY] = t1 * u.y() + t2 * w.y();
  for (int c = 0; c < 9; ++c) v[PQ_CMX + c] = H(TQ_CMX + c);
  return v;
}

PairGrid build_pair(const Spacecraft& sc, double fuel, int i, int j, const GenOptions& opt,
                    const PairVec& v0, const std::vector<int>& steep_i,
                    const std::vector<int>& steep_j, int& solves) {
  GenOptions g = opt;
  g.knots_main_wire = opt.pair_nodes;
  g.knots_sphere = 2;
  PairGrid pg;
  pg.boom_i = i;
  pg.boom_j = j;
  pg.xi_m = boom_knots(sc.booms[i].parts, g, steep_i);
  pg.xj_m = boom_knots(sc.booms[j].parts, g, steep_j);
  const size_t ni = pg.xi_m.size(), nj = pg.xj_m.size();
  const double Li = sc.booms[i].parts.length(), Lj = sc.booms[j].parts.length();
  // The interaction term D = v(xi, xj) - v(xi, L) - v(L, xj) + v(L, L) at
  // each node and its finite-difference neighbours.  The one-boom terms
  // depend on one coordinate only, so they are solved once per row/column
  // (index 0: the node, 1: its difference neighbour).
  std::vector<double> di(ni), hi_(ni), dj(nj), hj_(nj);
  std::vector<std::array<PairVec, 2>> row(ni), col(nj);
  for (size_t a = 0; a < ni; ++a) {
    fd_side(pg.xi_m, a, di[a], hi_[a]);
    row[a] = {pair_model(sc, fuel, i, j, pg.xi_m[a], Lj),
              pair_model(sc, fuel, i, j, pg.xi_m[a] + di[a] * hi_[a], Lj)};
  }
  for (size_t b = 0; b < nj; ++b) {
    fd_side(pg.xj_m, b, dj[b], hj_[b]);
    col[b] = {pair_model(sc, fuel, i, j, Li, pg.xj_m[b]),
              pair_model(sc, fuel, i, j, Li, pg.xj_m[b] + dj[b] * hj_[b])};
  }
  solves += 2 * static_cast<int>(ni + nj);
  auto interaction = [&](size_t a, int ea, size_t b, int eb) {
    const PairVec v = pair_model(sc, fuel, i, j, pg.xi_m[a] + ea * di[a] * hi_[a],
                                 pg.xj_m[b] + eb * dj[b] * hj_[b]);
    PairVec d{};
    for (int q = 0; q < PQ_COUNT; ++q) d[q] = v[q] - row[a][ea][q] - col[b][eb][q] + v0[q];
    return d;
  };
  for (auto& d : pg.d) d.assign(4 * ni * nj, 0.0);
  for (size_t a = 0; a < ni; ++a) {
    const double si = di[a], hi = hi_[a];
    for (size_t b = 0; b < nj; ++b) {
      const double sj = dj[b], hj = hj_[b];
      const PairVec d00 = interaction(a, 0, b, 0), d10 = interaction(a, 1, b, 0),
                    d01 = interaction(a, 0, b, 1), d11 = interaction(a, 1, b, 1);
      solves += 4;
      for (int q = 0; q < PQ_COUNT; ++q) {
        double* c = &pg.d[q][4 * (a * nj + b)];
        c[0] = d00[q];
        c[1] = (d10[q] - d00[q]) / (si * hi);
        c[2] = (d01[q] - d00[q]) / (sj * hj);
        c[3] = (d11[q] - d10[q] - d01[q] + d00[q]) / (si * hi * sj * hj);
      }
    }
  }
  return pg;
}

}  // namespace

TableImage build_table(const Spacecraft& sc, double fuel, const GenOptions& opt,
                       GenReport* report) {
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
  std::vector<std::vector<int>> steep_all;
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
    steep_all.push_back(steep_right);
    const std::vector<double>& kn = sec.knots_m;

    for (int m = 0; m < TM_COUNT; ++m) {
      // Fit samples: the knots and evenly spaced points inside each interval.
      std::vector<double> xs;
      for (size_t i = 0; i + 1 < kn.size(); ++i)
        for (int j = 0; j < opt.fit_per_interval; ++j)
          xs.push_back(kn[i] + (kn[i + 1] - kn[i]) * j / opt.fit_per_interval);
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
              std::fprintf(stderr, "boom %zu mode %d q %d x %.6f err %.2e mono %d\n", k, m, q, x, e,
                           sec.mode[m].q[q].monotone);
            bud.tilt_deg = std::max(bud.tilt_deg, e);
          }
          bud.tilt_deg = std::max(bud.tilt_deg, std::fabs(H(TQ_PHI) - y[TQ_PHI]) * kRad2Deg);
          const double dcm =
              std::sqrt(std::pow(H(TQ_CMX) - y[TQ_CMX], 2) + std::pow(H(TQ_CMY) - y[TQ_CMY], 2) +
                        std::pow(H(TQ_CMZ) - y[TQ_CMZ], 2));
          bud.cm_m = std::max(bud.cm_m, dcm);
          for (int q = TQ_JXX; q <= TQ_JYZ; ++q)
            bud.inertia_rel = std::max(bud.inertia_rel, std::fabs(H(q) - y[q]) / jscale);
        }
      }
    }
    img.booms.push_back(std::move(sec));
  }
  if (opt.pairs) {
    // Two booms shortened at once (severed, severed): interaction grids,
    // checked at random points inside the grid cells.
    const PairVec v0 = pair_vec(intact);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    for (int i = 0; i < (int)sc.booms.size(); ++i)
      for (int j = i + 1; j < (int)sc.booms.size(); ++j) {
        PairGrid pg = build_pair(sc, fuel, i, j, opt, v0, steep_all[i], steep_all[j], solves);
        for (size_t a = 0; a + 1 < pg.xi_m.size(); ++a)
          for (size_t b = 0; b + 1 < pg.xj_m.size(); ++b) {
            const double xi = pg.xi_m[a] + (pg.xi_m[a + 1] - pg.xi_m[a]) * u(rng);
            const double xj = pg.xj_m[b] + (pg.xj_m[b + 1] - pg.xj_m[b]) * u(rng);
            const PairVec m = pair_model(sc, fuel, i, j, xi, xj);
            const PairVec vi = single_from_table(img.booms[i], xi),
                          vj = single_from_table(img.booms[j], xj);
            const double tx = vi[PQ_TX] + vj[PQ_TX] - v0[PQ_TX] + bicubic(pg, PQ_TX, xi, xj);
            const double ty = vi[PQ_TY] + vj[PQ_TY] - v0[PQ_TY] + bicubic(pg, PQ_TY, xi, xj);
            const double err =
                angle_between(Vector3d(tx, ty, 1), Vector3d(m[PQ_TX], m[PQ_TY], 1)) * kRad2Deg;
            bud.pair_tilt_deg = std::max(bud.pair_tilt_deg, err);
            ++solves;
          }
        img.pairs.push_back(std::move(pg));
      }
  }
  if (report) {
    report->budget = bud;
    report->solves = solves;
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return img;
}

}  // namespace boomtab
