// Residual plots of a diagnosis: gnuplot (pngcairo) fed from data files
// written next to the PNGs, so the figures can be redrawn by hand.
#include <filesystem>
#include <fstream>

#include "diagnose/diagnose.hpp"
#include "io/gnuplot.hpp"

namespace boomtab::diag {

std::vector<std::string> write_plots(const Spacecraft& sc, const ObsSet& obs, const Diagnosis& d,
                                     const std::string& dir) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  const std::string dat = dir + "/diagnosis_residuals.dat";
  {
    std::ofstream f(dat);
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
      f << r.id << " " << r.state.fuel << " " << boom << " " << x << " " << d.before_deg[i] << " "
        << d.after_deg[i] << "\n";
    }
  }
  std::string model = d.verdict;
  for (const auto& a : d.added) model += " + " + a;
  const std::string png_fuel = dir + "/diagnosis_vs_fuel.png",
                    png_break = dir + "/diagnosis_vs_break.png";
  const std::string gp = dir + "/diagnosis_plots.gp";
  {
    std::ofstream g(gp);
    g << "set terminal pngcairo size 900,560 font 'sans,10' noenhanced\n"
      << "set grid\nset key top left\nset ylabel 'residual angle (deg)'\n"
      << "floor = " << d.noise_floor_deg * std::sqrt(2.0) << "\n"
      << "set output '" << png_fuel << "'\n"
      << "set title 'MPA residual vs fuel fraction: nominal vs nominal + " << model
      << " (held-out)'\n"
      << "set xlabel 'fuel fill fraction'\n"
      << "plot '" << dat
      << "' u 2:5 w p pt 7 ps 0.8 t 'before (nominal)', '' u 2:6 w p pt 5 ps 0.8 t 'after', "
      << "floor w l dt 2 lc rgb 'gray' t 'noise floor sigma*sqrt(2)'\n"
      << "set output '" << png_break << "'\n"
      << "set title 'MPA residual vs break location (broken rows): before and after " << model
      << "'\n"
      << "set xlabel 'break location along the boom (m from the attachment)'\n"
      << "plot '" << dat
      << "' u ($3>0?$4:1/0):5 w p pt 7 ps 0.8 t 'before (nominal)', '' u ($3>0?$4:1/0):6 w p pt 5 "
         "ps 0.8 t 'after', "
      << "floor w l dt 2 lc rgb 'gray' t 'noise floor'\n";
  }
  io::run_gnuplot("diagnose", gp);
  return {png_fuel, png_break};
}

}  // namespace boomtab::diag
