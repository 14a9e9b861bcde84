// A nutation faster than the sampling's Nyquist limit (gen/attitude/
// nutation.cpp): a 0.1 Hz file of the Cluster-like test spacecraft at
// 4.9 rpm, whose body-frame nutation (0.45 rad/s) lies above pi / 10 s =
// 0.314 rad/s.  Seen at 0.1 Hz it is one of its aliases |+-f + k 0.628|;
// next to a multiple of the sampling rate the samples see only a slow
// drift, where the search once locked (an event 335 s late, the noise
// four times too high).  Checked without the spacecraft (the fit chooses
// the alias) and with it (the model's predicted rate chooses): the
// fitted frequency and decay time against the simulator's linear modes,
// the MPAs within 3 reported sigma of the truth, the noise estimate near
// the simulator's, the event within a spin period.  And the predicted
// rate against the simulator's undamped rigid-body mode, an independent
// eigenvalue computation.
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <cmath>
#include <string>
#include <vector>

#include "attitude/estimate.hpp"
#include "attitude/geometry.hpp"
#include "attitude/simulate.hpp"
#include "model/solver.hpp"
#include "model/spacecraft.hpp"

#include "bt_test.h"

using namespace boomtab;
using namespace boomtab::att;

namespace {

const Spacecraft& cluster() {
  static const Spacecraft sc = load_spacecraft("tests/data/spacecraft/cluster-like.json");
  return sc;
}

SimOptions aliased() {
  SimOptions o;
  o.fuel = 0.3;
  o.before = intact_state(cluster(), o.fuel);
  o.after = o.before;
  o.after.booms[3].fraction = 0.86;
  o.has_event = true;
  o.event_time_s = 3745;
  o.duration_s = 5545;
  o.rate_hz = 0.1;
  o.jitter_s = 0.2;
  o.spin_rpm = 4.93;
  o.tau_s = 310;
  o.sigma_arcsec = 30;
  o.gyro = true;
  o.gaps = {{4237, 300}};  // inside the nutation decay
  o.sign_flip_prob = 0.3;
  o.seed = 35;
  return o;
}

double worst_z(const Segment& s, const Eigen::Vector3d& truth) {
  const TangentFrame tf(s.ref);
  const Eigen::Vector2d e = tf.coords(truth) - s.mu;
  double z = 0;
  for (int a = 0; a < 2; ++a) z = std::max(z, std::abs(e(a)) / (s.sigma_deg[a] / kDegPerRad));
  return z;
}

void check(const SimOptions& o, const SimResult& r, const Estimate& e, const char* chooser) {
  const double nyquist = kPi * o.rate_hz, truth = r.truth.phases[1].modes.nutation_rad_s;
  print_message("true nutation %.5f rad/s (Nyquist %.4f)\n", truth, nyquist);
  assert_true(truth > nyquist);
  assert_int_equal(e.segments.size(), 2);
  assert_int_equal(e.events.size(), 1);
  const double period = 60 / o.spin_rpm;
  print_message("event at %.2f s, truth %.2f\n", e.events[0].time_s, o.event_time_s);
  assert_near(e.events[0].time_s, o.event_time_s, period);
  const int j = e.events[0].nutation;
  assert_true(j >= 0);
  const Nutation& n = e.nutations[j];
  print_message("fitted %.5f +- %.2g rad/s, tau %.1f (designed %.1f), %d aliases, dchi2 %.3g, %s\n",
                n.frequency_rad_s, n.frequency_sigma_rad_s, n.tau_s, r.truth.phases[1].modes.tau_s,
                n.aliases, n.alias_dchi2, n.chosen_by.c_str());
  assert_near(n.frequency_rad_s, truth, std::max(4 * n.frequency_sigma_rad_s, 2e-3));
  assert_true(n.above_nyquist);
  assert_true(n.aliases > 1);
  assert_string_equal(n.chosen_by.c_str(), chooser);
  assert_rel_near(n.tau_s, r.truth.phases[1].modes.tau_s, 0.1, 1);
  for (int k = 0; k < 2; ++k) {
    const double z = worst_z(e.segments[k], r.truth.phases[k].mpa);
    print_message("segment %d: error %.2f sigma\n", k + 1, z);
    assert_true(z < 3);
  }
  print_message("noise %.2f, %.2f arcsec for %.2f\n", e.noise.sigma_arcsec[0],
                e.noise.sigma_arcsec[1], o.sigma_arcsec);
  for (int a = 0; a < 2; ++a) assert_rel_near(e.noise.sigma_arcsec[a], o.sigma_arcsec, 0.1, 1);
}

}  // namespace

static void above_nyquist_chosen_by_the_fit(void** state) {
  (void)state;
  const SimOptions o = aliased();
  const SimResult r = simulate(cluster(), o);
  const Estimate e = estimate_attitude(read_att_text(sim_att_text(r, o), "aliased.csv"));
  check(o, r, e, "fit");
}

static void above_nyquist_chosen_by_the_model(void** state) {
  (void)state;
  const SimOptions o = aliased();
  const SimResult r = simulate(cluster(), o);
  EstimateOptions eo;
  eo.inertia = solve(cluster(), o.before).inertia;
  const Estimate e = estimate_attitude(read_att_text(sim_att_text(r, o), "aliased.csv"), eo);
  check(o, r, e, "model");
}

static void predicted_rate_is_the_rigid_body_mode(void** state) {
  (void)state;
  const SimOptions o = aliased();
  const SimResult r = simulate(cluster(), o);
  for (const auto& ph : r.truth.phases) {
    const double spin = ph.spin_settled_rpm * 2 * kPi / 60;
    const double lam = predicted_nutation_rate(ph.inertia, spin);
    print_message("predicted %.6f rad/s, undamped mode %.6f\n", lam, ph.modes.undamped_rad_s);
    assert_rel_near(lam, ph.modes.undamped_rad_s, 1e-6, 1);
  }
  assert_true(std::isnan(predicted_nutation_rate(Eigen::Matrix3d::Constant(NAN), 0.5)));
  assert_true(std::isnan(predicted_nutation_rate(Eigen::Matrix3d::Zero(), 0.5)));
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(above_nyquist_chosen_by_the_fit),
      cmocka_unit_test(above_nyquist_chosen_by_the_model),
      cmocka_unit_test(predicted_rate_is_the_rigid_body_mode),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
