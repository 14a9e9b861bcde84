// boomtab locate-plots: the figures of the break-location answer, for any
// spacecraft (default: the shipped one and its tables).
//  locate_likelihood.png  -2 ln L over X (bt_locate_neg2ll) for example
//                         breaks of boom 1 (three on the main wire, one in
//                         the middle of every further part), both modes,
//                         with the 3-sigma level;
//  locate_width.png       interval width vs X against the Cramer-Rao 3-sigma
//                         width with and without the fuel uncertainty (and,
//                         for the shipped spacecraft, the paper's Eq. 35
//                         figures), plus the Monte-Carlo medians of
//                         validate-locate if present;
//  locate_mode.png        P(true mode | boom) over X: where the mode can be told;
//  locate_pairs.png       two booms: -2 ln L over (X_1, X_j) of boom 1 and
//                         its most opposite boom from one observation (the
//                         consistent curve), the same pair from a sequence
//                         and boom 1 with its nearest-to-90-degree boom
//                         (3-sigma Fisher ellipses).
// Every position comes from the spacecraft's own parts.  Truth: the full
// model with one seeded noise draw; the estimator: the tables (two booms:
// the library's estimate when the tables carry pair sections, else the full
// model's).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <unistd.h>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "boomtab.h"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "cli/data_dir.hpp"
#include "io/files.hpp"
#include "io/gnuplot.hpp"
#include "locate/monte_carlo.hpp"
#include "locate/pair_library.hpp"
#include "locate/table_set.hpp"
#include "locate/two_boom.hpp"
#include "model/solver.hpp"
#include "tables/table_file.hpp"

namespace boomtab::cli {
namespace {

constexpr double kRad = 0.017453292519943295;
constexpr int kCurveSamples = 3000;

struct Setup {
  Spacecraft sc;
  double fuel = 0.3, fuel_sigma = 0.01, sigma = 0.001 * kRad;
  unsigned seed = 7;
  std::string dir;
  bool paper = false;  // the shipped spacecraft: the paper's Eq. 35 figures apply
};

std::string num(double v, int digits = 4) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

bt_locate_options lib_options(const Setup& s, const Loaded& L) {
  bt_locate_options o;
  bt_locate_options_init(&o);
  o.mpa_sigma_rad = s.sigma;
  o.fuel_fraction = s.fuel;
  o.fuel_sigma = s.fuel_sigma;
  o.model_sigma_rad = budget_sigma(L);
  return o;
}

void check(int rc, const char* what) {
  if (rc != BT_OK)
    throw std::runtime_error(std::string("locate-plots: ") + what + ": " + bt_strerror(rc));
}

// One panel of the likelihood figure: a stretch of boom 1 and the example
// breaks drawn in it.
struct Panel {
  std::string title;
  double lo = 0, hi = 0;
  std::vector<double> examples;
};

// The main wire with breaks at 3.5 %, 35 % and 79 % of it, then every
// further part with a break in its middle, the x range a third of the part
// wider on each side.
std::vector<Panel> likelihood_panels(const BoomParts& bp) {
  const std::vector<double> b = bp.boundaries();
  std::vector<Panel> ps;
  const double l1 = b[1];
  ps.push_back({bp.region_name(0.5 * l1), 0.0, bp.length(), {0.035 * l1, 0.351 * l1, 0.789 * l1}});
  for (size_t p = 1; p + 1 < b.size(); ++p) {
    const double len = b[p + 1] - b[p];
    ps.push_back({bp.region_name(0.5 * (b[p] + b[p + 1])),
                  std::max(0.0, b[p] - len / 3),
                  std::min(bp.length(), b[p + 1] + len / 3),
                  {0.5 * (b[p] + b[p + 1])}});
  }
  return ps;
}

// The neg2ll curves of both modes of boom 1 for one noisy break at xt,
// relative to the smaller minimum of the two modes' candidates.
void likelihood_block(const Setup& s, const Loaded& L, std::mt19937_64& rng, double xt,
                      const Panel& p, std::ostream& f) {
  const bt_locate_options o = lib_options(s, L);
  State st = intact_state(s.sc, s.fuel);
  const Vector3d b = noisy_mpa(solve(s.sc, st).mpa, rng, s.sigma);
  st.booms[0].fraction = xt / s.sc.booms[0].parts.length();
  const Vector3d a = noisy_mpa(solve(s.sc, st).mpa, rng, s.sigma);
  const double Lt = L.t[0].boom[0].length_m;  // the library's own bound
  std::vector<double> x(kCurveSamples + 1), fs(x.size()), fu(x.size());
  for (int i = 0; i <= kCurveSamples; i++)
    x[i] = std::min(Lt, p.lo + (std::min(p.hi, Lt) - p.lo) * i / kCurveSamples);
  const uint32_t n = static_cast<uint32_t>(L.ptr.size()), nx = static_cast<uint32_t>(x.size());
  check(bt_locate_neg2ll(L.ptr.data(), n, b.data(), a.data(), &o, 0, BT_MODE_SEVERED, nx, x.data(),
                         fs.data()),
        "likelihood");
  check(bt_locate_neg2ll(L.ptr.data(), n, b.data(), a.data(), &o, 0, BT_MODE_UNDEPLOYED, nx,
                         x.data(), fu.data()),
        "likelihood");
  bt_locate_result r;
  const int rc = bt_locate(L.ptr.data(), n, b.data(), a.data(), &o, &r);
  if (rc != BT_OK && rc != BT_E_NO_FIT) check(rc, "bt_locate");
  double ref = 1e300;
  for (uint32_t c = 0; c < r.n_candidates; c++)
    if (r.candidate[c].boom == 0) {
      double fm;
      check(bt_locate_neg2ll(L.ptr.data(), n, b.data(), a.data(), &o, 0, r.candidate[c].mode, 1,
                             &r.candidate[c].x_m, &fm),
            "likelihood");
      ref = std::min(ref, fm);
    }
  f << "# X_true " << xt << "\n";
  for (size_t i = 0; i < x.size(); i++)
    f << x[i] << " " << fs[i] - ref << " " << fu[i] - ref << "\n";
  f << "\n\n";
}

std::string likelihood_csv(const Setup& s, const Loaded& L, const std::vector<Panel>& panels) {
  std::ostringstream f;
  f.precision(10);
  f << "# example blocks (boom 1 severed at X_true): x_m d_neg2ll_severed d_neg2ll_undeployed; "
       "reference: the smaller minimum of the two modes\n";
  std::mt19937_64 rng(s.seed);
  for (const Panel& p : panels)
    for (double xt : p.examples) likelihood_block(s, L, rng, xt, p, f);
  return f.str();
}

// Noise-free breaks of boom 1 (severed) along its first part: the
// likelihood set's width and the Cramer-Rao widths.
std::string width_csv(const Setup& s, const Loaded& L) {
  const BoomParts& bp = s.sc.booms[0].parts;
  const double Lb = bp.length(), l1 = bp.part_start(1);
  const bt_locate_options o = lib_options(s, L);
  size_t on, lo, hi;
  fuel_neighbours(L, s.fuel, on, lo, hi);
  const double s2 = 2 * s.sigma * s.sigma + o.model_sigma_rad * o.model_sigma_rad;
  std::ostringstream f;
  f.precision(8);
  f << "# x_m width_noise_free_m crb3s_fuel_m crb3s_m (" << s.sc.name << ", boom 1 severed, fill "
    << s.fuel << ", fuel sigma " << s.fuel_sigma << ")\n";
  const State st0 = intact_state(s.sc, s.fuel);
  const Vector3d b = solve(s.sc, st0).mpa;
  for (int i = 1; i <= 112; ++i) {
    const double x = l1 * i / 114.0;
    State st = st0;
    st.booms[0].fraction = x / Lb;
    const Vector3d a = solve(s.sc, st).mpa;
    bt_locate_result r;
    check(bt_locate(L.ptr.data(), (uint32_t)L.ptr.size(), b.data(), a.data(), &o, &r), "bt_locate");
    double w = 0;
    for (uint32_t c = 0; c < r.n_candidates; c++)
      if (r.candidate[c].boom == 0 && r.candidate[c].mode == BT_MODE_SEVERED)
        for (uint32_t k = 0; k < r.candidate[c].n_segments; k++)
          w += r.candidate[c].segment_m[k][1] - r.candidate[c].segment_m[k][0];
    double cf, c0;
    crb(L, on, lo, hi, 0, BT_MODE_SEVERED, x, s2, s.fuel_sigma * s.fuel_sigma, cf, c0);
    f << x << " " << w << " " << cf << " " << c0 << "\n";
  }
  return f.str();
}

// Can the mode be told?  P(true mode | boom 1) for a noise-free shift of a
// boom-1 break in each mode, over the whole boom (blocks: severed truth,
// undeployed truth), the hardware sampled densely.
std::string mode_csv(const Setup& s, const Loaded& L) {
  const BoomParts& bp = s.sc.booms[0].parts;
  const double Lt = L.t[0].boom[0].length_m, l1 = bp.part_start(1), h0 = l1 * (1 - 0.0018);
  const bt_locate_options o = lib_options(s, L);
  std::vector<double> xs;
  for (int i = 1; i < 228; i++) xs.push_back(h0 * i / 228.0);
  for (int i = 0; i <= 400; i++) xs.push_back(std::min(Lt, h0 + (Lt - h0) * i / 400.0));
  std::ostringstream f;
  f.precision(8);
  f << "# x_m p_true_mode (boom 1, fill " << s.fuel << ", fuel sigma " << s.fuel_sigma
    << ", noise-free shift; 0.5: cannot tell)\n";
  const State st0 = intact_state(s.sc, s.fuel);
  const Vector3d b = solve(s.sc, st0).mpa;
  for (int m = 0; m < 2; m++) {
    f << "# truth " << (m ? "undeployed" : "severed") << "\n";
    for (double x : xs) {
      State st = st0;
      st.booms[0] = {x / Lt, m ? BoomMode::Undeployed : BoomMode::Severed};
      const Vector3d a = solve(s.sc, st).mpa;
      bt_locate_result r;
      const int rc = bt_locate(L.ptr.data(), (uint32_t)L.ptr.size(), b.data(), a.data(), &o, &r);
      if (rc == BT_E_NO_FIT) continue;  // a break at the very tip: no shift to speak of
      check(rc, "bt_locate");
      double p[2] = {0, 0};
      for (uint32_t c = 0; c < r.n_candidates; c++)
        if (r.candidate[c].boom == 0) p[r.candidate[c].mode] = r.candidate[c].probability;
      if (p[0] + p[1] > 0) f << x << " " << p[m] / (p[0] + p[1]) << "\n";
    }
    f << "\n\n";
  }
  return f.str();
}

// Boom 1's partners for the two-boom figure: the most opposite boom (dot of
// the directions < -0.5) and the one nearest 90 degrees (|dot| < 0.5); -1
// where the spacecraft has none.
struct Partners {
  int opposite = -1, adjacent = -1;
};

Partners partners(const Spacecraft& sc, double fuel) {
  const MassProps p = solve(sc, intact_state(sc, fuel));
  Partners q;
  double dmin = -0.5, amin = 0.5;
  for (int k = 1; k < static_cast<int>(sc.booms.size()); ++k) {
    const double d = p.boom_dirs[0].dot(p.boom_dirs[k]);
    if (d < dmin) {
      dmin = d;
      q.opposite = k;
    }
    if (std::fabs(d) < amin) {
      amin = std::fabs(d);
      q.adjacent = k;
    }
  }
  return q;
}

void ellipse(std::ostream& f, const PairResult& r, double dchi2) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(r.fisher.inverse());
  for (int k = 0; k <= 100; k++) {
    const double t = 6.283185307179586 * k / 100;
    const Eigen::Vector2d u(std::cos(t), std::sin(t));
    const Eigen::Vector2d p = r.x_m + std::sqrt(dchi2) * es.operatorSqrt() * u;
    f << p(0) << " " << p(1) << "\n";
  }
  f << "\n\n";
}

// Truth of the two-boom figure: boom 1 at 51 % of its length, the other at 68 %.
struct PairFigure {
  int map_j = -1, adj_j = -1;  // the pair of the map (opposite if any), the adjacent one
  double xi = 0, xj = 0, xa = 0;
  std::string source;  // the estimator: "library" or "full model"
};

// The two-boom figure's estimates: on tables with pair sections the
// library's (bt_locate_pair for one observation, the generator's search on
// the library's tilts for the sequence, with the tables' tilt budget as the
// model sigma, as `locate`), else the full model's.
struct PairEstimator {
  const Setup& s;
  const Loaded* L;  // null: the full model
  TwoBoomOptions o;
  PairResult one(const TwoBoomObservation& obs, const PairHypothesis& h) const {
    if (!L || obs.after.size() == 2)
      return L ? locate_pair(*L, obs, o, h) : locate_pair(s.sc, obs, o, h);
    bt_locate_options lo = pair_locate_options(o);
    PairResult r = library_pairs(*L, obs.before, obs.after[0], lo, {h}).pairs.front();
    if (r.h.first != h.first)
      throw InputError("locate-plots: the figure's pair must list boom 1 first");
    return r;
  }
  PairLikelihood likelihood(const TwoBoomObservation& obs, const PairHypothesis& h) const {
    return L ? PairLikelihood(*L, obs, o, h) : PairLikelihood(s.sc, obs, o, h);
  }
  const char* source() const { return L ? "library" : "full model"; }
};

std::string pairs_csv(const Setup& s, const Loaded& L, const PairFigure& g, std::string& map) {
  std::mt19937_64 rng(s.seed + 1);
  PairEstimator e{s, tables_carry_pairs(L) ? &L : nullptr, {}};
  TwoBoomOptions& o = e.o;
  o.sigma_rad = s.sigma;
  o.fuel = s.fuel;
  o.fuel_sigma = s.fuel_sigma;
  if (e.L) o.model_sigma_rad = budget_sigma(L);
  auto observe = [&](const PairHypothesis& h, double xj, bool seq) {
    State st = intact_state(s.sc, s.fuel);
    TwoBoomObservation obs;
    obs.before = noisy_mpa(solve(s.sc, st).mpa, rng, s.sigma);
    st.booms[h.first].fraction = g.xi / s.sc.booms[h.first].parts.length();
    if (seq) obs.after.push_back(noisy_mpa(solve(s.sc, st).mpa, rng, s.sigma));
    st.booms[h.second].fraction = xj / s.sc.booms[h.second].parts.length();
    obs.after.push_back(noisy_mpa(solve(s.sc, st).mpa, rng, s.sigma));
    return obs;
  };
  const PairHypothesis hm{0, g.map_j, BoomMode::Severed, BoomMode::Severed};
  const TwoBoomObservation o1 = observe(hm, g.xj, false), o2 = observe(hm, g.xj, true);
  const PairResult r1 = e.one(o1, hm), r2 = e.one(o2, hm);
  {  // the likelihood map of the pair, one observation
    const PairLikelihood like = e.likelihood(o1, hm);
    std::ostringstream f;
    f << "# x1_m xj_m d_neg2ll (booms 1+" << g.map_j + 1
      << " severed, one observation), clipped at 40; estimated on: " << e.source() << "\n";
    const int n = 90;
    for (int a = 0; a <= n; a++) {
      for (int b = 0; b <= n; b++) {
        const double x1 = like.length(0) * a / n, x2 = like.length(1) * b / n;
        f << x1 << " " << x2 << " " << std::min(40.0, like.neg2ll(x1, x2) - r1.neg2ll_min) << "\n";
      }
      f << "\n";
    }
    map = f.str();
  }
  std::ostringstream f;
  f << "# blocks: 0 consistent curve (one obs); 1 truth; 2 ML + ellipse (sequence); 3 ML + ellipse "
       "(the adjacent pair, one obs), 4 its truth\n";
  for (const auto& c : r1.curve) f << c.xi << " " << c.xj << "\n";
  f << "\n\n" << g.xi << " " << g.xj << "\n\n\n";
  ellipse(f, r2, o.dchi2);
  if (g.adj_j >= 0 && g.adj_j != g.map_j) {
    const PairHypothesis ha{0, g.adj_j, BoomMode::Severed, BoomMode::Severed};
    const PairResult r3 = e.one(observe(ha, g.xa, false), ha);
    ellipse(f, r3, o.dchi2);
    f << g.xi << " " << g.xa << "\n\n\n";
    std::printf(
        "pairs (%s): booms 1+%d one obs: identifiable %d, %zu curve samples; sequence: (%.3f, "
        "%.3f) +- (%.3f, %.3f) m; booms 1+%d: (%.3f, %.3f) +- (%.3f, %.3f) m\n",
        e.source(), g.map_j + 1, r1.identifiable, r1.curve.size(), r2.x_m(0), r2.x_m(1),
        r2.sigma_m(0), r2.sigma_m(1), g.adj_j + 1, r3.x_m(0), r3.x_m(1), r3.sigma_m(0),
        r3.sigma_m(1));
  }
  return f.str();
}

}  // namespace

namespace {

using io::gnuplot_quote;

std::string likelihood_script(const Setup& s, const std::vector<Panel>& panels) {
  std::ostringstream g;
  const int w = std::max(1000, 460 * static_cast<int>(panels.size()));
  g << "set terminal pngcairo size " << w << ",460 font 'Sans,10'\n"
    << "set datafile commentschars '#'\nset grid\n"
    << io::gnuplot_set_output("locate_likelihood.png") << "set multiplot layout 1," << panels.size()
    << " title "
    << gnuplot_quote("Likelihood of the break location, " + s.sc.name +
                     " boom 1 severed (truth: full model, one noise draw; fuel sigma " +
                     num(s.fuel_sigma) + "; solid: severed, dashed: undeployed hypothesis)")
    << "\nset ylabel '{/Symbol D}(-2 ln L)'\nset yrange [0:40]\nset key top right\n"
    << "f = 'locate_likelihood.csv'\nset xlabel 'break location X (m)'\n";
  int block = 0;
  for (size_t p = 0; p < panels.size(); ++p) {
    g << "set title " << gnuplot_quote(panels[p].title) << "\nset xrange [" << panels[p].lo << ":"
      << panels[p].hi << "]\nplot ";
    for (size_t e = 0; e < panels[p].examples.size(); ++e, ++block) {
      const int lc = block + 1;
      g << "f index " << block << " using 1:2 with lines lw 2 lc " << lc
        << " title 'X_{true} = " << num(panels[p].examples[e], 5) << " m', f index " << block
        << " using 1:3 with lines dt 2 lw 1 lc " << lc << " notitle, ";
    }
    g << "9 with lines lc rgb 'black' dt 3 " << (p == 0 ? "title '3-sigma level'" : "notitle")
      << "\n";
  }
  g << "unset multiplot\nunset xrange\nunset yrange\nunset title\n";
  return g.str();
}

std::string width_script(const Setup& s, bool have_mc) {
  const BoomParts& bp = s.sc.booms[0].parts;
  const double l1 = bp.part_start(1);
  std::ostringstream g;
  g << "set terminal pngcairo size 860,500 font 'Sans,10'\nset datafile commentschars '#'\n"
    << "set grid\n"
    << io::gnuplot_set_output("locate_width.png")
    << "set logscale y\nset xlabel 'break location X (m)'\nset ylabel '3-sigma interval full "
       "width (m)'\n"
    << "set title "
    << gnuplot_quote("Break-location interval vs the Cramer-Rao bound (" + s.sc.name +
                     " boom 1 severed, fill " + num(s.fuel) + ")")
    << "\nset key top right\n"
    << "plot 'locate_width.csv' using 1:2 with lines lw 2 title 'likelihood set (noise-free "
       "shift)', "
    << "'' using 1:3 with lines dt 2 lw 2 title 'Cramer-Rao 3{/Symbol s}, fuel {/Symbol s} "
    << num(s.fuel_sigma) << "', "
    << "'' using 1:4 with lines dt 3 lw 2 title 'Cramer-Rao 3{/Symbol s}, fuel known'";
  if (s.paper)  // the paper's positions as the report places them
    g << ", '-' using 1:2 with points pt 7 ps 1.5 title 'paper, Eq. 35 (6 m / 50 cm / 20-30 cm)'";
  if (have_mc)
    g << ", 'locate_width_mc.csv' using 1:2 with points pt 5 ps 1.2 title 'validate-locate "
         "median width, boom 1, both modes (bins)', "
      << "'' using 1:3 with points pt 4 ps 1.8 title 'validate-locate median Cramer-Rao "
         "3{/Symbol s} with fuel, same trials'";
  g << "\n";
  if (s.paper)
    g << 0.0175 * l1 << " 6\n"
      << 0.5 * bp.length() << " 0.5\n"
      << (1 - 0.0175) * l1 << " 0.25\ne\n";
  g << "unset logscale y\nunset title\n";
  return g.str();
}

std::string mode_script(const Setup& s) {
  const BoomParts& bp = s.sc.booms[0].parts;
  const double l1 = bp.part_start(1), h0 = l1 * (1 - 0.0018);
  std::ostringstream g;
  g << "set terminal pngcairo size 1100,400 font 'Sans,10'\nset datafile commentschars '#'\n"
    << "set grid\n"
    << io::gnuplot_set_output("locate_mode.png") << "set multiplot layout 1,2 title "
    << gnuplot_quote("Can the mode be told? P(true mode | boom 1) for a noise-free shift (" +
                     s.sc.name + "; 0.5: the modes predict the same shift)")
    << "\nset yrange [0:1.05]\nset ylabel 'P(true mode | boom)'\nset key bottom right\n"
    << "set title " << gnuplot_quote(bp.region_name(0.5 * l1)) << "\nset xrange [0:" << l1
    << "]\nset xlabel 'break location X (m)'\n"
    << "plot 'locate_mode.csv' index 0 using 1:2 with lines lw 2 title 'severed', '' index 1 "
       "using 1:2 with lines lw 2 title 'undeployed'\n"
    << "set title 'the end of the main wire and the hardware beyond'\nset xrange [" << h0 << ":"
    << bp.length() << "]\n"
    << "plot 'locate_mode.csv' index 0 using 1:2 with lines lw 2 title 'severed', '' index 1 "
       "using 1:2 with lines lw 2 title 'undeployed'\nunset multiplot\nunset xrange\nunset "
       "yrange\nunset title\n";
  return g.str();
}

std::string pairs_script(const Setup& s, const PairFigure& f) {
  const double li = s.sc.booms[0].parts.length(), lj = s.sc.booms[f.map_j].parts.length();
  const bool adj = f.adj_j >= 0 && f.adj_j != f.map_j;
  const double span = 0.068 * std::max(li, lj);
  const double ylo = std::min(f.xj, adj ? f.xa : f.xj) - span,
               yhi = std::max(f.xj, adj ? f.xa : f.xj) + span;
  const std::string j = std::to_string(f.map_j + 1);
  std::ostringstream g;
  g << "set terminal pngcairo size 1100,460 font 'Sans,10'\nset datafile commentschars '#'\n"
    << "set grid\n"
    << io::gnuplot_set_output("locate_pairs.png") << "set multiplot layout 1,2 title "
    << gnuplot_quote("Two booms at once (" + s.sc.name + "): X_1 = " + num(f.xi) + " m, X_" + j +
                     " = " + num(f.xj) + " m; estimated by the " + f.source)
    << "\nset title " << gnuplot_quote("booms 1+" + j + ", one observation: {/Symbol D}(-2 ln L)")
    << "\nset xlabel 'X_1 (m)'\nset key bottom right box opaque\nset ylabel 'X_" << j
    << " (m)'\nset xrange [0:" << li << "]\nset yrange [0:" << lj
    << "]\nset cbrange [0:40]\nset size ratio -1\n"
    << "set palette defined (0 '#08306b', 11.83 '#6baed6', 11.84 '#f7fbff', 40 '#ffffff')\n"
    << "plot 'locate_pairs_map.csv' using 1:2:3 with image notitle, 'locate_pairs.csv' index 0 "
       "using 1:2 with points pt 7 ps 0.5 lc rgb 'orange' title 'consistent curve (samples)', '' "
       "index 1 using 1:2 with points pt 3 ps 2 lc rgb 'red' title 'truth'\n"
    << "set title 'resolved: 3-sigma regions (2 dof, Fisher)'\nset xrange [" << f.xi - span << ":"
    << f.xi + span << "]\nset yrange [" << ylo << ":" << yhi << "]\nset ylabel 'X_j (m)'\n"
    << "plot 'locate_pairs.csv' index 2 using 1:2 with lines lw 2 title "
    << gnuplot_quote("booms 1+" + j + ", sequence of two")
    << ", '' index 1 using 1:2 with points "
       "pt 3 ps 2 lc rgb 'red' title 'truth'";
  if (adj)
    g << ", '' index 3 using 1:2 with lines lw 2 title "
      << gnuplot_quote("booms 1+" + std::to_string(f.adj_j + 1) + " (near 90 deg), one observation")
      << ", '' index 4 using 1:2 with points pt 3 ps 2 lc rgb 'dark-red' notitle";
  g << "\nunset multiplot\n";
  return g.str();
}

struct PlotArgs {
  std::string dir = "docs/plots", spacecraft;
  std::vector<std::string> tables;
  double fuel = 0.3, fuel_sigma = 0.01, sigma_deg = 0.001;
  unsigned seed = 7;
};

void run_plots(const PlotArgs& a) {
  Setup s;
  s.sc = a.spacecraft.empty() ? default_spacecraft() : load_spacecraft(a.spacecraft);
  s.paper = spacecraft_hash(s.sc) == spacecraft_hash(default_spacecraft());
  s.fuel = a.fuel;
  s.fuel_sigma = a.fuel_sigma;
  s.sigma = a.sigma_deg * kRad;
  s.seed = a.seed;
  s.dir = a.dir;
  if (!(a.sigma_deg > 0) || !(a.fuel_sigma >= 0))
    throw InputError("locate-plots: --sigma-deg must be > 0, --fuel-sigma >= 0");
  std::vector<std::string> files = a.tables;
  if (files.empty())
    for (const auto& p : fuel_table_paths(data_dir("locate-plots"), s.sc.name))
      if (std::ifstream(p)) files.push_back(p);
  Loaded L;
  load(L, files, "locate-plots");
  require_spacecraft(L, s.sc, a.spacecraft.empty() ? "the shipped default" : a.spacecraft,
                     "locate-plots");
  require_fuel_inside(L, s.fuel, "--fuel", "locate-plots");
  const OutputDir out("locate-plots", a.dir);
  const std::vector<Panel> panels = likelihood_panels(s.sc.booms[0].parts);
  io::AtomicFiles written;
  written.add(out.file("locate_likelihood.csv"), likelihood_csv(s, L, panels));
  written.add(out.file("locate_width.csv"), width_csv(s, L));
  written.add(out.file("locate_mode.csv"), mode_csv(s, L));
  const Partners q = partners(s.sc, s.fuel);
  PairFigure f;
  f.map_j = q.opposite >= 0 ? q.opposite : q.adjacent;
  f.adj_j = q.adjacent;
  f.xi = 0.5093 * s.sc.booms[0].parts.length();
  f.source = tables_carry_pairs(L) ? "library" : "full model";
  const bool pairs = f.map_j >= 0;
  std::vector<std::string> pngs = {"locate_likelihood.png", "locate_width.png", "locate_mode.png"};
  if (pairs) {
    f.xj = 0.6791 * s.sc.booms[f.map_j].parts.length();
    if (f.adj_j >= 0) f.xa = 0.6791 * s.sc.booms[f.adj_j].parts.length();
    std::string map;
    written.add(out.file("locate_pairs.csv"), pairs_csv(s, L, f, map));
    written.add(out.file("locate_pairs_map.csv"), map);
    pngs.push_back("locate_pairs.png");
  }
  const bool mc = ::access(out.file("locate_width_mc.csv").c_str(), R_OK) == 0;
  written.add(out.file("locate.gp"), std::string(io::kGnuplotPrologue) +
                                         likelihood_script(s, panels) + width_script(s, mc) +
                                         mode_script(s) + (pairs ? pairs_script(s, f) : ""));
  written.commit();
  io::run_gnuplot("locate-plots", out.path(), "locate.gp", pngs);
  std::printf("wrote %s/locate_likelihood.png, locate_width.png, locate_mode.png%s%s\n",
              out.path().c_str(),
              pairs ? ", locate_pairs.png" : " (no second boom for the two-boom figure)",
              mc ? "" : " (no locate_width_mc.csv: run make validate-locate first)");
}

}  // namespace

void add_locate_plots(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "locate-plots", "Figures of locate: likelihood over X, widths vs CRB, modes, two booms");
  auto a = std::make_shared<PlotArgs>();
  sub->add_option("--dir", a->dir, "output directory (created if missing)")
      ->capture_default_str()
      ->check(non_empty());
  sub->add_option("--spacecraft", a->spacecraft, "spacecraft file (default: the shipped one)");
  sub->add_option(
      "--table", a->tables,
      "tables of the spacecraft (default: tables/<spacecraft name>-f*.btab that exist)");
  sub->add_option("--fuel", a->fuel, "nominal fill fraction")
      ->capture_default_str()
      ->check(fraction());
  sub->add_option("--fuel-sigma", a->fuel_sigma, "fuel 1-sigma, absolute")
      ->capture_default_str()
      ->check(non_negative());
  sub->add_option("--sigma-deg", a->sigma_deg, "MPA 1-sigma per transverse axis, deg")
      ->capture_default_str()
      ->check(positive());
  sub->add_option("--seed", a->seed, "random seed of the noise draws")->capture_default_str();
  sub->callback([a] { run_plots(*a); });
}

}  // namespace boomtab::cli
