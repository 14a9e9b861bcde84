// The nutation an event starts (gen/attitude/onset_tie) against the
// simulator's integrated motion (GSL odeiv2 with the damper): right after
// a severed-boom event (rates continuous) and after a boom that stops
// deploying (momentum continuous), the body-frame spin axis in the tangent
// frame of the new MPA, over one nutation period, against the closed form
// e^{-dt/tau} [cos(lambda dt) K d + sin(lambda dt) (M / lambda) K d]
// (d: the old MPA from the new), within 2 % of |K d|.
//
// The nutation fits' model choice per segment (gen/attitude/estimate.cpp):
// two trials of validate-attitude's development seed 7 at 0.1 Hz where a
// nutation was left out of its segment and its residuals passed for noise
// (below).  Each nutation must be fitted at the simulator's frequency
// (1e-3 rad/s) and decay time (10 %), and the noise estimated within 10 %
// of the simulator's.
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <cmath>
#include <string>
#include <vector>

#include "attitude/estimate.hpp"
#include "attitude/geometry.hpp"
#include "attitude/onset_tie.hpp"
#include "attitude/simulate.hpp"
#include "attitude/validate.hpp"
#include "attitude/validate_trial.hpp"
#include "model/solver.hpp"
#include "model/spacecraft.hpp"

#include "bt_test.h"

using namespace boomtab;
using namespace boomtab::att;

namespace {

SimOptions event_options(BoomMode mode) {
  SimOptions o;
  o.fuel = 0.4;
  o.before = intact_state(default_spacecraft(), o.fuel);
  o.after = o.before;
  o.after.booms[1].fraction = 0.7;
  o.after.booms[1].mode = mode;
  o.has_event = true;
  o.event_time_s = 1000.05;
  o.duration_s = 1200;
  o.rate_hz = 10;
  o.tau_s = 900;
  o.sigma_arcsec = 1;
  o.seed = 5;
  return o;
}

// Largest |simulated - closed form| over the first nutation period after
// the event, relative to the closed form's starting offset |K d|.
double onset_misfit(BoomMode mode) {
  const SimOptions o = event_options(mode);
  const SimResult r = simulate(default_spacecraft(), o);
  const PhaseTruth &p1 = r.truth.phases[0], &p2 = r.truth.phases[1];
  const Phase ph{p2.inertia, r.truth.damper};
  const TangentFrame frame(p2.mpa);
  // The new body's settled spin (a stopped boom changes the rate; the
  // estimator takes the file's median rate, mostly after the event).
  const double spin = p2.spin_settled_rpm * 2 * kPi / 60;
  const OnsetTie tie = onset_tie(p2.inertia, frame, spin);
  assert_true(tie.ok);
  print_message("lambda: tie %.6f, simulator's undamped mode %.6f rad/s\n", tie.lambda,
                p2.modes.undamped_rad_s);
  assert_rel_near(tie.lambda, p2.modes.undamped_rad_s, 2e-3, 0);
  const Eigen::Vector2d d = frame.coords(p1.mpa);
  const int h = mode == BoomMode::Severed ? 0 : 1;
  const Eigen::Vector2d u0 = tie.K[h] * d, v0 = tie.shape * u0;
  const double period = 2 * kPi / tie.lambda;
  double worst = 0;
  int n = 0;
  for (const SimSample& s : r.samples) {
    const double dt = s.t - o.event_time_s;
    if (dt <= 0 || dt > period) continue;
    const Eigen::Vector2d u = frame.coords(momentum_body(ph, s.x).normalized());
    const Eigen::Vector2d pred = std::exp(-dt / p2.modes.tau_s) *
                                 (std::cos(tie.lambda * dt) * u0 + std::sin(tie.lambda * dt) * v0);
    worst = std::max(worst, (u - pred).norm() / u0.norm());
    ++n;
  }
  print_message(
      "%s: shift %.4f deg, offset at the onset %.4f deg, worst misfit %.2e of it over "
      "%d samples\n",
      h == 0 ? "severed" : "undeployed", d.norm() * kDegPerRad, u0.norm() * kDegPerRad, worst, n);
  assert_true(n > 100);
  return worst;
}

// Trial `index` of validate-attitude's development seed 7, estimated as
// the validation does (the spacecraft intact at the nominal fuel known).
Estimate development_trial(int index, SimResult* r, TrialSpec* spec) {
  ValidateOptions vo;
  vo.seed = 7;
  const std::vector<Spacecraft> sc{default_spacecraft(),
                                   load_spacecraft("tests/data/spacecraft/cluster-like.json")};
  *spec = draw_trial(vo, sc, TrialKind::Break, index);
  const Spacecraft& s = sc[spec->sc];
  *r = simulate(s, spec->sim);
  EstimateOptions opt;
  opt.inertia = solve(s, intact_state(s, spec->fuel_nominal)).inertia;
  return estimate_attitude(read_att_text(sim_att_text(*r, spec->sim), "sim.csv"), opt);
}

int nutation_of_kind(const Estimate& e, const std::string& kind) {
  for (size_t k = 0; k < e.nutations.size(); ++k)
    if (e.nutations[k].kind == kind) return static_cast<int>(k);
  return -1;
}

// The noise estimate within 10 % of the simulator's, and the nutation of
// `kind` fitted at the frequency of truth phase `phase`.
void check_fit(const Estimate& e, const SimResult& r, const TrialSpec& t, const char* kind,
               int phase) {
  const int k = nutation_of_kind(e, kind);
  print_message("noise %.2f, %.2f arcsec (truth %.2f); %s nutation %s\n", e.noise.sigma_arcsec[0],
                e.noise.sigma_arcsec[1], t.sim.sigma_arcsec, kind, k < 0 ? "not fitted" : "fitted");
  assert_true(k >= 0);
  const Nutation& n = e.nutations[k];
  const Modes& m = r.truth.phases[phase].modes;
  print_message("  %.4f deg, tau %.0f s (truth %.0f), %.5f rad/s (truth %.5f)\n", n.amplitude_deg,
                n.tau_s, m.tau_s, n.frequency_rad_s, m.nutation_rad_s);
  assert_near(n.frequency_rad_s, m.nutation_rad_s, 1e-3);
  assert_rel_near(n.tau_s, m.tau_s, 0.1, 0);
  for (int a = 0; a < 2; ++a) assert_rel_near(e.noise.sigma_arcsec[a], t.sim.sigma_arcsec, 0.1, 0);
}

}  // namespace

static void severed_onset_as_the_tie_says(void** state) {
  (void)state;
  // The offset is (A/C, B/C) of the shift here, about 0.62: a tie that took
  // the shift itself (u0 = d) would miss by about 0.6.
  assert_true(onset_misfit(BoomMode::Severed) < 0.02);
}

static void undeployed_onset_as_the_tie_says(void** state) {
  (void)state;
  assert_true(onset_misfit(BoomMode::Undeployed) < 0.02);
}

static void tie_refuses_what_it_cannot_use(void** state) {
  (void)state;
  const TangentFrame z(Eigen::Vector3d::UnitZ());
  Eigen::Matrix3d I = Eigen::Vector3d(3000, 3200, 5000).asDiagonal();
  assert_true(onset_tie(I, z, 0.3).ok);
  assert_false(onset_tie(I, z, 0).ok);
  assert_false(onset_tie(I, TangentFrame(Eigen::Vector3d::UnitX()), 0.3).ok);
  I(0, 0) = NAN;
  assert_false(onset_tie(I, z, 0.3).ok);
  assert_false(onset_tie(Eigen::Matrix3d::Constant(NAN), z, 0.3).ok);
}

// Seed 7, trial 161: 0.1 Hz, a 0.03 deg nutation from the start (115 arcsec
// against 15.7 arcsec noise) and a 1.1 deg one after the event.  Windows
// of a spin period hold two samples, and the event's nutation raises their
// noise estimate to 50 arcsec, so the windows do not show the first
// nutation; unfitted, it passed for noise (32.5 arcsec estimated).
static void initial_nutation_fitted_at_low_rate(void** state) {
  (void)state;
  SimResult r;
  TrialSpec t;
  const Estimate e = development_trial(161, &r, &t);
  assert_true(t.sim.rate_hz == 0.1 && t.sim.initial_nutation_deg > 0);
  check_fit(e, r, t, "initial", 0);
}

// Seed 7, trial 196: 0.1 Hz, the event's nutation seen in ten samples
// before a 290 s gap.  Its decay time guessed from the windows (20 s)
// left too few samples to fit and the term was dropped; its residuals
// then passed for noise (179 arcsec estimated for 26.4).  A fresh start
// at a quarter of the segment fits it.
static void event_nutation_fitted_after_a_failed_start(void** state) {
  (void)state;
  SimResult r;
  TrialSpec t;
  const Estimate e = development_trial(196, &r, &t);
  assert_true(t.sim.rate_hz == 0.1 && !t.sim.gaps.empty());
  check_fit(e, r, t, "event", 1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(severed_onset_as_the_tie_says),
      cmocka_unit_test(undeployed_onset_as_the_tie_says),
      cmocka_unit_test(tie_refuses_what_it_cannot_use),
      cmocka_unit_test(initial_nutation_fitted_at_low_rate),
      cmocka_unit_test(event_nutation_fitted_after_a_failed_start),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
