// The estimator (gen/attitude/estimate) on short simulated files that go
// through the CSV text as a real file would: the MPA of each segment within
// 4 reported sigma of the simulator's truth (the model's MPA, solve()), the
// random sigma near the noise / sqrt(samples) bound, the event found within
// a spin period, a thruster pulse not called a break, the noise estimated
// when the file has no sigma_arcsec column, the nutation decay time as the
// damper was designed, and the locate input's MPAs and sigma.
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <cmath>
#include <string>
#include <vector>

#include "attitude/estimate.hpp"
#include "attitude/geometry.hpp"
#include "attitude/locate_input.hpp"
#include "attitude/simulate.hpp"
#include "model/solver.hpp"

#include "bt_test.h"

using namespace boomtab;
using namespace boomtab::att;

namespace {

SimOptions base() {
  SimOptions o;
  o.fuel = 0.4;
  o.before = intact_state(default_spacecraft(), o.fuel);
  o.after = o.before;
  o.duration_s = 6000;
  o.rate_hz = 1;
  o.tau_s = 600;
  o.sigma_arcsec = 15;
  o.sign_flip_prob = 0.3;
  o.seed = 11;
  return o;
}

Estimate run(const SimOptions& o, SimResult* sim = nullptr) {
  const SimResult r = simulate(default_spacecraft(), o);
  if (sim) *sim = r;
  return estimate_attitude(read_att_text(sim_att_text(r, o), "sim.csv"));
}

// Error of segment s against the truth direction, in its reported sigma, per axis.
double worst_z(const Segment& s, const Eigen::Vector3d& truth) {
  const TangentFrame tf(s.ref);
  const Eigen::Vector2d e = tf.coords(truth) - s.mu;
  double z = 0;
  for (int a = 0; a < 2; ++a)
    z = std::max(z, std::abs(e(a)) / (s.sigma_random_deg[a] / kDegPerRad));
  return z;
}

}  // namespace

static void break_found_and_both_mpas_right(void** state) {
  (void)state;
  SimOptions o = base();
  o.has_event = true;
  o.event_time_s = 2000.3;
  o.after.booms[2].fraction = 0.55;
  o.gyro = true;
  o.gaps = {{2300, 200}, {4000, 120}};  // one inside the nutation decay
  SimResult r;
  const Estimate e = run(o, &r);
  assert_int_equal(e.segments.size(), 2);
  assert_int_equal(e.events.size(), 1);
  const double period = 60 / o.spin_rpm;
  print_message("event at %.2f s (+- %.2f), truth %.2f; shift %.5f deg\n", e.events[0].time_s,
                e.events[0].time_sigma_s, o.event_time_s, e.events[0].shift_deg);
  assert_near(e.events[0].time_s, o.event_time_s, period);
  for (int k = 0; k < 2; ++k) {
    const double z = worst_z(e.segments[k], r.truth.phases[k].mpa);
    const double crb = o.sigma_arcsec / kArcsecPerRad / std::sqrt(double(e.segments[k].n_samples));
    print_message("segment %d: error %.2f sigma_random; sigma_random / (sigma / sqrt n) %.3f\n",
                  k + 1, z, e.segments[k].sigma_random_deg[0] / kDegPerRad / crb);
    assert_true(z < 4);
    assert_true(e.segments[k].sigma_random_deg[0] / kDegPerRad < 1.3 * crb);
    // The reported sigma is the random part and the alignment floor in quadrature.
    assert_rel_near(e.segments[k].sigma_deg[0],
                    std::hypot(e.segments[k].sigma_random_deg[0], e.alignment_sigma_deg), 1e-12, 1);
  }
  assert_true(e.gyro.present);
  // The nutation the event started decays as the damper was designed for.
  const int j = e.events[0].nutation;
  assert_true(j >= 0);
  print_message("nutation tau %.2f +- %.2f s, designed %.2f s\n", e.nutations[j].tau_s,
                e.nutations[j].tau_sigma_s, r.truth.phases[1].modes.tau_s);
  assert_near(e.nutations[j].tau_s, r.truth.phases[1].modes.tau_s,
              std::max(4 * e.nutations[j].tau_sigma_s, 1e-3 * o.tau_s));
  // Noise estimated (no sigma_arcsec column), near the simulator's.
  assert_true(e.noise.estimated);
  assert_rel_near(e.noise.sigma_arcsec[0], o.sigma_arcsec, 0.05, 1);
  // The locate input: the two MPAs and the random sigma (the alignment cancels).
  const LocateInput li = locate_input(e);
  assert_int_equal(li.after.size(), 1);
  assert_true(angle_rad(li.before, e.segments[0].mpa) < 1e-15);
  assert_true(li.sigma_deg < e.segments[0].sigma_deg[0]);
}

static void pulse_is_not_a_break(void** state) {
  (void)state;
  SimOptions o = base();
  o.has_kick = true;
  o.kick_time_s = 1500;
  o.kick_deg = 0.5;
  o.rate_hz = 2;
  SimResult r;
  const Estimate e = run(o, &r);
  assert_int_equal(e.events.size(), 0);
  assert_int_equal(e.segments.size(), 1);
  assert_int_equal(e.disturbances.size(), 1);
  assert_near(e.disturbances[0].time_s, o.kick_time_s, 60 / o.spin_rpm);
  assert_true(worst_z(e.segments[0], r.truth.phases[0].mpa) < 4);
  // No event: the located set of a zero shift, with the sigma of a shift
  // between the segment's halves (sqrt 2 times the segment's per side).
  const LocateInput li = locate_input(e);
  assert_false(li.event_seen);
  assert_int_equal(li.after.size(), 1);
  assert_true(angle_rad(li.before, li.after[0]) == 0);
  assert_true(angle_rad(li.before, e.segments[0].mpa) < 1e-15);
  const double s = std::max(e.segments[0].sigma_random_deg[0], e.segments[0].sigma_random_deg[1]);
  assert_rel_near(li.sigma_deg, std::sqrt(2.0) * s, 1e-12, 0);
  assert_true(li.note.find("no event") != std::string::npos);
}

static void quiet_file_given_sigma(void** state) {
  (void)state;
  SimOptions o = base();
  o.sigma_column = true;
  o.rate_hz = 0.2;
  o.iso_time = true;
  SimResult r;
  const Estimate e = run(o, &r);
  assert_int_equal(e.events.size(), 0);
  assert_int_equal(e.disturbances.size(), 0);
  assert_false(e.noise.estimated);
  assert_true(worst_z(e.segments[0], r.truth.phases[0].mpa) < 4);
  assert_rel_near(e.segments[0].spin_rate_rpm, o.spin_rpm, 1e-4, 1);
}

// The Cramer-Rao bound from the full Fisher information on a case with a
// known answer: a steady file, where the H corrections average out over
// many spins and the bound of the MPA is sigma / sqrt(n) per axis; and on
// a nutating one, where not knowing the nutation's frequency, decay and
// drift can only raise it above that.
static void cramer_rao_known_answer(void** state) {
  (void)state;
  SimOptions o = base();
  o.rate_hz = 0.5;
  const SimResult sim = simulate(default_spacecraft(), o);
  EstimateOptions eo;
  eo.crb_noise_arcsec = o.sigma_arcsec;
  const Estimate e = estimate_attitude(read_att_text(sim_att_text(sim, o), "sim.csv"), eo);
  assert_int_equal(e.segments.size(), 1);
  const double ref = o.sigma_arcsec / 3600 / std::sqrt(double(e.segments[0].n_samples));
  for (int a = 0; a < 2; ++a) assert_rel_near(e.segments[0].crb_deg[a], ref, 0.02, 0);
  o.initial_nutation_deg = 0.5;
  const SimResult sn = simulate(default_spacecraft(), o);
  const Estimate en = estimate_attitude(read_att_text(sim_att_text(sn, o), "sim.csv"), eo);
  const double refn = o.sigma_arcsec / 3600 / std::sqrt(double(en.segments[0].n_samples));
  for (int a = 0; a < 2; ++a) {
    assert_true(en.segments[0].crb_deg[a] >= refn * 0.999);
    // The estimate's own sigma is the same bound at the estimated noise.
    assert_rel_near(en.segments[0].sigma_random_deg[a] / en.segments[0].crb_deg[a],
                    en.noise.sigma_arcsec[a] / o.sigma_arcsec, 0.05, 0);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(break_found_and_both_mpas_right),
      cmocka_unit_test(pulse_is_not_a_break),
      cmocka_unit_test(quiet_file_given_sigma),
      cmocka_unit_test(cramer_rao_known_answer),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
