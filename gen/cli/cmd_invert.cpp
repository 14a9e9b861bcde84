// `boomtab invert`: net MPA change PHI -> break location of one boom, with
// the Eq. 35 uncertainty, through the C library (never the C++ model).
//
// --sigma-deg S is the MPA 3-sigma of one observation (paper: 0.003 deg).
// PHI is a difference of two MPAs, so Delta PHI = 2 S (paper: 0.006 deg);
// the library takes the 1-sigma of PHI and uses 3 sigma: the MPA's 1-sigma
// S / 3 becomes PHI's through bt_phi_sigma_from_mpa_sigma (2 S / 3).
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
#include "tables/table_file.hpp"

namespace boomtab::cli {
namespace {

constexpr double kDegPerRad = 57.295779513082320876798;

struct Args {
  std::string table, before, after;
  int boom = 0;
  bool undeployed = false, json = false;
  double phi_deg = NAN, sigma_deg = 0.003;
};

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

  double phi_rad = 0;
  if (have_phi) {
    if (!std::isfinite(a.phi_deg)) fail("--phi-deg: must be finite");
    phi_rad = a.phi_deg / kDegPerRad;
  } else {
    const auto b = vec3(a.before, "--before"), f = vec3(a.after, "--after");
    rc = bt_phi_from_mpa(b.data(), f.data(), &phi_rad);
    if (rc != BT_OK) fail("--before/--after: " + std::string(bt_strerror(rc)));
  }
  // (2 S / 3) / k bit for bit: scaling by 2 is exact.
  const double sigma_phi_rad = bt_phi_sigma_from_mpa_sigma(a.sigma_deg / 3.0 / kDegPerRad);
  bt_invert_result r;
  rc = bt_invert(&t, static_cast<uint32_t>(a.boom - 1),
                 a.undeployed ? BT_MODE_UNDEPLOYED : BT_MODE_SEVERED, phi_rad, sigma_phi_rad, &r);
  if (rc != BT_OK) fail(a.table + ": boom " + std::to_string(a.boom) + ": " + bt_strerror(rc));

  nlohmann::json j;
  j["x_m"] = r.x_m;
  j["f_b"] = r.f_b;
  j["dx_3sigma_m"] = r.dx_3sigma_m;
  j["interval_m"] = {r.interval_m[0], r.interval_m[1]};
  j["phi_deg"] = phi_rad * kDegPerRad;
  j["dphi_deg"] = r.dphi * kDegPerRad;
  j["dphi_dx_deg_per_m"] = r.dphi_dx * kDegPerRad;
  j["clipped"] = r.clipped != 0;
  if (a.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("phi_deg       %.6f  (Delta PHI %.6f deg, 3 sigma)\n", phi_rad * kDegPerRad,
              r.dphi * kDegPerRad);
  std::printf("x_m           %.4f%s\n", r.x_m,
              r.clipped ? "  (PHI outside the curve: clipped to the end)" : "");
  std::printf("f_b           %.6f\n", r.f_b);
  std::printf("dx_3sigma_m   %.4f  (Eq. 35)\n", r.dx_3sigma_m);
  std::printf("interval_m    [%.4f, %.4f]\n", r.interval_m[0], r.interval_m[1]);
}

}  // namespace

void add_invert(CLI::App& app) {
  auto* sub = app.add_subcommand("invert",
                                 "Break location from the net MPA change PHI (C library, Eq. 35)");
  auto a = std::make_shared<Args>();
  sub->add_option("--table", a->table, "table file (.btab)")->required();
  sub->add_option("--boom", a->boom, "the broken boom (1-based)")->required();
  sub->add_flag("--undeployed", a->undeployed,
                "the boom failed to deploy instead of being severed");
  auto* phi = sub->add_option("--phi-deg", a->phi_deg, "net MPA change PHI, deg");
  auto* before = sub->add_option("--before", a->before, "MPA before, x,y,z (need not be unit)");
  auto* after = sub->add_option("--after", a->after, "MPA after, x,y,z (need not be unit)");
  sub->add_option("--sigma-deg", a->sigma_deg, "MPA 3-sigma per observation, deg (Delta PHI = 2 S)")
      ->capture_default_str();
  sub->add_flag("--json", a->json, "print JSON");
  phi->excludes(before)->excludes(after);
  before->needs(after);
  after->needs(before);
  sub->callback([a, phi, before] {
    if (phi->count() == 0 && before->count() == 0)
      fail("give either --phi-deg or --before and --after");
    run(*a, phi->count() > 0);
  });
}

}  // namespace boomtab::cli
