// boomtab solve: the full model for one state.
#include <cstdio>
#include <nlohmann/json.hpp>

#include "cli/common.hpp"
#include "cli/commands.hpp"

namespace boomtab::cli {

void add_solve(CLI::App& app) {
  auto* sub =
      app.add_subcommand("solve", "Solve the full model (nested fixed point) for one boom state");
  auto o = std::make_shared<StateArgs>();
  auto solver = std::make_shared<std::string>("fast");
  auto json_out = std::make_shared<bool>(false);
  o->add_to(sub, /*require_fuel=*/true);
  sub->add_option("--solver", *solver, "Outer solver: plain | aitken | fast")
      ->check(CLI::IsMember({"plain", "aitken", "fast"}))
      ->capture_default_str();
  sub->add_flag("--json", *json_out, "Print one JSON object");
  sub->callback([o, solver, json_out] {
    const Spacecraft sc = o->spacecraft();
    const State st = o->state(sc);
    SolveOptions opt;
    opt.solver = solver_from_name(*solver);
    const MassProps mp = solve(sc, st, opt);
    const Tilt t = tilt_angles(sc, mp.mpa, o->ref_boom - 1);
    nlohmann::json j = massprops_json(mp, t);
    j["outer_iterations"] = mp.outer_iterations;
    j["inner_iterations"] = mp.inner_iterations;
    j["converged"] = mp.converged;
    j["solver"] = *solver;
    j["error_estimate_mas"] = mp.error_estimate_rad / kMasRad;
    // The paper's inner iteration (cold, from the body CM) at the solution's
    // spin axis: its measured contraction, next to the Eq. 16 bound.
    const InnerResult in = inner_iteration(assemble(sc, st), mp.mpa);
    j["inner_contraction"] = in.contraction;
    j["inner_iterations_cold"] = in.iterations;
    j["eq16_factor"] = eq16_factor(sc, st.fuel);
    j["total_mass_kg"] = mp.total_mass;
    if (*json_out) {
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      print_massprops_text(j);
    }
  });
}

}  // namespace boomtab::cli
