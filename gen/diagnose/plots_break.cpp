// Residual size against break location, one panel per boom, severed and
// undeployed rows apart, with the boundaries of the boom's own parts drawn.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "diagnose/plots.hpp"
#include "io/files.hpp"
#include "io/gnuplot.hpp"

namespace boomtab::diag {

namespace {

std::string boundaries_gp(const BoomParts& bp) {
  std::ostringstream g;
  for (size_t i = 1; i < bp.parts.size(); ++i) {
    const double x = bp.part_start(i);  // region_name(x): the part that starts here
    // Labels at alternating heights: tip parts can be centimetres apart.
    g << "set arrow from " << x << ", graph 0 to " << x << ", graph 1 nohead dt 3 lc rgb 'gray40'\n"
      << "set label " << q(bp.region_name(x) + " >") << " at " << x << ", graph "
      << 0.97 - 0.07 * ((i - 1) % 3) << " right font ',8' tc rgb 'gray30'\n";
  }
  return g.str();
}

}  // namespace

std::string ticks_125(double lo, double hi) {
  std::string t = "set ytics (";
  bool first = true;
  for (double dec = std::pow(10, std::floor(std::log10(lo))); dec <= hi; dec *= 10)
    for (double m : {1.0, 2.0, 5.0}) {
      const double v = m * dec;
      if (v < lo || v > hi) continue;
      char b[48];
      std::snprintf(b, sizeof b, "%s'%g' %g", first ? "" : ", ", v, v);
      t += b;
      first = false;
    }
  return t + ")\n";
}

std::string q(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("''") : std::string(1, c);
  return o + "'";
}

std::string plots_breaks(const std::string& dir, const std::string& stem, const Spacecraft& sc,
                         const ObsSet& obs, const Diagnosis& d, double floor_mdeg,
                         const std::string& model, std::string& gp) {
  const size_t nb = sc.booms.size();
  std::ostringstream f;
  f.precision(10);
  f << "# one block per boom: break_m undeployed before_mdeg after_mdeg\n";
  double lo = INFINITY, hi = 0;
  for (size_t b = 0; b < nb; ++b) {
    int rows = 0;
    for (size_t i = 0; i < obs.rows.size(); ++i) {
      const ObsState& s = obs.rows[i].state;
      if (!(s.f[b] < 1)) continue;
      const bool und =
          std::find(s.undeployed.begin(), s.undeployed.end(), int(b)) != s.undeployed.end();
      const double a = 1e3 * d.rows[i].before_deg.norm(), c = 1e3 * d.rows[i].after_deg.norm();
      f << s.f[b] * sc.booms[b].parts.length() << " " << und << " " << a << " " << c << "\n";
      lo = std::min({lo, a, c});
      hi = std::max({hi, a, c});
      ++rows;
    }
    if (!rows) f << "nan nan nan nan\n";
    f << "\n\n";
  }
  const std::string dat = stem + "_breaks.dat";  // relative: gnuplot runs in dir
  io::write_file_atomic(dir + "/" + dat, f.str());
  if (!(hi > 0)) lo = hi = floor_mdeg;
  lo = std::max(1e-6, std::min(lo, floor_mdeg) / 2);
  hi = std::max(hi, floor_mdeg) * 10;  // the top decade holds the legend and part labels
  const int cols = nb <= 2 ? int(nb) : nb <= 4 ? 2 : 3;
  const int rows = int((nb + cols - 1) / cols);
  std::ostringstream g;
  g << "reset\nset terminal pngcairo size " << 420 * cols + 100 << "," << 360 * rows + 60
    << " font 'sans,10' noenhanced\n"
    << io::gnuplot_set_output(stem + "_vs_break.png") << "set multiplot layout " << rows << ","
    << cols << " title "
    << q("MPA residual size against break location (before: nominal; after: " + model +
         ", held-out)")
    << "\n"
    << "set grid\nset logscale y\nset format y '%g'\nset yrange [" << lo << ":" << hi << "]\n"
    << ticks_125(lo, hi)
    << "set ylabel 'residual (mdeg)'\nset xlabel 'break location (m from the attachment)'\n"
    << "set key top left font ',8'\n";
  for (size_t b = 0; b < nb; ++b) {
    const BoomParts& bp = sc.booms[b].parts;
    g << "set title 'boom " << b + 1 << "'\nset xrange [0:" << bp.length() * 1.02 << "]\n"
      << boundaries_gp(bp) << "plot " << q(dat) << " index " << b
      << " u ($2==0?$1:1/0):3 w p pt 8 lc rgb '#d62728' t "
      << "'before, severed', '' index " << b << " u ($2==1?$1:1/0):3 w p pt 4 lc rgb '#d62728' t "
      << "'before, undeployed', '' index " << b << " u ($2==0?$1:1/0):4 w p pt 9 lc rgb '#1f77b4' "
      << "t 'after, severed', '' index " << b << " u ($2==1?$1:1/0):4 w p pt 5 lc rgb '#1f77b4' t "
      << "'after, undeployed', " << floor_mdeg << " w l dt 2 lc rgb 'gray40' t 'noise alone'\n"
      << "unset arrow\nunset label\n";
  }
  g << "unset multiplot\n";
  gp += g.str();
  return dat;
}

}  // namespace boomtab::diag
