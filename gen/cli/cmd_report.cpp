// boomtab report: the short report `make demo` prints — the calibrated
// body against the paper's Table 1 and its other published constraints,
// the three outer solvers, the paper's
// break-location uncertainties, and the tables in tables/ as the C library
// sees them.  For another spacecraft (--spacecraft) the same report without
// the paper's numbers: the solvers on its boom 1, the Eq. 35 widths at
// positions taken from boom 1's own parts, its tables.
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

void solver_section(const Spacecraft& sc, bool paper) {
  std::printf("Outer solvers on the Table-1 states%s (mean per solve, stop at 1 mas)\n",
              paper ? "" : " (boom 1 severed at the paper's fractions, fill 0.3)");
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
  std::printf("  Eq. 16 factor at fill 0.3: %.4f%s\n\n", eq16_factor(sc, 0.3),
              paper ? " (paper: about 0.03)" : "");
}

// The paper's three positions (1 m, the midpoint, 56 m on the MMS boom) as
// shares of boom 1's own parts: near the attachment (1.75 % of the first
// part), the middle of the boom, 1.75 % before the end of the first part.
void sweep_section(const Spacecraft& sc, bool paper) {
  const auto rows = sweep_boom(sc, 0, 0.3, 121, 0.003);
  auto at = [&](double x) {
    const SweepRow* best = &rows[0];
    for (const auto& r : rows)
      if (std::fabs(r.x_m - x) < std::fabs(best->x_m - x)) best = &r;
    return *best;
  };
  std::printf(
      "Break-location 3-sigma (Eq. 35, MPA 1-sigma 0.001 deg per axis), boom 1, fill 0.3\n");
  const BoomParts& bp = sc.booms[0].parts;
  const double l1 = bp.part_start(1), share = 0.0175;
  const struct {
    double x;
    const char *where, *paper;
  } pts[] = {{share * l1, "near the attachment", "about 6 m"},
             {0.5 * bp.length(), "midpoint", "about 50 cm"},
             {(1 - share) * l1, "near the main wire's end", "20-30 cm"}};
  for (const auto& p : pts) {
    const SweepRow r = at(p.x);
    std::printf("  %-24s X = %7.3f m: dX = %.3f m", p.where, r.x_m, r.dx_3sigma_m);
    if (paper) std::printf("   (paper: %s)", p.paper);
    std::printf("\n");
  }
  std::printf("\n");
}

// Lists the spacecraft's tables; false if one is of another spacecraft.
bool tables_section(const std::string& dir, const Spacecraft& sc) {
  std::printf("Tables in %s (loaded and checked by the C library)\n", dir.c_str());
  int n = 0;
  bool ok = true;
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
    if (t.spacecraft_hash != spacecraft_hash(sc)) {
      std::printf("  %s  REFUSED: made for spacecraft '%s' (hash %s), not for '%s' (hash %s)\n",
                  name, t.spacecraft_name, hash_text(t.spacecraft_hash).c_str(), sc.name.c_str(),
                  hash_text(spacecraft_hash(sc)).c_str());
      ok = false;
      continue;
    }
    std::printf("  %s  %6zu bytes  fuel %.2f  tilt %.1e deg  cm %.1e m  inertia %.1e rel\n", name,
                b.size(), t.fuel_fraction, t.budget.tilt_deg, t.budget.cm_m, t.budget.inertia_rel);
  }
  if (!n) std::printf("  none (run `make tables`)\n");
  return ok;
}

}  // namespace

void add_report(CLI::App& app) {
  auto* sub = app.add_subcommand("report", "The short report of `make demo`");
  auto dir = std::make_shared<std::string>();
  auto sc_path = std::make_shared<std::string>();
  sub->add_option("--tables", *dir,
                  "Directory of the spacecraft's tables, <name>-f*.btab (default: the data "
                  "directory, BOOMTAB_DATA)");
  sub->add_option("--spacecraft", *sc_path, "Spacecraft description (default: the shipped one)");
  sub->callback([dir, sc_path] {
    const std::string tables = dir->empty() ? data_dir("report") : *dir;
    const Spacecraft sc = sc_path->empty() ? default_spacecraft() : load_spacecraft(*sc_path);
    // The paper's numbers belong to the shipped (MMS-like) spacecraft only.
    const bool paper = spacecraft_hash(sc) == spacecraft_hash(default_spacecraft());
    const Assembly a = assemble(sc, intact_state(sc, 1.0));
    std::printf(
        "boomtab report: spacecraft %s (hash %s), %zu booms, %.1f kg at full fuel (%.1f kg of "
        "fuel)\n\n",
        sc.name.c_str(), hash_text(spacecraft_hash(sc)).c_str(), sc.booms.size(), a.total_mass,
        sc.fuel_capacity_kg());
    if (paper) table1_section(sc);
    solver_section(sc, paper);
    sweep_section(sc, paper);
    if (!tables_section(tables, sc))
      throw InputError("report: tables of another spacecraft in " + tables + " (listed above)");
  });
}

}  // namespace boomtab::cli
