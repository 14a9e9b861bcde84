// boomtab plots: the paper's Figure 3 (boom mass and CM vs break location)
// and Figure 7 (PHI and dPHI/dX vs break location) as PNG via gnuplot, for
// one boom of any spacecraft (default: the shipped one, boom 1, fill 0.3).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "io/files.hpp"
#include "io/gnuplot.hpp"
#include "model/sweep.hpp"

namespace boomtab::cli {
namespace {

struct PlotArgs {
  std::string dir = "docs/plots", spacecraft;
  int boom = 1;
  double fuel = 0.3, sigma_deg = 0.001;
};

// Returns the steepest dPHI/dX on the boom's first part (the main wire),
// deg/m, for the slope plot's range: the hardware's spikes are far steeper.
double write_data(const Spacecraft& sc, const PlotArgs& a, io::AtomicFiles& files,
                  const OutputDir& out) {
  const BoomParts& bp = sc.booms[a.boom - 1].parts;
  const double L = bp.length();
  std::ostringstream f3, f7;
  f3.precision(10);
  f7.precision(10);
  f3 << "# x_m mass_kg cm_m (" << sc.name << " boom " << a.boom << " severed, continuous model)\n";
  for (int i = 0; i <= 4000; ++i) {
    const double x = L * i / 4000.0;
    const BoomMass m = bp.kept(x);
    f3 << x << " " << m.mass << " " << m.cm << "\n";
  }
  f7 << "# x_m Phi_deg dPhi_dx_deg_per_m dx_3sigma_m (" << sc.name << " boom " << a.boom
     << " severed, fill " << a.fuel << ", MPA 1-sigma " << a.sigma_deg << " deg)\n";
  double steepest = 0;
  for (const SweepRow& r : sweep_boom(sc, a.boom - 1, a.fuel, 600, 3 * a.sigma_deg)) {
    f7 << r.x_m << " " << r.Phi_deg << " " << r.dPhi_dx_deg_per_m << " " << r.dx_3sigma_m << "\n";
    if (r.x_m < bp.part_start(1)) steepest = std::min(steepest, r.dPhi_dx_deg_per_m);
  }
  files.add(out.file("fig3.csv"), f3.str());
  files.add(out.file("fig7.csv"), f7.str());
  return steepest;
}

// File names relative to the plot directory (gnuplot runs there); titles
// quoted for gnuplot, since the spacecraft name is the user's.
std::string script(const Spacecraft& sc, const PlotArgs& a, double steepest) {
  char what[256];
  std::snprintf(what, sizeof what, "%s boom %d", sc.name.c_str(), a.boom);
  char fill[160];
  std::snprintf(fill, sizeof fill, ", fill %.2f", a.fuel);
  char sig[160];
  std::snprintf(sig, sizeof sig, ", MPA 1-sigma %g deg per axis", a.sigma_deg);
  using io::gnuplot_quote;
  std::ostringstream g;
  g << io::kGnuplotPrologue << "set terminal pngcairo size 1000,420 font 'Sans,10'\n"
    << "set datafile commentschars '#'\nset grid\nset key off\n"
    << io::gnuplot_set_output("fig3_boom_mass_cm.png") << "set multiplot layout 1,2 title "
    << gnuplot_quote("Figure 3: kept boom mass and boom CM vs break location (" +
                     std::string(what) + ")")
    << "\nset xlabel 'break location X from attachment (m)'\nset ylabel 'boom mass (kg)'\n"
    << "plot 'fig3.csv' using 1:2 with lines lw 2\n"
    << "set ylabel 'boom CM from attachment (m)'\n"
    << "plot 'fig3.csv' using 1:3 with lines lw 2\nunset multiplot\n"
    << io::gnuplot_set_output("fig7_mpa_change.png") << "set multiplot layout 1,2 title "
    << gnuplot_quote("Figure 7: net MPA change and its slope vs break location (" +
                     std::string(what) + fill + ")")
    << "\nset ylabel 'MPA change {/Symbol F} (deg)'\n"
    << "plot 'fig7.csv' using 1:2 with lines lw 2\n"
    << "set ylabel 'd{/Symbol F}/dX (deg/m)'\n"
    << "set yrange [" << 3 * steepest << ":0]\n"
    << "set label 1 'scale of the main wire: the hardware beyond runs off it' at graph 0.03, "
       "graph 0.06\n"
    << "plot 'fig7.csv' using 1:3 with lines lw 2\nunset multiplot\nunset yrange\nunset label 1\n"
    << "set terminal pngcairo size 700,420 font 'Sans,10'\n"
    << io::gnuplot_set_output("fig7_dx_3sigma.png") << "set logscale y\n"
    << "set title "
    << gnuplot_quote("Eq. 35 break-location 3-sigma (" + std::string(what) + fill + sig + ")")
    << "\nset ylabel '3-sigma {/Symbol D}X (m)'\n"
    << "plot 'fig7.csv' using 1:4 with lines lw 2\n";
  return g.str();
}

}  // namespace

void add_plots(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "plots", "Draw Figures 3 and 7 of the paper as PNG (gnuplot), for one boom of a spacecraft");
  auto a = std::make_shared<PlotArgs>();
  sub->add_option("--dir", a->dir, "Output directory (created if missing)")
      ->capture_default_str()
      ->check(non_empty());
  sub->add_option("--spacecraft", a->spacecraft,
                  "Spacecraft description (default: the shipped one)")
      ->check(non_empty());
  sub->add_option("--boom", a->boom, "Boom (1-based)")
      ->capture_default_str()
      ->check(integer_in(1, 1000000));
  sub->add_option("--fuel", a->fuel, "Fuel fill fraction (Figure 7)")
      ->capture_default_str()
      ->check(fraction());
  sub->add_option("--sigma-deg", a->sigma_deg,
                  "MPA 1-sigma per transverse axis per observation, deg (Eq. 35)")
      ->capture_default_str()
      ->check(positive());
  sub->callback([a] {
    const Spacecraft sc =
        a->spacecraft.empty() ? default_spacecraft() : load_spacecraft(a->spacecraft);
    if (a->boom < 1 || a->boom > static_cast<int>(sc.booms.size()))
      throw InputError("--boom: " + std::to_string(a->boom) + " is not a boom 1.." +
                       std::to_string(sc.booms.size()));
    if (!(a->fuel >= 0 && a->fuel <= 1)) throw InputError("--fuel: must be in [0, 1]");
    const OutputDir out("plots", a->dir);
    io::AtomicFiles files;
    const double steepest = write_data(sc, *a, files, out);
    files.add(out.file("figs.gp"), script(sc, *a, steepest));
    files.commit();
    io::run_gnuplot("plots", out.path(), "figs.gp",
                    {"fig3_boom_mass_cm.png", "fig7_mpa_change.png", "fig7_dx_3sigma.png"});
    const char* d = out.path().c_str();
    std::printf("wrote %s/fig3_boom_mass_cm.png, %s/fig7_mpa_change.png, %s/fig7_dx_3sigma.png\n",
                d, d, d);
  });
}

}  // namespace boomtab::cli
