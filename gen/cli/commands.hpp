// One function per subcommand of the `boomtab` tool; each lives in its own
// file gen/cli/cmd_<name>.cpp and registers itself on the application.
#pragma once
#include <CLI/CLI.hpp>
#include <string>

namespace boomtab::cli {

void add_solve(CLI::App& app);         // cmd_solve.cpp     full model, one state
void add_sweep(CLI::App& app);         // cmd_sweep.cpp     Figure 7 as CSV
void add_calibrate(CLI::App& app);     // cmd_calibrate.cpp fit the default body to Table 1
void add_report(CLI::App& app);        // cmd_report.cpp    the demo report
void add_bench(CLI::App& app);         // cmd_bench.cpp     benchmarks (ratios)
void add_plots(CLI::App& app);         // cmd_plots.cpp     PNG figures via gnuplot
void add_gen(CLI::App& app);           // cmd_gen.cpp       write tables
void add_inspect(CLI::App& app);       // cmd_inspect.cpp   table header, sizes, budget (C library)
void add_eval(CLI::App& app);          // cmd_eval.cpp      table forward evaluation (C library)
void add_invert(CLI::App& app);        // cmd_invert.cpp    Phi -> break location (C library)
void add_locate(CLI::App& app);        // cmd_locate.cpp    which boom, where, how sure
void add_locate_plots(CLI::App& app);  // cmd_locate_plots.cpp likelihood and two-boom figures
void add_synth(CLI::App& app);         // cmd_synth.cpp     synthetic observations
void add_diagnose(CLI::App& app);      // cmd_diagnose.cpp  sim-to-real gap diagnosis
void add_simulate_attitude(CLI::App& app);  // cmd_simulate_attitude.cpp telemetry with a damper
void add_bench_attitude(CLI::App& app);     // cmd_bench_attitude.cpp the telemetry path, timed
void add_attitude(CLI::App& app);  // cmd_attitude.cpp  MPA, events from telemetry; validation

}  // namespace boomtab::cli
