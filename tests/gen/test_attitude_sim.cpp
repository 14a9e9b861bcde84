// The attitude simulator (gen/attitude/simulate, dynamics, damper): the
// equations conserve the inertial angular momentum (to 1e-9 relative,
// measured), the energy never increases, the body settles spinning about
// the model's MPA (to 1e-5 deg), and the nutation decays with the chosen
// time constant (measured from the noise-free motion, not from the
// damper's design).
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <cmath>
#include <string>
#include <vector>

#include "attitude/geometry.hpp"
#include "attitude/simulate.hpp"
#include "model/solver.hpp"

#include "bt_test.h"

using namespace boomtab;
using namespace boomtab::att;

namespace {

SimOptions base(double tau, double duration) {
  SimOptions o;
  o.fuel = 0.3;
  o.before = intact_state(default_spacecraft(), o.fuel);
  o.after = o.before;
  o.tau_s = tau;
  o.duration_s = duration;
  o.rate_hz = 1;
  o.sigma_arcsec = 0;
  o.seed = 7;
  return o;
}

// Largest relative change of the inertial angular momentum over samples
// with t in [t0, t1).
double momentum_drift(const SimResult& r, int phase, double t0, double t1) {
  Phase ph{r.truth.phases[phase].inertia, r.truth.damper};
  Eigen::Vector3d h0 = Eigen::Vector3d::Zero();
  double worst = 0;
  for (const auto& s : r.samples) {
    if (s.t < t0 || s.t >= t1) continue;
    const Eigen::Vector3d h = momentum_inertial(ph, s.x);
    if (h0.norm() == 0) h0 = h;
    worst = std::max(worst, (h - h0).norm() / h0.norm());
  }
  return worst;
}

// Slope of ln |h_b - mpa| against time over [t0, t1): -1 / tau.
double measured_tau(const SimResult& r, int phase, double t0, double t1) {
  const PhaseTruth& p = r.truth.phases[phase];
  const Phase ph{p.inertia, r.truth.damper};
  double S = 0, St = 0, Sy = 0, Stt = 0, Sty = 0;
  for (const auto& s : r.samples) {
    if (s.t < t0 || s.t >= t1) continue;
    const Eigen::Vector3d hb = momentum_body(ph, s.x).normalized();
    const double y = std::log(angle_rad(hb, p.mpa));
    S += 1, St += s.t, Sy += y, Stt += s.t * s.t, Sty += s.t * y;
  }
  return -(S * Stt - St * St) / (S * Sty - St * Sy);
}

}  // namespace

static void damper_gives_chosen_tau(void** state) {
  (void)state;
  const MassProps mp = solve(default_spacecraft(), intact_state(default_spacecraft(), 0.3));
  for (double tau : {60.0, 600.0, 6000.0, 60000.0}) {
    const Damper d = design_damper(mp.inertia, 0.314, tau);
    const Modes m = linear_modes(mp.inertia, d, 0.314);
    assert_rel_near(m.tau_s, tau, 1e-6, 1);
    // The damper's own mode dies faster than a nutation period.
    assert_true(m.damper_rate_1_s > m.nutation_rad_s / (2 * kPi));
  }
  bool threw = false;
  try {
    design_damper(mp.inertia, 0.314, 0.01);
  } catch (const std::invalid_argument&) {
    threw = true;
  }
  assert_true(threw);
}

static void momentum_conserved_energy_decreasing(void** state) {
  (void)state;
  SimOptions o = base(300, 3000);
  o.has_kick = true;
  o.kick_time_s = 100.5;
  o.kick_deg = 2;
  const SimResult r = simulate(default_spacecraft(), o);
  const double drift = momentum_drift(r, 0, 101, 1e9);
  print_message("kick: max relative change of inertial H after the pulse %.3g\n", drift);
  assert_true(drift < 1e-9);
  const Phase ph{r.truth.phases[0].inertia, r.truth.damper};
  double e_prev = INFINITY, rise = 0;
  for (const auto& s : r.samples) {
    const double e = energy(ph, s.x);
    if (s.t > 101) rise = std::max(rise, (e - e_prev) / e);
    e_prev = e;
  }
  print_message("largest relative energy rise between samples %.3g\n", rise);
  assert_true(rise <= 1e-13);
}

static void severed_event(void** state) {
  (void)state;
  SimOptions o = base(200, 4000);
  o.has_event = true;
  o.event_time_s = 500.25;
  o.after.booms[1].fraction = 0.5;
  const SimResult r = simulate(default_spacecraft(), o);
  assert_int_equal(r.truth.phases.size(), 2);
  assert_true(momentum_drift(r, 0, 0, 500) < 1e-9);
  const double drift = momentum_drift(r, 1, 501, 1e9);
  print_message("after the event: max relative change of inertial H %.3g\n", drift);
  assert_true(drift < 1e-9);
  // The piece carried momentum away: |H| drops by (|I2 w| - C1 |w|) / C1 |w|.
  const auto& p0 = r.truth.phases[0];
  const auto& p1 = r.truth.phases[1];
  const double expect = (p1.inertia * p0.mpa).norm() / p0.moments(0);
  assert_rel_near(p1.h_inertial.norm() / p0.h_inertial.norm(), expect, 1e-9, 1);
  // Settled on the new MPA after 20 time constants.
  const SimSample& last = r.samples.back();
  const Phase ph{p1.inertia, r.truth.damper};
  const double ang = angle_rad(momentum_body(ph, last.x).normalized(), p1.mpa) * kDegPerRad;
  const double ang_w = angle_rad(last.x.w.normalized(), p1.mpa) * kDegPerRad;
  print_message("settled: h_b %.3g deg, w %.3g deg from the model MPA\n", ang, ang_w);
  assert_true(ang < 1e-5);
  assert_true(ang_w < 1e-5);
}

static void undeployed_event_conserves_momentum(void** state) {
  (void)state;
  SimOptions o = base(200, 1500);
  o.has_event = true;
  o.event_time_s = 300;
  o.after.booms[2].fraction = 0.3;
  o.after.booms[2].mode = BoomMode::Undeployed;
  const SimResult r = simulate(default_spacecraft(), o);
  const auto& p0 = r.truth.phases[0];
  const auto& p1 = r.truth.phases[1];
  assert_near((p1.h_inertial - p0.h_inertial).norm() / p0.h_inertial.norm(), 0, 1e-10);
}

static void settles_on_the_model_mpa(void** state) {
  (void)state;
  for (const char* file : {"", "tests/data/spacecraft/themis-like.json"}) {
    const Spacecraft sc = *file ? load_spacecraft(file) : default_spacecraft();
    SimOptions o = base(100, 3000);
    o.before = intact_state(sc, 0.6);
    o.fuel = 0.6;
    o.initial_nutation_deg = 1;
    o.spin_rpm = 5;
    const SimResult r = simulate(sc, o);
    const PhaseTruth& p = r.truth.phases[0];
    const Phase ph{p.inertia, r.truth.damper};
    const SimSample& last = r.samples.back();
    const double ang = angle_rad(momentum_body(ph, last.x).normalized(), p.mpa) * kDegPerRad;
    print_message("%s: settled %.3g deg from the model MPA after 30 tau\n",
                  *file ? file : "default", ang);
    assert_true(ang < 1e-5);
  }
}

static void decay_time_as_chosen(void** state) {
  (void)state;
  for (double tau : {150.0, 900.0}) {
    SimOptions o = base(tau, 8 * tau);
    o.has_kick = true;
    o.kick_time_s = 10;
    o.kick_deg = 0.05;
    const SimResult r = simulate(default_spacecraft(), o);
    const double m = measured_tau(r, 0, 10 + tau, 10 + 6 * tau);
    print_message("chosen tau %.0f s, measured %.4f s (phase truth %.4f s)\n", tau, m,
                  r.truth.phases[0].modes.tau_s);
    assert_rel_near(m, tau, 5e-3, 1);
  }
  // Before an event the same damper gives that phase's own tau, as the truth says.
  SimOptions o = base(400, 3000);
  o.has_event = true;
  o.event_time_s = 2900;
  o.after.booms[0].fraction = 0.2;
  o.initial_nutation_deg = 0.05;
  const SimResult r = simulate(default_spacecraft(), o);
  const double tb = r.truth.phases[0].modes.tau_s;
  const double m = measured_tau(r, 0, 0.5 * tb, std::min(2800.0, 5 * tb));
  print_message("before the event: truth tau %.4f s, measured %.4f s\n", tb, m);
  assert_rel_near(m, tb, 5e-3, 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(damper_gives_chosen_tau),
      cmocka_unit_test(momentum_conserved_energy_decreasing),
      cmocka_unit_test(severed_event),
      cmocka_unit_test(undeployed_event_conserves_momentum),
      cmocka_unit_test(settles_on_the_model_mpa),
      cmocka_unit_test(decay_time_as_chosen),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
