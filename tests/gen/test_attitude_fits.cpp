// The nutation fits' model choice per segment (gen/attitude/estimate.cpp):
// two trials of validate-attitude's development seed 7 at 0.1 Hz where a
// nutation was left out of its segment and its residuals passed for noise,
// an event under a larger nutation (seed 7) and a small pulse the windows
// missed (seed 11; below).  Each nutation must be fitted at the simulator's frequency
// (1e-3 rad/s) and decay time (10 %), and the noise estimated within 10 %
// of the simulator's.
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "attitude/estimate.hpp"
#include "attitude/geometry.hpp"
#include "attitude/simulate.hpp"
#include "attitude/validate.hpp"
#include "attitude/validate_trial.hpp"
#include "model/solver.hpp"
#include "model/spacecraft.hpp"

#include "bt_test.h"

using namespace boomtab;
using namespace boomtab::att;

namespace {}  // namespace

// Trial `index` of validate-attitude's development seed `seed` (7 unless
// given), estimated as the validation does (the spacecraft intact at the
// nominal fuel known).
Estimate development_trial(int index, SimResult* r, TrialSpec* spec,
                           TrialKind kind = TrialKind::Break, unsigned long long seed = 7) {
  ValidateOptions vo;
  vo.seed = seed;
  const std::vector<Spacecraft> sc{default_spacecraft(),
                                   load_spacecraft("tests/data/spacecraft/cluster-like.json")};
  *spec = draw_trial(vo, sc, kind, index);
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

// Seed 7, trial 94: 1 Hz, a 0.27 deg nutation from the start (decay time
// 1745 s, 270 arcsec left at the event) and a sphere break at 2261.6 s that
// moves the MPA by 0.05 deg (131 sigma of the shift) and the nutation
// frequency by 0.3 %.  The event's own nutation does not show above the one
// already there, and the step scan leaves out windows with a large fitted
// nutation, so one nutation term was fitted across the event (its phase off
// by radians at the ends; chi2/dof 7.9) and no event was reported.  The
// break must be found within a spin period of the truth, its MPA shift
// within 3 sigma of the true one, and each side's nutation at that side's
// frequency.
static void event_under_a_larger_nutation_found(void** state) {
  (void)state;
  SimResult r;
  TrialSpec t;
  const Estimate e = development_trial(94, &r, &t);
  assert_true(t.sim.rate_hz == 1 && t.sim.initial_nutation_deg > 0);
  const auto& ph = r.truth.phases;
  print_message("%zu event(s), noise chi2/dof %.3f\n", e.events.size(), e.noise.chi2_per_dof);
  assert_int_equal(e.events.size(), 1);
  const Event& ev = e.events[0];
  const double period = 60 / ph[1].spin_settled_rpm;
  const double shift = std::acos(std::min(1.0, ph[0].mpa_measured.dot(ph[1].mpa_measured)));
  print_message("  at %.2f s (truth %.2f), shift %.5f +- %.5f deg (truth %.5f)\n", ev.time_s,
                t.sim.event_time_s, ev.shift_deg, ev.shift_sigma_deg, shift * 180 / M_PI);
  assert_near(ev.time_s, t.sim.event_time_s, period);
  assert_near(ev.shift_deg, shift * 180 / M_PI, 3 * ev.shift_sigma_deg);
  assert_int_equal(e.segments.size(), 2);
  const int k0 = nutation_of_kind(e, "initial"), k1 = nutation_of_kind(e, "event");
  assert_true(k0 >= 0 && k1 >= 0);
  assert_near(e.nutations[k0].frequency_rad_s, ph[0].modes.nutation_rad_s, 1e-4);
  assert_near(e.nutations[k1].frequency_rad_s, ph[1].modes.nutation_rad_s, 1e-4);
}

// Seed 11, kick file 10: 1 Hz, a 0.024 deg pulse (88 arcsec at the onset,
// decay time 900 s) in 29.6 arcsec of noise, no inertia change.  Each
// window of a spin period (12 s, shorter than the 20 s nutation period,
// so its own steady fit takes up part of the nutation) rose only a little:
// the first full one 0.1 under the single-window bar, the next ones behind
// a baseline the straddled window had raised.  Missed, the nutation passed
// for noise (36.9 arcsec estimated, sigma 1.23 x the Cramer-Rao bound).
// The sum over four windows finds it; it must be fitted as a pulse (no
// event) at the simulator's frequency and decay time, the noise within
// 10 %.
static void small_pulse_found_over_four_windows(void** state) {
  (void)state;
  SimResult r;
  TrialSpec t;
  const Estimate e = development_trial(10, &r, &t, TrialKind::Kick, 11);
  assert_true(t.sim.rate_hz == 1 && t.sim.kick_deg > 0.02 && t.sim.kick_deg < 0.03);
  assert_int_equal(e.events.size(), 0);
  check_fit(e, r, t, "pulse", 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(initial_nutation_fitted_at_low_rate),
      cmocka_unit_test(event_nutation_fitted_after_a_failed_start),
      cmocka_unit_test(event_under_a_larger_nutation_found),
      cmocka_unit_test(small_pulse_found_over_four_windows),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
