// boomtab locate-plots: the figures of the break-location answer.
//  locate_likelihood.png  -2 ln L over X (bt_locate_neg2ll) for example
//                         breaks of boom 1, both modes, with the 3-sigma level;
//  locate_width.png       interval width vs X against the Cramer-Rao 3-sigma
//                         width with and without the fuel uncertainty and the
//                         paper's Eq. 35 figures (6 m / 50 cm / 20-30 cm), plus
//                         the Monte-Carlo medians of validate-locate if present;
//  locate_mode.png        P(true mode | boom) over X: where the mode can be told;
//  locate_pairs.png       two booms: -2 ln L over (X_1, X_2) of an opposite
//                         pair from one observation (the consistent curve), the
//                         same pair from a sequence and an adjacent pair (3-sigma
//                         Fisher ellipses).
// Truth: the full model at fill 0.3 with one seeded noise draw (MPA 0.001 deg
// per axis, 1 sigma); tables: the shipped ones.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "boomtab.h"
#include "cli/commands.hpp"
#include "cli/data_dir.hpp"
#include "cli/common.hpp"
#include "io/gnuplot.hpp"
#include "locate/table_set.hpp"
#include "tables/table_file.hpp"
#include "locate/monte_carlo.hpp"
#include "locate/two_boom.hpp"
#include "model/solver.hpp"

namespace boomtab::cli {
namespace {

constexpr double kRad = 0.017453292519943295;

struct Setup {
  Spacecraft sc = default_spacecraft();
  double fuel = 0.3, fuel_sigma = 0.01, sigma = 0.001 * kRad;
  unsigned seed = 7;
};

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

// One column block per example: x, d(-2 ln L) severed, undeployed.
void likelihood_csv(const Setup& s, const Loaded& L, const std::string& path) {
  const double Lb = s.sc.booms[0].parts.length();
  const double xs[6] = {2.0, 20.0, 45.0, 57.03, 58.0, 58.86};
  std::ofstream f(path);
  f << "# example blocks (boom 1 severed at X_true): x_m d_neg2ll_severed d_neg2ll_undeployed; "
       "reference: the smaller minimum of the two modes\n";
  const bt_locate_options o = lib_options(s, L);
  std::mt19937_64 rng(s.seed);
  for (double xt : xs) {
    State st = intact_state(s.sc, s.fuel);
    const Vector3d b = noisy_mpa(solve(s.sc, st).mpa, rng, s.sigma);
    st.booms[0].fraction = xt / Lb;
    const Vector3d a = noisy_mpa(solve(s.sc, st).mpa, rng, s.sigma);
    const bool end = xt > 56.5;
    const int n = 3000;
    std::vector<double> x(n + 1), fs(n + 1), fu(n + 1);
    const double Lt = L.t[0].boom[0].length_m;  // the library's own bound
    for (int i = 0; i <= n; i++) x[i] = std::min(Lt, end ? 56.8 + (Lt - 56.8) * i / n : Lt * i / n);
    check(bt_locate_neg2ll(L.ptr.data(), (uint32_t)L.ptr.size(), b.data(), a.data(), &o, 0,
                           BT_MODE_SEVERED, n + 1, x.data(), fs.data()),
          "likelihood");
    check(bt_locate_neg2ll(L.ptr.data(), (uint32_t)L.ptr.size(), b.data(), a.data(), &o, 0,
                           BT_MODE_UNDEPLOYED, n + 1, x.data(), fu.data()),
          "likelihood");
    bt_locate_result r;
    const int rc = bt_locate(L.ptr.data(), (uint32_t)L.ptr.size(), b.data(), a.data(), &o, &r);
    if (rc != BT_OK && rc != BT_E_NO_FIT) check(rc, "bt_locate");
    double ref = 1e300;
    for (uint32_t c = 0; c < r.n_candidates; c++)
      if (r.candidate[c].boom == 0) {
        double fm;
        check(bt_locate_neg2ll(L.ptr.data(), (uint32_t)L.ptr.size(), b.data(), a.data(), &o, 0,
                               r.candidate[c].mode, 1, &r.candidate[c].x_m, &fm),
              "likelihood");
        ref = std::min(ref, fm);
      }
    f << "# X_true " << xt << "\n";
    for (int i = 0; i <= n; i++) f << x[i] << " " << fs[i] - ref << " " << fu[i] - ref << "\n";
    f << "\n\n";
  }
}

void width_csv(const Setup& s, const Loaded& L, const std::string& path) {
  const double Lb = s.sc.booms[0].parts.length();
  const bt_locate_options o = lib_options(s, L);
  size_t on, lo, hi;
  fuel_neighbours(L, s.fuel, on, lo, hi);
  const double s2 = 2 * s.sigma * s.sigma + o.model_sigma_rad * o.model_sigma_rad;
  std::ofstream f(path);
  f << "# x_m width_noise_free_m crb3s_fuel_m crb3s_m (boom 1 severed, fill 0.3, fuel sigma "
       "0.01)\n";
  const State st0 = intact_state(s.sc, s.fuel);
  const Vector3d b = solve(s.sc, st0).mpa;
  for (double x = 0.5; x <= 56.0 + 1e-9; x += 0.5) {
    State st = st0;
    st.booms[0].fraction = x / Lb;
    const Vector3d a = solve(s.sc, st).mpa;
    bt_locate_result r;
    const int rc = bt_locate(L.ptr.data(), (uint32_t)L.ptr.size(), b.data(), a.data(), &o, &r);
    if (rc != BT_OK) check(rc, "bt_locate");
    double w = 0;
    for (uint32_t c = 0; c < r.n_candidates; c++)
      if (r.candidate[c].boom == 0 && r.candidate[c].mode == BT_MODE_SEVERED)
        for (uint32_t k = 0; k < r.candidate[c].n_segments; k++)
          w += r.candidate[c].segment_m[k][1] - r.candidate[c].segment_m[k][0];
    double cf, c0;
    crb(L, on, lo, hi, 0, BT_MODE_SEVERED, x, s2, s.fuel_sigma * s.fuel_sigma, cf, c0);
    f << x << " " << w << " " << cf << " " << c0 << "\n";
  }
}

// Can the mode be told?  P(true mode | boom 1) for a noise-free shift of a
// boom-1 break in each mode, over the whole boom (blocks: severed truth,
// undeployed truth).
void mode_csv(const Setup& s, const Loaded& L, const std::string& path) {
  const double Lt = L.t[0].boom[0].length_m;
  const bt_locate_options o = lib_options(s, L);
  std::vector<double> xs;
  for (double x = 0.25; x < 56.9; x += 0.25) xs.push_back(x);
  for (int i = 0; i <= 400; i++) xs.push_back(std::min(Lt, 56.9 + (Lt - 56.9) * i / 400.0));
  std::ofstream f(path);
  f << "# x_m p_true_mode (boom 1, fill 0.3, fuel sigma 0.01, noise-free shift; 0.5: cannot "
       "tell)\n";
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
      if (rc != BT_OK) continue;  // a break at the very tip: no shift to speak of
      double p[2] = {0, 0};
      for (uint32_t c = 0; c < r.n_candidates; c++)
        if (r.candidate[c].boom == 0) p[r.candidate[c].mode] = r.candidate[c].probability;
      if (p[0] + p[1] > 0) f << x << " " << p[m] / (p[0] + p[1]) << "\n";
    }
    f << "\n\n";
  }
}

void ellipse(std::ofstream& f, const PairResult& r, double dchi2) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(r.fisher.inverse());
  for (int k = 0; k <= 100; k++) {
    const double t = 6.283185307179586 * k / 100;
    const Eigen::Vector2d u(std::cos(t), std::sin(t));
    const Eigen::Vector2d p = r.x_m + std::sqrt(dchi2) * es.operatorSqrt() * u;
    f << p(0) << " " << p(1) << "\n";
  }
  f << "\n\n";
}

void pairs_csv(const Setup& s, const std::string& dir) {
  std::mt19937_64 rng(s.seed + 1);
  const PairHypothesis opp{0, 1, BoomMode::Severed, BoomMode::Severed},
      adj{0, 2, BoomMode::Severed, BoomMode::Severed};
  const double xi = 30.0, xj = 40.0;
  TwoBoomOptions o;
  o.sigma_rad = s.sigma;
  o.fuel = s.fuel;
  o.fuel_sigma = s.fuel_sigma;
  auto observe = [&](const PairHypothesis& h, bool seq) {
    State st = intact_state(s.sc, s.fuel);
    TwoBoomObservation obs;
    obs.before = noisy_mpa(solve(s.sc, st).mpa, rng, s.sigma);
    st.booms[h.first].fraction = xi / s.sc.booms[h.first].parts.length();
    if (seq) obs.after.push_back(noisy_mpa(solve(s.sc, st).mpa, rng, s.sigma));
    st.booms[h.second].fraction = xj / s.sc.booms[h.second].parts.length();
    obs.after.push_back(noisy_mpa(solve(s.sc, st).mpa, rng, s.sigma));
    return obs;
  };
  const TwoBoomObservation o1 = observe(opp, false), o2 = observe(opp, true),
                           o3 = observe(adj, false);
  const PairResult r1 = locate_pair(s.sc, o1, o, opp), r2 = locate_pair(s.sc, o2, o, opp),
                   r3 = locate_pair(s.sc, o3, o, adj);
  {  // the likelihood map of the opposite pair, one observation
    const PairLikelihood like(s.sc, o1, o, opp);
    std::ofstream f(dir + "/locate_pairs_map.csv");
    f << "# x1_m x2_m d_neg2ll (booms 1+2 severed, one observation), clipped at 40\n";
    const int n = 90;
    const double L1 = like.length(0), L2 = like.length(1);
    for (int a = 0; a <= n; a++) {
      for (int b = 0; b <= n; b++) {
        const double x1 = L1 * a / n, x2 = L2 * b / n;
        f << x1 << " " << x2 << " " << std::min(40.0, like.neg2ll(x1, x2) - r1.neg2ll_min) << "\n";
      }
      f << "\n";
    }
  }
  std::ofstream f(dir + "/locate_pairs.csv");
  f << "# blocks: 0 consistent curve (opposite, one obs); 1 truth; 2 ML + ellipse (opposite, "
       "sequence);"
       " 3 ML + ellipse (adjacent booms 1+3, one obs)\n";
  for (const auto& c : r1.curve) f << c.xi << " " << c.xj << "\n";
  f << "\n\n" << xi << " " << xj << "\n\n\n";
  ellipse(f, r2, o.dchi2);
  ellipse(f, r3, o.dchi2);
  std::printf(
      "pairs: opposite one obs: identifiable %d, %zu curve samples; sequence: (%.3f, %.3f) +- "
      "(%.3f, %.3f) m;"
      " adjacent: (%.3f, %.3f) +- (%.3f, %.3f) m\n",
      r1.identifiable, r1.curve.size(), r2.x_m(0), r2.x_m(1), r2.sigma_m(0), r2.sigma_m(1),
      r3.x_m(0), r3.x_m(1), r3.sigma_m(0), r3.sigma_m(1));
}

void script(const std::string& d, bool have_mc) {
  std::ofstream g(d + "/locate.gp");
  g << "set terminal pngcairo size 1400,460 font 'Sans,10'\nset datafile commentschars '#'\nset "
       "grid\n"
    << "set output '" << d << "/locate_likelihood.png'\n"
    << "set multiplot layout 1,3 title 'Likelihood of the break location, boom 1 severed (truth: "
       "full model, one noise "
       "draw; fuel sigma 0.01; solid: severed, dashed: undeployed hypothesis)'\n"
    << "set ylabel '{/Symbol D}(-2 ln L)'\nset yrange [0:40]\nset key top right\n"
    << "f = '" << d << "/locate_likelihood.csv'\n"
    << "set title 'main wire'\nset xlabel 'break location X (m)'\n"
    << "plot for [i=0:2] f index i using 1:2 with lines lw 2 lc i+1 title sprintf('X_{true} = %s "
       "m', "
       "word('2 20 45', i+1)), for [i=0:2] f index i using 1:3 with lines dt 2 lw 1 lc i+1 "
       "notitle, "
       "9 with lines lc rgb 'black' dt 3 title '3-sigma level'\n"
    << "set title 'preamplifier'\nset xrange [56.95:57.12]\nset xlabel 'X (m)'\n"
    << "plot f index 3 using 1:2 with lines lw 2 lc 4 title 'X_{true} = 57.03 m', f index 3 using "
       "1:3 with lines "
       "dt 2 lw 1 lc 4 notitle, 9 with lines lc rgb 'black' dt 3 notitle\n"
    << "set title 'thin wire and sphere'\nset xrange [57.0:58.92]\n"
    << "plot for [i=4:5] f index i using 1:2 with lines lw 2 lc i+1 title sprintf('X_{true} = %s "
       "m', "
       "word('58.0 58.86', i-3)), for [i=4:5] f index i using 1:3 with lines dt 2 lw 1 lc i+1 "
       "notitle, "
       "9 with lines lc rgb 'black' dt 3 notitle\n"
    << "unset multiplot\nunset xrange\nunset yrange\nunset title\n"
    << "set terminal pngcairo size 860,500 font 'Sans,10'\nset output '" << d
    << "/locate_width.png'\n"
    << "set logscale y\nset xlabel 'break location X (m)'\nset ylabel '3-sigma interval full width "
       "(m)'\n"
    << "set title 'Break-location interval vs the Cramer-Rao bound (boom 1 severed, fill "
       "0.3)'\nset key top right\n"
    << "$paper << EOD\n1 6\n29.45 0.5\n56 0.25\nEOD\n"
    << "plot '" << d
    << "/locate_width.csv' using 1:2 with lines lw 2 title 'likelihood set (noise-free shift)', "
    << "'' using 1:3 with lines dt 2 lw 2 title 'Cramer-Rao 3{/Symbol s}, fuel {/Symbol s} 0.01', "
    << "'' using 1:4 with lines dt 3 lw 2 title 'Cramer-Rao 3{/Symbol s}, fuel known', "
    << "$paper using 1:2 with points pt 7 ps 1.5 title 'paper, Eq. 35 (6 m / 50 cm / 20-30 cm)'";
  if (have_mc)
    g << ", '" << d
      << "/locate_width_mc.csv' using 1:2 with points pt 5 ps 1.2 title 'validate-locate median "
         "width, all booms and modes (8 m bins)', "
      << "'' using 1:3 with points pt 4 ps 1.8 title 'validate-locate median Cramer-Rao 3{/Symbol "
         "s} with fuel, same "
         "trials'";
  g << "\nunset logscale y\n"
    << "set terminal pngcairo size 1100,400 font 'Sans,10'\nset output '" << d
    << "/locate_mode.png'\n"
    << "set multiplot layout 1,2 title 'Can the mode be told? P(true mode | boom 1) for a "
       "noise-free shift "
       "(0.5: the modes predict the same shift)'\nset yrange [0:1.05]\nset ylabel 'P(true mode | "
       "boom)'\n"
    << "set key bottom right\nset title 'main wire'\nset xrange [0:57]\nset xlabel 'break location "
       "X (m)'\n"
    << "plot '" << d
    << "/locate_mode.csv' index 0 using 1:2 with lines lw 2 title 'severed', '' index 1 using 1:2 "
       "with lines lw 2 title 'undeployed'\n"
    << "set title 'preamplifier, thin wire, sphere'\nset xrange [56.9:58.92]\n"
    << "plot '" << d
    << "/locate_mode.csv' index 0 using 1:2 with lines lw 2 title 'severed', '' index 1 using 1:2 "
       "with lines lw 2 title 'undeployed'\nunset multiplot\nunset xrange\nunset yrange\nunset "
       "title\n"
    << "set terminal pngcairo size 1100,460 font 'Sans,10'\nset output '" << d
    << "/locate_pairs.png'\n"
    << "set multiplot layout 1,2 title 'Two booms at once: X_1 = 30 m, X_2 = 40 m'\n"
    << "set title 'opposite booms 1+2, one observation: {/Symbol D}(-2 ln L)'\nset xlabel 'X_1 "
       "(m)'\n"
    << "set key bottom right box opaque\nset ylabel 'X_2 (m)'\nset xrange [0:59]\nset yrange "
       "[0:59]\nset cbrange [0:40]\nset size ratio -1\n"
    << "set palette defined (0 '#08306b', 11.83 '#6baed6', 11.84 '#f7fbff', 40 '#ffffff')\n"
    << "plot '" << d << "/locate_pairs_map.csv' using 1:2:3 with image notitle, "
    << "'" << d
    << "/locate_pairs.csv' index 0 using 1:2 with points pt 7 ps 0.5 lc rgb 'orange' title "
       "'consistent "
       "curve (samples)', '' index 1 using 1:2 with points pt 3 ps 2 lc rgb 'red' title 'truth'\n"
    << "set title 'resolved: 3-sigma regions (2 dof, Fisher)'\nset xrange [26:34]\nset yrange "
       "[36:44]\n"
    << "plot '" << d
    << "/locate_pairs.csv' index 2 using 1:2 with lines lw 2 title 'booms 1+2, sequence of two', "
    << "'' index 3 using 1:2 with lines lw 2 title 'booms 1+3 (90 deg apart), one observation', "
    << "'' index 1 using 1:2 with points pt 3 ps 2 lc rgb 'red' title 'truth'\nunset multiplot\n";
}

}  // namespace

void add_locate_plots(CLI::App& app) {
  auto* sub = app.add_subcommand("locate-plots",
                                 "Figures of locate: likelihood over X, widths vs CRB, two booms");
  auto dir = std::make_shared<std::string>("docs/plots");
  auto tables = std::make_shared<std::vector<std::string>>();
  sub->add_option("--dir", *dir, "output directory")->capture_default_str();
  sub->add_option("--table", *tables, "tables (default: the data directory's, BOOMTAB_DATA)");
  sub->callback([dir, tables] {
    Loaded L;
    const Setup s;
    load(L, tables->empty() ? default_table_paths("locate-plots") : *tables);
    likelihood_csv(s, L, *dir + "/locate_likelihood.csv");
    width_csv(s, L, *dir + "/locate_width.csv");
    mode_csv(s, L, *dir + "/locate_mode.csv");
    pairs_csv(s, *dir);
    const bool mc = std::ifstream(*dir + "/locate_width_mc.csv").good();
    script(*dir, mc);
    io::run_gnuplot("locate-plots", *dir + "/locate.gp");
    std::printf(
        "wrote %s/locate_likelihood.png, %s/locate_width.png, %s/locate_mode.png, "
        "%s/locate_pairs.png%s\n",
        dir->c_str(), dir->c_str(), dir->c_str(), dir->c_str(),
        mc ? "" : " (no locate_width_mc.csv: run make validate-locate first)");
  });
}

}  // namespace boomtab::cli
