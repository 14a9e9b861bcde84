// boomtab calibrate: fit the default body to the paper's Table 1 and write
// the default spacecraft description.
#include <cstdio>
#include <fstream>

#include "cli/commands.hpp"
#include "calibrate/calibrate.hpp"

namespace boomtab::cli {

void add_calibrate(CLI::App& app) {
  auto* sub =
      app.add_subcommand("calibrate", "Fit the MMS-like body to the paper's Table 1 (Ceres)");
  auto out = std::make_shared<std::string>();
  sub->add_option("--out", *out, "Write the calibrated spacecraft description here");
  sub->callback([out] {
    const CalibrationResult r = calibrate_default_body();
    std::printf("ceres: %s\n", r.ceres_summary.c_str());
    std::printf("  f_b   phi1 paper  phi1 model   phi2 paper  phi2 model  (deg)\n");
    const auto& t = paper_table1();
    for (size_t i = 0; i < t.size(); ++i)
      std::printf("  %.2f  %9.3f  %10.5f  %10.3f  %10.5f\n", t[i].f, t[i].phi1_deg,
                  r.model_phi_deg[i][0], t[i].phi2_deg, r.model_phi_deg[i][1]);
    std::printf("max |model - paper| = %.5f deg, rms %.5f deg\n", r.max_abs_residual_deg,
                r.rms_residual_deg);
    const Vector3d& c = r.sc.dry_cm_m;
    std::printf("dry CM [%.6f, %.6f, %.6f] m (%.2f mm off Z)\n", c.x(), c.y(), c.z(),
                1e3 * std::hypot(c.x(), c.y()));
    if (!out->empty()) {
      std::ofstream f(*out);
      f << spacecraft_to_json_text(r.sc);
      if (!f) throw InputError(*out + ": cannot write");
      std::printf("wrote %s\n", out->c_str());
    }
  });
}

}  // namespace boomtab::cli
