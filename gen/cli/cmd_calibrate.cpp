// boomtab calibrate: fit the default body to everything the paper publishes
// (gen/calibrate), print each constraint beside its target and write the
// default spacecraft description; --check only evaluates a spacecraft.
#include <cstdio>

#include "calibrate/calibrate.hpp"
#include "cli/commands.hpp"
#include "io/files.hpp"

namespace boomtab::cli {

namespace {
struct CalibrateArgs {
  std::string out, spacecraft;
  bool check = false, progress = false;
  std::vector<std::string> without;
};

CalibrationSettings settings(const CalibrateArgs& a) {
  CalibrationSettings cs;
  cs.progress = a.progress;
  for (const std::string& w : a.without) {
    if (w == "severed")
      cs.hold_severed = false;
    else if (w == "body")
      cs.hold_body = false;
    else if (w == "plain")
      cs.hold_plain = false;
    else
      throw InputError("--without: must be severed, body or plain (got \"" + w + "\")");
  }
  return cs;
}
}  // namespace

void add_calibrate(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "calibrate",
      "Fit the MMS-like body to the paper's Table 1 and published constraints (Ceres)");
  auto a = std::make_shared<CalibrateArgs>();
  sub->add_option("--out", a->out,
                  "Write the calibrated spacecraft description here (default: none)");
  sub->add_option("--without", a->without,
                  "Leave constraints out of the fit, to see what they cost Table 1: severed "
                  "(tilt and CM), body (body CM, coning, Eq. 16), plain (iterations) "
                  "(default: none left out)");
  sub->add_flag("--progress", a->progress, "Print Ceres' iterations (default: off)");
  sub->add_flag("--check", a->check,
                "Do not fit: evaluate the published constraints on --spacecraft (default: off)");
  sub->add_option("--spacecraft", a->spacecraft,
                  "With --check: spacecraft description (default: built-in MMS-like)");
  sub->callback([a] {
    if (a->check) {
      const Spacecraft sc =
          a->spacecraft.empty() ? default_spacecraft() : load_spacecraft(a->spacecraft);
      std::printf("%s", constraint_report_text(evaluate_constraints(sc)).c_str());
      return;
    }
    const CalibrationResult r = calibrate_default_body(settings(*a));
    std::printf("%s", calibration_report_text(r).c_str());
    if (!a->out.empty()) {
      io::write_file_atomic(a->out, spacecraft_to_json_text(r.sc));
      std::printf("wrote %s\n", a->out.c_str());
    }
  });
}

}  // namespace boomtab::cli
