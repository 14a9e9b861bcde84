#include "tables/build_table.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <stdexcept>
#include <thread>

#include "boomtab.h"
#include "tables/hermite_fit.hpp"
#include "tables/table_write.hpp"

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
  put_cm_inertia(mp, &q[TQ_CMX]);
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
  double rod_spacing = 0;  // the first rod's knot spacing
  for (size_t i = 0; i < bp.parts.size(); ++i) {
    const Part& p = bp.parts[i];
    const double len = b[i + 1] - b[i];
    int n = 0;
    switch (p.kind) {
      case PartKind::Rod:
        if (rods++ == 0) {
          n = opt.knots_main_wire;
          rod_spacing = len / (n + 1);
        } else {  // later rods: at least the first rod's density (a long second wire)
          n = std::max(opt.knots_thin_wire, static_cast<int>(std::ceil(len / rod_spacing)) - 1);
        }
        break;
      case PartKind::Cylinder:
        n = opt.knots_cylinder;
        break;
      case PartKind::Sphere:
        n = opt.knots_sphere;
        break;
    }
    // The second knot at a boundary, inside a part at most a quarter of it.
    auto gap = [&](size_t part) {
      return std::min(opt.boundary_gap_m, 0.25 * (b[part + 1] - b[part]));
    };
    double a = b[i], e = b[i + 1];
    if (i > 0 && steep_right[i]) {
      k.push_back(a);
      a += gap(i);
    }
    k.push_back(a);
    const bool dbl_end = i + 1 < bp.parts.size() && !steep_right[i + 1];
    const double e_in = dbl_end ? e - gap(i) : e;
    for (int j = 1; j <= n; ++j) k.push_back(a + (e_in - a) * j / (n + 1));
    if (dbl_end) k.push_back(e_in);
  }
  k.push_back(b.back());
  std::sort(k.begin(), k.end());
  k.erase(std::unique(k.begin(), k.end()), k.end());
  return k;
}

namespace {

// Model pair quantities with booms i and j (severed) cut at xi, xj.
PairVec pair_model(const Spacecraft& sc, double fuel, int i, int j, double xi, double xj) {
  return pair_model(sc, fuel, i, TM_SEVERED, xi, j, TM_SEVERED, xj);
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

namespace {

using Quantities = std::array<double, TQ_COUNT>;

// Model values of one boom, both modes, cached by X, so that every
// refinement round solves only its new fit and check points.
class BoomSampler {
 public:
  BoomSampler(const Spacecraft& sc, double fuel, int boom, const Vector3d& intact_mpa)
      : sc_(&sc), fuel_(fuel), boom_(boom), mpa_(intact_mpa) {}
  const Quantities& at(int mode, double x) {
    const auto it = cache_[mode].find(x);
    if (it != cache_[mode].end()) return it->second;
    ++solves_;
    return cache_[mode]
        .emplace(x, model_quantities(*sc_, fuel_, boom_, mode, x, mpa_))
        .first->second;
  }
  int solves() const { return solves_; }

 private:
  const Spacecraft* sc_;
  double fuel_;
  int boom_;
  Vector3d mpa_;
  std::map<double, Quantities> cache_[TM_COUNT];
  int solves_ = 0;
};

// The twelve curves of one mode, fitted on the knots to the model at the
// knots and `per_interval` evenly spaced points inside each interval.
ModeCurves fit_mode(const std::vector<double>& kn, BoomSampler& model, int m, int per_interval) {
  std::vector<double> xs;
  for (size_t i = 0; i + 1 < kn.size(); ++i)
    for (int j = 0; j < per_interval; ++j)
      xs.push_back(kn[i] + (kn[i + 1] - kn[i]) * j / per_interval);
  xs.push_back(kn.back());
  std::vector<Quantities> ys;
  for (double x : xs) ys.push_back(model.at(m, x));
  ModeCurves mc;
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
    mc.q[q] = fit_hermite(kn, s, mono, quantity_scale(q), start, q == TQ_PHI);
  }
  return mc;
}

// A table as the C library sees it (float32 data, monotone rounding, the
// library's own Hermite code): the image serialised and loaded.
class LibraryView {
 public:
  explicit LibraryView(const TableImage& img) : bytes_(table_bytes(img)) {
    if (bt_table_load(&t_, bytes_.data(), bytes_.size()) != BT_OK)
      throw std::logic_error("build_table: the library refuses the table just written");
  }
  LibraryView(const LibraryView&) = delete;
  LibraryView& operator=(const LibraryView&) = delete;
  int pair_tilt(int bi, int mi, double xi, int bj, int mj, double xj, double t[2]) const {
    return bt_pair_tilt(&t_, unsigned(bi), unsigned(mi), xi, unsigned(bj), unsigned(mj), xj, t);
  }
  double at(int boom, int mode, int q, double x) const {
    double y = 0, dy = 0;
    bt_curve_eval(&t_, static_cast<unsigned>(boom), mode, q, x, &y, &dy);
    return y;
  }

 private:
  std::vector<uint8_t> bytes_;
  bt_table t_;
};

// The worst check point of each knot interval, as a fraction of its goal.
struct IntervalWorst {
  double fraction = 0, x = 0;
};

// Checks both modes of a boom section at every check point; updates the
// peaks and returns the worst point of each interval.
// `head`: the table's header fields (no booms); the section is checked as
// a one-boom table through the library.
std::vector<IntervalWorst> check_boom(const TableImage& head, const BoomSection& sec, int k,
                                      BoomSampler& model, const GenOptions& opt, double jscale,
                                      BudgetPeaks& peaks) {
  TableImage probe = head;
  probe.booms = {sec};
  const LibraryView lib(probe);
  const std::vector<double>& kn = sec.knots_m;
  std::vector<IntervalWorst> worst(kn.size() - 1);
  for (int m = 0; m < TM_COUNT; ++m) {
    for (double x : check_points(kn, opt.check_per_interval)) {
      const auto e =
          point_errors([&](int q) { return lib.at(0, m, q, x); }, model.at(m, x), jscale);
      for (int cl = 0; cl < BC_PAIR_TILT; ++cl) peaks.peak[cl].take(e[cl], k, m, x);
      const double f = goal_fraction(e, opt.goals);
      // A knot belongs to the intervals on both sides.
      const size_t hi = std::upper_bound(kn.begin(), kn.end(), x) - kn.begin();
      for (size_t i : {hi - 1, hi >= 2 && kn[hi - 1] == x ? hi - 2 : hi - 1})
        if (i < worst.size() && !(f <= worst[i].fraction)) worst[i] = {f, x};
    }
  }
  return worst;
}

// One knot in every interval whose worst point misses a goal, at that
// point but a tenth of the interval clear of either end (repeated rounds
// close in on a peak beside a knot).  Worst intervals first, up to
// max_knots in all; returns how many were added.
int refine_knots(std::vector<double>& kn, const std::vector<IntervalWorst>& worst, int max_knots) {
  std::vector<size_t> bad;
  for (size_t i = 0; i < worst.size(); ++i)
    if (!(worst[i].fraction <= 1.0)) bad.push_back(i);
  std::sort(bad.begin(), bad.end(),
            [&](size_t a, size_t b) { return !(worst[a].fraction <= worst[b].fraction); });
  std::vector<double> add;
  for (size_t i : bad) {
    const double a = kn[i], b = kn[i + 1], h = b - a;
    if (h < 20 * BT_MIN_SPACING_M) continue;  // the doubled knots at a boundary: leave them
    if (static_cast<int>(kn.size() + add.size()) >= max_knots) break;
    add.push_back(std::clamp(worst[i].x, a + 0.1 * h, b - 0.1 * h));
  }
  kn.insert(kn.end(), add.begin(), add.end());
  std::sort(kn.begin(), kn.end());
  return static_cast<int>(add.size());
}

// Section of boom k: fit, check, refine until the goals hold (or no knot
// can be added); the peaks of the final fit are merged into `peaks`.
BoomSection build_boom(const Spacecraft& sc, const TableImage& head, int k, const GenOptions& opt,
                       double jscale, const std::vector<int>& steep, BoomSampler& model,
                       int& knots_added) {
  const BoomParts& bp = sc.booms[k].parts;
  BoomSection sec;
  sec.length_m = bp.length();
  for (int c = 0; c < 3; ++c) sec.attachment_m[c] = sc.booms[k].attachment_m[c];
  const std::vector<double> bounds = bp.boundaries();
  sec.part_ends_m.assign(bounds.begin() + 1, bounds.end());
  sec.knots_m = boom_knots(bp, opt, steep);
  const size_t first_knots = sec.knots_m.size();
  for (int round = 0;; ++round) {
    for (int m = 0; m < TM_COUNT; ++m)
      sec.mode[m] = fit_mode(sec.knots_m, model, m, opt.fit_per_interval);
    BudgetPeaks peaks;
    const auto worst = check_boom(head, sec, k, model, opt, jscale, peaks);
    if (!opt.refine || round >= opt.max_rounds || peaks.misses(opt.goals).empty()) break;
    if (refine_knots(sec.knots_m, worst, opt.max_knots) == 0) break;
  }
  knots_added = static_cast<int>(sec.knots_m.size() - first_knots);
  return sec;
}

// Two booms shortened at once (severed, severed): interaction grids,
// checked at random points inside the grid cells.
void build_pairs(const Spacecraft& sc, double fuel, const GenOptions& opt, const MassProps& intact,
                 const std::vector<std::vector<int>>& steep, TableImage& img, BudgetPeaks& peaks,
                 int& solves) {
  const PairVec v0 = pair_vec(intact);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(0.05, 0.95);
  for (int i = 0; i < (int)sc.booms.size(); ++i)
    for (int j = i + 1; j < (int)sc.booms.size(); ++j) {
      PairGrid pg = build_pair(sc, fuel, i, j, opt, v0, steep[i], steep[j], solves);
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
          BudgetPeak& p = peaks.peak[BC_PAIR_TILT];
          if (!(err <= p.error)) p = {err, i, j, -1, xi, xj};
          ++solves;
        }
      img.pairs.push_back(std::move(pg));
    }
}

// The single-break budget as the C library evaluates the finished table
// (float32 data, the library's own Hermite code), at every check point.
void library_budget(const TableImage& img, std::vector<BoomSampler>& models, const GenOptions& opt,
                    double jscale, BudgetPeaks& peaks, uint32_t& samples) {
  const LibraryView lib(img);
  for (size_t k = 0; k < img.booms.size(); ++k) {
    const std::vector<double> xs = check_points(img.booms[k].knots_m, opt.check_per_interval);
    for (int m = 0; m < TM_COUNT; ++m)
      for (double x : xs) {
        const auto e = point_errors([&](int q) { return lib.at(int(k), m, q, x); },
                                    models[k].at(m, x), jscale);
        ++samples;
        for (int c = 0; c < BC_PAIR_TILT; ++c) peaks.peak[c].take(e[c], int(k), m, x);
      }
  }
}

// Every pair of booms in every pair of modes, compact (pair_compact.hpp);
// the pair budget the table carries is then measured on its bytes, through
// the library's bt_pair_tilt, at every check point of every grid.
void build_compact_pairs(const Spacecraft& sc, double fuel, const GenOptions& opt, TableImage& img,
                         GenReport& rep, uint32_t& samples) {
  CompactPairOptions co = opt.compact;
  if (opt.threads > 0) co.threads = opt.threads;
  const int n = static_cast<int>(sc.booms.size());
  std::vector<CompactPairReport> reps;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int mi = 0; mi < TM_COUNT; ++mi)
        for (int mj = 0; mj < TM_COUNT; ++mj) {
          reps.emplace_back();
          img.compact_pairs.push_back(
              build_compact_pair(sc, fuel, img, i, mi, j, mj, co, &reps.back()));
          rep.solves += reps.back().solves;
        }
  const LibraryView lib(img);
  BudgetPeak& peak = rep.peaks.peak[BC_PAIR_TILT];
  for (size_t c = 0; c < reps.size(); ++c) {
    const CompactPair& g = img.compact_pairs[c];
    rep.compact_ranks.push_back(g.rank());
    for (const CompactCheck& k : reps[c].checks) {
      double t[2] = {0, 0};
      const int rc = lib.pair_tilt(g.boom_i, g.mode_i, k.xi, g.boom_j, g.mode_j, k.xj, t);
      const Vector3d a(t[0], t[1], 1), b(k.tx, k.ty, 1);
      const double e = rc == BT_OK ? angle_between(a, b) * kRad2Deg : INFINITY;
      ++samples;
      if (!(e <= peak.error)) peak = {e, g.boom_i, g.boom_j, -1, k.xi, k.xj};
    }
  }
}

void fill_intact(TableImage& img, const MassProps& intact) {
  img.total_mass_kg = intact.total_mass;
  for (int c = 0; c < 3; ++c) img.intact_cm_m[c] = intact.cm[c];
  const Matrix3d& J0 = intact.inertia;
  img.intact_inertia = {J0(0, 0), J0(1, 1), J0(2, 2), J0(0, 1), J0(0, 2), J0(1, 2)};
  img.intact_tilt = {intact.mpa.x() / intact.mpa.z(), intact.mpa.y() / intact.mpa.z()};
}

}  // namespace

TableImage build_table(const Spacecraft& sc, double fuel, const GenOptions& opt,
                       GenReport* report) {
  for (int n : {opt.knots_main_wire, opt.knots_thin_wire, opt.knots_cylinder, opt.knots_sphere})
    if (n < 0 || n > 200) throw InputError("gen: knots per part must be in [0, 200]");
  if (opt.max_knots < 2 || opt.max_knots > int(BT_MAX_KNOTS))
    throw InputError("gen: --max-knots must be in [2, " + std::to_string(BT_MAX_KNOTS) + "]");
  if (opt.check_per_interval < 10 || opt.fit_per_interval < 2 || opt.max_rounds < 0 ||
      !(opt.boundary_gap_m >= BT_MIN_SPACING_M && opt.boundary_gap_m <= 1e-2))
    throw InputError(
        "gen: check points per interval must be >= 10, fit points >= 2, the "
        "boundary gap in [1 um, 1 cm]");
  const auto t0 = std::chrono::steady_clock::now();
  GenReport rep;
  TableImage img;
  img.spacecraft_name = sc.name;
  img.spacecraft_hash = spacecraft_hash(sc);
  img.fuel_fraction = fuel;
  img.generator_version = kGeneratorVersion;
  const MassProps intact = solve(sc, intact_state(sc, fuel), table_solve());
  ++rep.solves;
  fill_intact(img, intact);
  const double jscale = intact.inertia.cwiseAbs().maxCoeff();
  const TableImage head = img;

  const size_t n = sc.booms.size();
  std::vector<std::vector<int>> steep_all;
  std::vector<BoomSampler> models;
  for (size_t k = 0; k < n; ++k) {
    const BoomParts& bp = sc.booms[k].parts;
    std::vector<int> steep_right(bp.parts.size(), 0);
    for (size_t i = 1; i < bp.parts.size(); ++i)
      steep_right[i] = edge_density(bp.parts[i], true) > edge_density(bp.parts[i - 1], false);
    steep_all.push_back(steep_right);
    models.emplace_back(sc, fuel, int(k), intact.mpa);
  }
  // Booms are independent (each section depends on its own boom only), so
  // they are built on several threads with the same result as on one.
  img.booms.resize(n);
  rep.knots_added.assign(n, 0);
  std::vector<std::exception_ptr> failed(n);
  std::atomic<size_t> next{0};
  auto work = [&] {
    for (size_t k; (k = next++) < n;) try {
        img.booms[k] =
            build_boom(sc, head, int(k), opt, jscale, steep_all[k], models[k], rep.knots_added[k]);
      } catch (...) {  // handed on below, in boom order
        failed[k] = std::current_exception();
      }
  };
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (size_t t = 0; t < std::min<size_t>(n, opt.threads > 0 ? opt.threads : hw); ++t)
    pool.emplace_back(work);
  for (auto& th : pool) th.join();
  for (const auto& e : failed)
    if (e) std::rethrow_exception(e);
  // The budget the table carries: the library's evaluation of its bytes.
  uint32_t samples = 0;
  library_budget(img, models, opt, jscale, rep.peaks, samples);
  for (const BoomSampler& m : models) rep.solves += m.solves();
  if (opt.pairs) build_pairs(sc, fuel, opt, intact, steep_all, img, rep.peaks, rep.solves);
  BudgetGoals goals = opt.goals;
  if (opt.compact_pairs) {
    build_compact_pairs(sc, fuel, opt, img, rep, samples);
    goals.pair_tilt_deg = std::min(goals.pair_tilt_deg, opt.compact.tilt_goal_deg);
  }
  img.budget = rep.peaks.budget(samples);
  rep.budget = img.budget;
  rep.misses = rep.peaks.misses(goals);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (report) *report = rep;
  return img;
}

}  // namespace boomtab
