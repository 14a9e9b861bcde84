// boomtab plots: the paper's Figure 3 (boom mass and CM vs break location)
// and Figure 7 (PHI and dPHI/dX vs break location) as PNG via gnuplot.
#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "io/gnuplot.hpp"
#include "model/sweep.hpp"

namespace boomtab::cli {

void add_plots(CLI::App& app) {
  auto* sub = app.add_subcommand("plots", "Draw Figures 3 and 7 of the paper as PNG (gnuplot)");
  auto dir = std::make_shared<std::string>("docs/plots");
  sub->add_option("--dir", *dir, "Output directory");
  sub->callback([dir] {
    const Spacecraft sc = default_spacecraft();
    const BoomParts& bp = sc.booms[0].parts;
    const double L = bp.length();
    {
      std::ofstream f(*dir + "/fig3.csv");
      f << "# x_m mass_kg cm_m (severed boom, continuous model)\n";
      for (int i = 0; i <= 4000; ++i) {
        const double x = L * i / 4000.0;
        const BoomMass m = bp.kept(x);
        f << x << " " << m.mass << " " << m.cm << "\n";
      }
    }
    {
      std::ofstream f(*dir + "/fig7.csv");
      f << "# x_m Phi_deg dPhi_dx_deg_per_m dx_3sigma_m (boom 1 severed, fill 0.3)\n";
      for (const SweepRow& r : sweep_boom(sc, 0, 0.3, 600, 0.003))
        f << r.x_m << " " << r.Phi_deg << " " << r.dPhi_dx_deg_per_m << " " << r.dx_3sigma_m
          << "\n";
    }
    const std::string d = *dir;
    std::ofstream g(d + "/figs.gp");
    g << "set terminal pngcairo size 1000,420 font 'Sans,10'\n"
      << "set datafile commentschars '#'\nset grid\nset key off\n"
      << "set output '" << d << "/fig3_boom_mass_cm.png'\nset multiplot layout 1,2 title "
      << "'Figure 3: kept boom mass and boom CM vs break location (MMS SDP boom)'\n"
      << "set xlabel 'break location X from attachment (m)'\nset ylabel 'boom mass (kg)'\n"
      << "plot '" << d << "/fig3.csv' using 1:2 with lines lw 2\n"
      << "set ylabel 'boom CM from attachment (m)'\n"
      << "plot '" << d << "/fig3.csv' using 1:3 with lines lw 2\nunset multiplot\n"
      << "set output '" << d << "/fig7_mpa_change.png'\nset multiplot layout 1,2 title "
      << "'Figure 7: net MPA change and its slope vs break location (boom 1, fill 0.3)'\n"
      << "set ylabel 'MPA change {/Symbol F} (deg)'\n"
      << "plot '" << d << "/fig7.csv' using 1:2 with lines lw 2\n"
      << "set ylabel 'd{/Symbol F}/dX (deg/m)'\nset yrange [-0.06:0]\n"
      << "plot '" << d << "/fig7.csv' using 1:3 with lines lw 2\nunset multiplot\nunset yrange\n"
      << "set terminal pngcairo size 700,420 font 'Sans,10'\n"
      << "set output '" << d << "/fig7_dx_3sigma.png'\nset logscale y\n"
      << "set title 'Eq. 35 break-location 3-sigma (MPA 3-sigma 0.003 deg)'\n"
      << "set ylabel '3-sigma {/Symbol D}X (m)'\n"
      << "plot '" << d << "/fig7.csv' using 1:4 with lines lw 2\n";
    g.close();
    io::run_gnuplot("plots", d + "/figs.gp");
    std::printf("wrote %s/fig3_boom_mass_cm.png, %s/fig7_mpa_change.png, %s/fig7_dx_3sigma.png\n",
                d.c_str(), d.c_str(), d.c_str());
  });
}

}  // namespace boomtab::cli
