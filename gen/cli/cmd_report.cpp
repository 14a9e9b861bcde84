// boomtab report: the short report `make demo` prints — the calibrated
// body against the paper's Table 1 and its other published constraints,
// the three outer solvers, the paper's
// break-location uncertainties, and the tables in tables/ as the C library
// sees them.
#include <cmath>
#include <cstdio>
#include <fstream>

#include "boomtab.h"
#include "cli/common.hpp"
#include "cli/commands.hpp"
#include "cli/data_dir.hpp"
#include "tables/table_file.hpp"
#include "calibrate/constraints.hpp"
#include "model/sweep.hpp"

namespace boomtab::cli {

namespace {

void table1_section(const Spacecraft& sc) {
  const ConstraintReport r = evaluate_constraints(sc);
  const auto& phi = r.table1_phi_deg;
  const auto& t = paper_table1();
  std::printf("Table 1 (boom 1 severed, fill 0.3): paper vs model, deg\n");
  std::printf("   f_b   phi1 paper   phi1 model   phi2 paper   phi2 model\n");
  for (size_t i = 0; i < t.size(); ++i)
    std::printf("  %.2f   %10.3f   %10.4f   %10.3f   %10.4f\n", t[i].f, t[i].phi1_deg, phi[i][0],
                t[i].phi2_deg, phi[i][1]);
  std::printf("  worst |model - paper| = %.5f deg (target 0.002)\n", r.table1_max_abs_deg);
  int met = 0;
  for (const ConstraintCheck& c : r.checks) met += c.met();
  std::printf("  the paper's published constraints: %d of %zu met (boomtab calibrate --check)\n",
              met, r.checks.size());
  for (const ConstraintCheck& c : r.checks)
    if (c.name.find("severed") != std::string::npos && c.unit == "deg")
      std::printf("  %s: %.3f deg at %s (paper: < 2)\n", c.name.c_str(), c.value, c.where.c_str());
  std::printf("\n");
}

void solver_section(const Spacecraft& sc) {
  std::printf("Outer solvers on the Table-1 states (mean per solve, stop at 1 mas)\n");
  std::printf("  solver   outer   inner   true error (mas)\n");
  for (Solver s : {Solver::Plain, Solver::Aitken, Solver::Fast}) {
    double outer = 0, inner = 0, err = 0;
    int n = 0, failed = 0;
    for (const Table1Row& r : paper_table1()) {
      State st = intact_state(sc, kTable1Fuel);
      st.booms[0].fraction = r.f;
      SolveOptions ref;
      ref.tol_rad = 1e-12;
      const Vector3d exact = solve(sc, st, ref).mpa;
      SolveOptions o;
      o.solver = s;
      try {
        const MassProps mp = solve(sc, st, o);
        outer += mp.outer_iterations;
        inner += mp.inner_iterations;
        err = std::max(err, angle_between(mp.mpa, exact) / kMasRad);
        ++n;
      } catch (const ConvergenceError&) {
        ++failed;
      }
    }
    if (n)
      std::printf("  %-7s %6.1f %7.1f   max %.4f%s\n", solver_name(s), outer / n, inner / n, err,
                  failed ? " (some states failed)" : "");
  }
  std::printf("  Eq. 16 factor at fill 0.3: %.4f (paper: about 0.03)\n\n", eq16_factor(sc, 0.3));
}

void sweep_section(const Spacecraft& sc) {
  const auto rows = sweep_boom(sc, 0, 0.3, 121, 0.003);
  auto at = [&](double x) {
    const SweepRow* best = &rows[0];
    for (const auto& r : rows)
      if (std::fabs(r.x_m - x) < std::fabs(best->x_m - x)) best = &r;
    return *best;
  };
  std::printf("Break-location 3-sigma (Eq. 35, MPA 3-sigma 0.003 deg), boom 1, fill 0.3\n");
  const struct {
    double x;
    const char* paper;
  } pts[] = {{1.0, "about 6 m"}, {29.45, "about 50 cm"}, {56.0, "20-30 cm"}};
  for (const auto& p : pts) {
    const SweepRow r = at(p.x);
    std::printf("  X = %5.2f m: dX = %.2f m   (paper: %s)\n", r.x_m, r.dx_3sigma_m, p.paper);
  }
  std::printf("\n");
}

void tables_section(const std::string& dir, const Spacecraft& sc) {
  std::printf("Tables in %s (loaded and checked by the C library)\n", dir.c_str());
  int n = 0;
  for (const std::string& path : fuel_table_paths(dir, sc.name)) {
    if (!std::ifstream(path)) continue;  // not generated: listed as none below
    const char* name = path.c_str();
    std::vector<unsigned char> b;
    bt_table t;
    try {
      load_table_file("report", path, b, &t);
    } catch (const std::exception& e) {
      std::printf("  %s\n", e.what());
      continue;
    }
    ++n;
    std::printf(
        "  %s  %6zu bytes  fuel %.2f  tilt %.1e deg  cm %.1e m  inertia %.1e rel%s\n", name,
        b.size(), t.fuel_fraction, t.budget.tilt_deg, t.budget.cm_m, t.budget.inertia_rel,
        t.spacecraft_hash == spacecraft_hash(sc) ? "" : "  (STALE: spacecraft hash differs)");
  }
  if (!n) std::printf("  none (run `make tables`)\n");
}

}  // namespace

void add_report(CLI::App& app) {
  auto* sub = app.add_subcommand("report", "The short report of `make demo`");
  auto dir = std::make_shared<std::string>();
  sub->add_option("--tables", *dir,
                  "Directory of the default tables (default: the data directory, BOOMTAB_DATA)");
  sub->callback([dir] {
    const std::string tables = dir->empty() ? data_dir("report") : *dir;
    const Spacecraft sc = default_spacecraft();
    const Assembly a = assemble(sc, intact_state(sc, 1.0));
    std::printf(
        "boomtab report: spacecraft %s, %zu booms, %.1f kg at full fuel (%.1f kg of fuel)\n\n",
        sc.name.c_str(), sc.booms.size(), a.total_mass, sc.fuel_capacity_kg());
    table1_section(sc);
    solver_section(sc);
    sweep_section(sc);
    tables_section(tables, sc);
  });
}

}  // namespace boomtab::cli
