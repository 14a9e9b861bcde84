// Residual plots of a diagnosis: gnuplot (pngcairo) fed from data files
// written next to the PNGs, so the figures can be redrawn by hand.
#include <cmath>
#include <sstream>

#include "diagnose/diagnose.hpp"
#include "io/files.hpp"
#include "io/gnuplot.hpp"

namespace boomtab::diag {

std::vector<std::string> write_plots(const Spacecraft& sc, const ObsSet& obs, const Diagnosis& d,
                                     const std::string& dir) {
  io::make_directories(dir);
  // Names relative to `dir`: gnuplot runs there (io/gnuplot.hpp).
  const std::string dat = "diagnosis_residuals.dat", gp = "diagnosis_plots.gp",
                    png_fuel = "diagnosis_vs_fuel.png", png_break = "diagnosis_vs_break.png";
  std::ostringstream f;
  f << "# id fuel_fraction boom break_m before_deg after_deg (after: held-out, final model)\n";
  for (size_t i = 0; i < obs.rows.size(); ++i) {
    const ObsRow& r = obs.rows[i];
    int boom = 0;
    double x = -1;
    for (size_t b = 0; b < r.state.f.size(); ++b)
      if (r.state.f[b] < 1) {
        boom = (int)b + 1;
        x = r.state.f[b] * sc.booms[b].parts.length();
        break;
      }
    std::string id = r.id;  // one whitespace-separated column, whatever the label holds
    for (char& c : id)
      if (static_cast<unsigned char>(c) <= ' ' || c == '#' || c == '"' || c == 0x7f) c = '_';
    f << id << " " << r.state.fuel << " " << boom << " " << x << " " << d.before_deg[i] << " "
      << d.after_deg[i] << "\n";
  }
  std::string model = d.verdict;
  for (const auto& a : d.added) model += " + " + a;
  std::ostringstream g;
  g << io::kGnuplotPrologue << "set terminal pngcairo size 900,560 font 'sans,10' noenhanced\n"
    << "set grid\nset key top left\nset ylabel 'residual angle (deg)'\n"
    << "floor = " << d.noise_floor_deg * std::sqrt(2.0) << "\n"
    << io::gnuplot_set_output(png_fuel) << "set title "
    << io::gnuplot_quote("MPA residual vs fuel fraction: nominal vs nominal + " + model +
                         " (held-out)")
    << "\nset xlabel 'fuel fill fraction'\n"
    << "plot " << io::gnuplot_quote(dat)
    << " u 2:5 w p pt 7 ps 0.8 t 'before (nominal)', '' u 2:6 w p pt 5 ps 0.8 t 'after', "
    << "floor w l dt 2 lc rgb 'gray' t 'noise floor sigma*sqrt(2)'\n"
    << io::gnuplot_set_output(png_break) << "set title "
    << io::gnuplot_quote("MPA residual vs break location (broken rows): before and after " + model)
    << "\nset xlabel 'break location along the boom (m from the attachment)'\n"
    << "plot " << io::gnuplot_quote(dat)
    << " u ($3>0?$4:1/0):5 w p pt 7 ps 0.8 t 'before (nominal)', '' u ($3>0?$4:1/0):6 w p pt 5 "
       "ps 0.8 t 'after', "
    << "floor w l dt 2 lc rgb 'gray' t 'noise floor'\n";
  io::AtomicFiles files;
  files.add(dir + "/" + dat, f.str());
  files.add(dir + "/" + gp, g.str());
  files.commit();
  io::run_gnuplot("diagnose", dir, gp, {png_fuel, png_break});
  return {dir + "/" + png_fuel, dir + "/" + png_break};
}

}  // namespace boomtab::diag
