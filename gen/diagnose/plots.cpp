// Plots of a diagnosis (gnuplot, pngcairo), fed from data files written
// next to the PNGs so the figures can be redrawn by hand:
//   diagnosis_directions.png  residual directions before / after (which effect)
//   diagnosis_candidates.png  the candidates: -dBIC and held-out shrink, confused groups
//   diagnosis_vs_fuel_time.png residual size against fuel and time, log scale
//   diagnosis_vs_break.png    residual size against break location, per boom, with
//                             the boom's part boundaries
// gnuplot runs in the plot directory and the script names its files
// relative to it (io/gnuplot.hpp), so the directory's name never enters the
// script; each PNG is renamed into place only when gnuplot succeeds.
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "diagnose/diagnose.hpp"
#include "diagnose/plots.hpp"
#include "diagnose/regimes.hpp"
#include "io/files.hpp"
#include "io/gnuplot.hpp"

namespace boomtab::diag {

namespace {

struct Ctx {
  std::string stem;  // file prefix, relative to the plot directory
  const Spacecraft& sc;
  const ObsSet& obs;
  const Diagnosis& d;
  double floor_mdeg;
  std::string model;
};

bool broken(const ObsState& s) {
  return std::any_of(s.f.begin(), s.f.end(), [](double f) { return f < 1; });
}

std::string rows_dat(const Ctx& c) {
  std::ostringstream f;
  f.precision(10);
  f << "# fuel time_days broken before_x before_y before_mag after_x after_y after_mag (mdeg; "
       "after: held-out, final model)\n";
  const double t0 = c.obs.rows.empty() ? 0 : c.obs.rows.front().t;
  for (size_t i = 0; i < c.d.rows.size(); ++i) {
    const RowResult& r = c.d.rows[i];
    const ObsRow& o = c.obs.rows[i];
    const double t = o.time.empty() ? NAN : (c.obs.time_iso ? (o.t - t0) / 86400 : o.t);
    f << r.fuel << " " << t << " " << broken(o.state) << " " << 1e3 * r.before_deg.x() << " "
      << 1e3 * r.before_deg.y() << " " << 1e3 * r.before_deg.norm() << " " << 1e3 * r.after_deg.x()
      << " " << 1e3 * r.after_deg.y() << " " << 1e3 * r.after_deg.norm() << "\n";
  }
  return f.str();
}

// A square window centred on the origin (where noise alone puts the
// residuals) holding every row and the noise circle: a narrow cloud no
// longer squeezes its panel into a strip with crowded tics.
std::string square_range(const Ctx& c, bool after) {
  double r = 1.15 * 2 * c.floor_mdeg / std::sqrt(2.0);
  for (const RowResult& row : c.d.rows) {
    const auto& v = after ? row.after_deg : row.before_deg;
    r = std::max({r, 1.1e3 * std::fabs(v.x()), 1.1e3 * std::fabs(v.y())});
  }
  std::ostringstream g;
  g << "set xrange [" << -r << ":" << r << "]\nset yrange [" << -r << ":" << r << "]\n";
  return g.str();
}

std::string directions_gp(const Ctx& c, const std::string& dat) {
  std::ostringstream g;
  g << "reset\nset terminal pngcairo size 1100,560 font 'sans,10' noenhanced\n"
    << io::gnuplot_set_output(c.stem + "_directions.png")
    << "set multiplot layout 1,2 title 'MPA residual directions in the tangent plane (mdeg), "
       "colour: fuel fraction; circle: 2 sigma of noise'\n"
    << "set size ratio -1\nset grid\nset xlabel 'along X (mdeg)'\nset ylabel 'along Y (mdeg)'\n"
    << "set palette rgb 33,13,10\nset cbrange [0:1]\nset cblabel 'fuel'\n"
    << "set object 1 circle at 0,0 size " << 2 * c.floor_mdeg / std::sqrt(2.0)
    << " fc rgb 'gray' lw 1.5 dt 2\nset key top left\n"
    << "set title 'before: nominal model'\n"
    << square_range(c, false) << "plot " << q(dat)
    << " u ($3==0?$4:1/0):5:1 w p pt 7 ps 1 lc palette t 'intact', '' u "
    << "($3==1?$4:1/0):5:1 w p pt 9 ps 1.2 lc palette t 'broken'\n"
    << "set title " << q("after: " + c.model + " (held-out)") << "\n"
    << square_range(c, true) << "plot " << q(dat)
    << " u ($3==0?$7:1/0):8:1 w p pt 7 ps 1 lc palette t 'intact', '' u "
    << "($3==1?$7:1/0):8:1 w p pt 9 ps 1.2 lc palette t 'broken'\n"
    << "unset multiplot\nunset object 1\nset autoscale x\nset autoscale y\n";
  return g.str();
}

std::string size_plot(const std::string& dat, int xcol) {
  std::ostringstream g;
  const std::string x = "$" + std::to_string(xcol);
  g << "plot " << q(dat) << " u ($3==0?" << x << ":1/0):6 w p pt 6 ps 1 lc rgb '#d62728' t "
    << "'before, intact', '' u ($3==1?" << x << ":1/0):6 w p pt 8 ps 1.1 lc rgb '#d62728' t "
    << "'before, broken', '' u ($3==0?" << x << ":1/0):9 w p pt 7 ps 0.9 lc rgb '#1f77b4' t "
    << "'after, intact', '' u ($3==1?" << x << ":1/0):9 w p pt 9 ps 1 lc rgb '#1f77b4' t "
    << "'after, broken', floor w l dt 2 lc rgb 'gray40' t 'noise alone: sigma sqrt(2)'\n";
  return g.str();
}

std::string fuel_time_gp(const Ctx& c, const std::string& dat) {
  double lo = c.floor_mdeg, hi = c.floor_mdeg;
  for (const RowResult& r : c.d.rows)
    for (double v : {1e3 * r.before_deg.norm(), 1e3 * r.after_deg.norm()})
      if (v > 0) lo = std::min(lo, v), hi = std::max(hi, v);
  lo /= 1.5;
  hi *= 1.5;
  std::ostringstream g;
  const bool timed = c.d.gap.time.has_time;
  g << "reset\nset terminal pngcairo size " << (timed ? 1200 : 700)
    << ",560 font 'sans,10' noenhanced\n"
    << io::gnuplot_set_output(c.stem + "_vs_fuel_time.png") << "set multiplot layout 1,"
    << (timed ? 2 : 1) << " title "
    << q("MPA residual size, before (nominal) and after (" + c.model + ", held-out)") << "\n"
    << "set grid\nset logscale y\nset format y '%g'\nset ylabel 'residual angle (mdeg)'\n"
    << "set yrange [" << lo << ":" << hi << "]\n"
    << ticks_125(lo, hi) << "set key below horizontal\nset bmargin 7\nfloor = " << c.floor_mdeg
    << "\n"
    << "set xlabel 'fuel fill fraction'\nset title 'against fuel'\n"
    << size_plot(dat, 1);
  if (timed)
    g << "set xlabel "
      << q(c.obs.time_iso ? "days since the first observation" : "time (units of the file)")
      << "\nset title 'against time'\n"
      << size_plot(dat, 2);
  g << "unset multiplot\nunset logscale y\n";
  return g.str();
}

}  // namespace

std::vector<std::string> write_plots(const Spacecraft& sc, const ObsSet& obs, const Diagnosis& d,
                                     const std::string& dir, const std::string& prefix) {
  io::make_directories(dir);
  std::string model;
  for (const auto& m : d.verdict.members) model += (model.empty() ? "" : " + ") + m.name;
  if (model.empty()) model = "none";
  const std::string& stem = prefix;  // file names relative to dir, where gnuplot runs
  const Ctx c{stem, sc, obs, d, 1e3 * d.noise_floor_deg * std::sqrt(2.0), model};
  const std::string dat = stem + "_rows.dat";
  io::write_file_atomic(dir + "/" + dat, rows_dat(c));
  std::string gp = directions_gp(c, dat) + fuel_time_gp(c, dat);
  plots_candidates(dir, stem, d, gp);
  plots_breaks(dir, stem, sc, obs, d, c.floor_mdeg, model, gp);
  io::write_file_atomic(dir + "/" + stem + "_plots.gp", io::kGnuplotPrologue + gp);
  const std::vector<std::string> pngs = {stem + "_directions.png", stem + "_candidates.png",
                                         stem + "_vs_fuel_time.png", stem + "_vs_break.png"};
  io::run_gnuplot("diagnose", dir, stem + "_plots.gp", pngs);
  std::vector<std::string> paths;
  for (const std::string& p : pngs) paths.push_back(dir + "/" + p);
  return paths;
}

// The candidates, best BIC first from the top: -dBIC on a log axis (an
// effect no better than the nominal model sits at 1, in grey) and the
// held-out shrink; effects confused with each other share a colour.
std::string plots_candidates(const std::string& dir, const std::string& stem, const Diagnosis& d,
                             std::string& gp) {
  std::map<std::string, int> group;
  int groups = 0;
  for (const auto& e : d.effects) {
    if (e.confused_with.empty() || group.count(e.name)) continue;
    ++groups;
    group[e.name] = groups;
    for (const auto& o : e.confused_with) group[o] = groups;
  }
  std::ostringstream f;
  f << "# y name neg_dbic(clipped at 1) better shrink_pct group beats_noise dbic\n";
  const int n = int(d.effects.size());
  double nd_max = 10;  // the x range leaves room for the dBIC label right of the longest bar
  for (int i = 0; i < n; ++i) {
    const EffectScore& e = d.effects[i];
    const double nd = e.ok ? -e.delta_bic : 0;
    nd_max = std::max(nd_max, nd);
    std::string label =
        e.name + (e.beats_noise ? " *" : "") + (e.name == d.verdict.effect ? " (verdict)" : "");
    f << n - i << " \"" << label << "\" " << std::max(1.0, nd) << " " << (nd > 1) << " "
      << (e.ok ? 100 * e.shrink : 0) << " " << (group.count(e.name) ? group[e.name] : 0) << " "
      << e.beats_noise << " " << (e.ok ? e.delta_bic : 0) << "\n";
  }
  const std::string dat = stem + "_candidates.dat";  // relative: gnuplot runs in dir
  io::write_file_atomic(dir + "/" + dat, f.str());
  std::ostringstream g;
  g << "reset\nset terminal pngcairo size 1100,520 font 'sans,10' noenhanced\n"
    << io::gnuplot_set_output(stem + "_candidates.png")
    << "set multiplot layout 1,2 title 'Each effect alone on the nominal model (* beats noise; "
       "a shared colour: confused with each other)'\n"
    << "set grid x\nset yrange [0.3:" << n + 0.7 << "]\nset ytics 1 scale 0\nunset key\n"
    << "set style fill solid 0.8 border -1\n"
    << "set palette defined (0 'gray70', 1 '#1f77b4', 2 '#d62728', 3 '#2ca02c', 4 '#9467bd', 5 "
       "'#ff7f0e')\nset cbrange [0:5]\nunset colorbox\n"
    << "set logscale x\nset xlabel '-dBIC against the nominal model (log; 10: decisive)'\n"
    << "set arrow 1 from 10, graph 0 to 10, graph 1 nohead dt 2 lc rgb 'gray30'\n"
    << "set xrange [1:" << std::pow(10, std::ceil(std::log10(nd_max * 6))) << "]\n"
    << "set title 'in-sample evidence'\n"
    << "plot " << q(dat) << " u (sqrt($3)):1:(1):3:($1-0.35):($1+0.35):($4>0.5?$6:0):ytic(2) w "
    << "boxxyerror lc palette, '' u ($3*1.25):1:(sprintf('dBIC %+.0f', $8)) w labels left "
    << "font ',8'\n"
    << "unset arrow 1\nunset logscale x\nset xlabel 'held-out RMS shrink (%)'\n"
    << "set xrange [-100:100]\nset title 'held-out rows (a bar cut at -100: its value "
       "written)'\nset format y ''\n"
    << "plot " << q(dat) << " u ($5/2):1:(0):($5<-100?-100:$5):($1-0.35):($1+0.35):6 w "
    << "boxxyerror lc palette, '' u ($5<-100?-97:1/0):1:(sprintf('%.0f %%', $5)) w labels left "
    << "font ',8'\n"
    << "unset multiplot\nset format y '%g'\nset autoscale x\nset autoscale y\nset ytics autofreq\n";
  gp += g.str();
  return dat;
}

}  // namespace boomtab::diag
