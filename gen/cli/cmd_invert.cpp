// `boomtab invert`: net MPA change PHI -> break location of one boom, with
// the Eq. 35 uncertainty, through the C library (never the C++ model).
//
// --sigma-deg S is, as everywhere in boomtab, the MPA 1-sigma per
// transverse axis of one observation (paper: 3-sigma 0.003 deg, so S =
// 0.001 deg).  PHI is a difference of two MPAs and the paper takes its
// 3-sigma as twice the MPA 3-sigma: Delta PHI = 2 x 3 S (0.006 deg), i.e.
// the 1-sigma of PHI the library takes is 2 S.  --phi-3sigma-deg gives
// Delta PHI itself instead.  Given --before/--after, the shift must also
// point the way the boom's tables say (locate/consistency): across-track
// chi2 against the noise of the two observations.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "boomtab.h"
#include "cli/commands.hpp"
#include "cli/common.hpp"
#include "locate/consistency.hpp"
#include "tables/table_file.hpp"

namespace boomtab::cli {
namespace {

constexpr double kDegPerRad = 57.295779513082320876798;

struct Args {
  std::string table, before, after;
  int boom = 0;
  bool undeployed = false, json = false, force = false;
  double phi_deg = NAN, sigma_deg = 0.001, phi_3sigma_deg = NAN;
};

// The consistency of the observed shift with boom k (0-based), mode m at
// the inverted X: its component across the direction the table predicts.
ShiftCheck shift_check(const bt_table& t, const std::vector<double>& b,
                       const std::vector<double>& f, int k, int m, double x, double sigma_rad) {
  double s[2], d[2], t1, t2, dy;
  s[0] = f[0] / f[2] - b[0] / b[2];
  s[1] = f[1] / f[2] - b[1] / b[2];
  bt_curve_eval(&t, static_cast<unsigned>(k), m, BT_Q_TAU1, x, &t1, &dy);
  bt_curve_eval(&t, static_cast<unsigned>(k), m, BT_Q_TAU2, x, &t2, &dy);
  const bt_boom_view& v = t.boom[k];
  for (int c = 0; c < 2; c++) d[c] = t1 * v.u[c] + t2 * v.v[c] - t.intact_tilt[c];
  const double model = t.budget.tilt_deg / kDegPerRad, g[2] = {0, 0};
  return check_shift(s, d, g, 2 * sigma_rad * sigma_rad + model * model, 0.0);
}

[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("invert: " + what);
}

std::vector<double> vec3(const std::string& s, const std::string& field) {
  return parse_vec3("invert", s, field);
}

void run(const Args& a, bool have_phi) {
  std::vector<unsigned char> bytes;
  bt_table t;
  load_table_file("invert", a.table, bytes, &t);
  int rc = BT_OK;
  if (a.boom < 1 || static_cast<uint32_t>(a.boom) > t.boom_count)
    fail("--boom: " + std::to_string(a.boom) + " is not a boom index 1.." +
         std::to_string(t.boom_count));
  if (!(a.sigma_deg > 0) || !std::isfinite(a.sigma_deg))
    fail("--sigma-deg: must be a finite value > 0");
  if (!std::isnan(a.phi_3sigma_deg) &&
      (!(a.phi_3sigma_deg > 0) || !std::isfinite(a.phi_3sigma_deg)))
    fail("--phi-3sigma-deg: must be a finite value > 0");
  std::vector<double> b, f;

  double phi_rad = 0;
  if (have_phi) {
    if (!std::isfinite(a.phi_deg)) fail("--phi-deg: must be finite");
    phi_rad = a.phi_deg / kDegPerRad;
  } else {
    b = vec3(a.before, "--before");
    f = vec3(a.after, "--after");
    if (!(b[2] > 0 && f[2] > 0)) fail("--before/--after: m_z must be > 0 (tilt undefined)");
    rc = bt_phi_from_mpa(b.data(), f.data(), &phi_rad);
    if (rc != BT_OK) fail("--before/--after: " + std::string(bt_strerror(rc)));
  }
  // 1-sigma of PHI: twice the MPA 1-sigma (the paper's Delta PHI = 2 x MPA
  // 3-sigma; bt_phi_sigma_from_mpa_sigma), or a third of the Delta PHI given.
  const double sigma_phi_rad = std::isnan(a.phi_3sigma_deg)
                                   ? bt_phi_sigma_from_mpa_sigma(a.sigma_deg / kDegPerRad)
                                   : a.phi_3sigma_deg / 3.0 / kDegPerRad;
  const uint32_t mode = a.undeployed ? BT_MODE_UNDEPLOYED : BT_MODE_SEVERED;
  bt_invert_result r;
  rc = bt_invert(&t, static_cast<uint32_t>(a.boom - 1), mode, phi_rad, sigma_phi_rad, &r);
  if (rc != BT_OK) fail(a.table + ": boom " + std::to_string(a.boom) + ": " + bt_strerror(rc));
  std::unique_ptr<ShiftCheck> check;
  if (!have_phi) {
    check = std::make_unique<ShiftCheck>(
        shift_check(t, b, f, a.boom - 1, mode, r.x_m, a.sigma_deg / kDegPerRad));
    if (!check->consistent && !a.force)
      fail("--boom " + std::to_string(a.boom) + ": " + check->why(a.boom) +
           ": the break is not on this boom (try `boomtab locate`; --force prints the "
           "inversion anyway, flagged)");
  }

  nlohmann::json j;
  j["x_m"] = r.x_m;
  j["f_b"] = r.f_b;
  j["dx_3sigma_m"] = r.dx_3sigma_m;
  j["interval_m"] = {r.interval_m[0], r.interval_m[1]};
  j["phi_deg"] = phi_rad * kDegPerRad;
  j["dphi_deg"] = r.dphi * kDegPerRad;
  j["dphi_dx_deg_per_m"] = r.dphi_dx * kDegPerRad;
  j["clipped"] = r.clipped != 0;
  j["sigma_deg"] = a.sigma_deg;
  j["sigma_convention"] = "MPA 1-sigma per transverse axis per observation";
  j["phi_3sigma_deg"] = 3 * sigma_phi_rad * kDegPerRad;
  j["consistency"] = check ? shift_check_json(*check) : nlohmann::json(nullptr);
  if (a.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("phi_deg       %.6f  (Delta PHI %.6f deg, 3 sigma)\n", phi_rad * kDegPerRad,
              r.dphi * kDegPerRad);
  std::printf("x_m           %.3f%s\n", r.x_m,
              r.clipped ? "  (PHI outside the curve: clipped to the end)" : "");
  std::printf("f_b           %.6f\n", r.f_b);
  std::printf("dx_3sigma_m   %.3f  (Eq. 35)\n", r.dx_3sigma_m);
  std::printf("interval_m    [%.3f, %.3f]\n", r.interval_m[0], r.interval_m[1]);
  if (check)
    std::printf("consistency   %s (chi2 across %.3g, limit %g)%s%s\n",
                check->consistent ? "consistent" : "INCONSISTENT", check->chi2_across,
                kAcrossChi2Limit, check->consistent ? "" : ": ", check->why(a.boom).c_str());
}

}  // namespace

void add_invert(CLI::App& app) {
  auto* sub = app.add_subcommand("invert",
                                 "Break location from the net MPA change PHI (C library, Eq. 35)");
  auto a = std::make_shared<Args>();
  sub->add_option("--table", a->table, "table file (.btab)")->required();
  sub->add_option("--boom", a->boom, "the broken boom (1-based)")
      ->required()
      ->check(integer_in(1, 1000000));
  sub->add_flag("--undeployed", a->undeployed,
                "the boom failed to deploy instead of being severed");
  auto* phi = sub->add_option("--phi-deg", a->phi_deg,
                              "net MPA change PHI, deg (default: from --before and --after)")
                  ->check(finite());
  auto* before = sub->add_option("--before", a->before, "MPA before, x,y,z (need not be unit)");
  auto* after = sub->add_option("--after", a->after, "MPA after, x,y,z (need not be unit)");
  sub->add_option("--sigma-deg", a->sigma_deg,
                  "MPA 1-sigma per transverse axis per observation, deg (Delta PHI = 2 x 3 S)")
      ->capture_default_str()
      ->check(positive());
  auto* p3 = sub->add_option("--phi-3sigma-deg", a->phi_3sigma_deg,
                             "the 3-sigma Delta PHI of the PHI measurement itself, deg (instead "
                             "of 6 x --sigma-deg)");
  p3->check(positive());
  sub->add_flag(
      "--force", a->force,
      "print the inversion even when the shift is not consistent with the boom (flagged)");
  sub->add_flag("--json", a->json, "print JSON");
  phi->excludes(before)->excludes(after);
  before->needs(after);
  (void)p3;
  after->needs(before);
  sub->callback([a, phi, before] {
    if (phi->count() == 0 && before->count() == 0)
      fail("give either --phi-deg or --before and --after");
    run(*a, phi->count() > 0);
  });
}

}  // namespace boomtab::cli
