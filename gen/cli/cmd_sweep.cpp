// boomtab sweep: the paper's Figure 7 as CSV.  --sigma-deg S is, as
// everywhere in boomtab, the MPA 1-sigma per transverse axis per
// observation; the Eq. 35 width uses Delta PHI = 2 x 3 S (the paper's 0.006
// deg for S = 0.001 deg).
#include <cstdio>

#include "cli/common.hpp"
#include "cli/commands.hpp"
#include "model/sweep.hpp"

namespace boomtab::cli {

void add_sweep(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "sweep", "PHI, dPHI/dX and the Eq. 35 uncertainty along one boom (Figure 7), CSV");
  auto sc_path = std::make_shared<std::string>();
  auto boom = std::make_shared<int>(1);
  auto fuel = std::make_shared<double>(0.3);
  auto n = std::make_shared<int>(200);
  auto sigma = std::make_shared<double>(0.001);
  auto undeployed = std::make_shared<bool>(false);
  sub->add_option("--spacecraft", *sc_path, "Spacecraft description (default: the shipped one)")
      ->check(non_empty());
  sub->add_option("--boom", *boom, "Boom (1-based)")->required()->check(integer_in(1, 1000000));
  sub->add_option("--fuel", *fuel, "Fuel fill fraction")->required()->check(fraction());
  sub->add_option("--n", *n, "Number of break locations (evenly over the boom)")
      ->capture_default_str()
      ->check(integer_in(2, 100000));
  sub->add_option("--sigma-deg", *sigma,
                  "MPA 1-sigma per transverse axis per observation, deg (Delta PHI = 2 x 3 S)")
      ->capture_default_str()
      ->check(positive());
  sub->add_flag("--undeployed", *undeployed, "The boom failed to deploy instead of being severed");
  sub->callback([=] {
    const Spacecraft sc = sc_path->empty() ? default_spacecraft() : load_spacecraft(*sc_path);
    if (*boom > static_cast<int>(sc.booms.size()))
      throw InputError("--boom: boom " + std::to_string(*boom) + " does not exist (1.." +
                       std::to_string(sc.booms.size()) + ")");
    const auto rows = sweep_boom(sc, *boom - 1, *fuel, *n, 3 * *sigma,
                                 *undeployed ? BoomMode::Undeployed : BoomMode::Severed);
    std::printf("x_m,f_b,phi1_deg,phi2_deg,Phi_deg,dPhi_dx_deg_per_m,dx_3sigma_m\n");
    for (const auto& r : rows)
      std::printf("%.6f,%.8f,%.8f,%.8f,%.8f,%.8g,%.6g\n", r.x_m, r.f_b, r.phi1_deg, r.phi2_deg,
                  r.Phi_deg, r.dPhi_dx_deg_per_m, r.dx_3sigma_m);
  });
}

}  // namespace boomtab::cli
