// `boomtab attitude` on telemetry from an independent simulator
// (tests/gen/xsim.hpp: a spherical viscous damper, GSL rkck, its own
// boomtab.att/1 writer), issue 13's "files made elsewhere, with a different
// integrator".  The simulator's physics first (H conserved, energy never
// rising, the body settling on the model's MPA, the decay time measured),
// then three files through the estimator as `boomtab attitude --spacecraft
// S --fuel F` runs it: one event within a spin period for the break, none
// for the quiet and the kick files, each segment's MPA within 3 sigma of
// the model's MPA of its boom state, the noise estimate within 15 %.
//
//   test_attitude_xsim                      the cmocka suite (make test)
//   test_attitude_xsim --xcheck [--seed S] [--breaks N] [--quiet N] [--kicks N]
//                                           more files, the goal lines
//                                           (make attitude-xcheck)
//   test_attitude_xsim --xcheck [--seed S] --dump break:N FILE
//                                           one of those files written to FILE,
//                                           with the estimator's text report
// C++ headers first: cmocka's macros (fail, ...) clash with libstdc++.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "attitude/att_file.hpp"
#include "attitude/estimate.hpp"
#include "attitude/report.hpp"
#include "model/solver.hpp"
#include "model/spacecraft.hpp"
#include "xsim.hpp"

#include "bt_test.h"

using namespace boomtab;

namespace {

constexpr double kDeg = 180 / M_PI;

enum class Kind { Break, Quiet, Kick };

struct Trial {
  Kind kind = Kind::Quiet;
  int index = 0;
  int sc = 0;  // 0: mms-like (default), 1: cluster-like
  int boom = -1;
  double x_m = NAN;
  xsim::Options o;
};

struct Outcome {
  bool ok = false;
  std::string error;
  int events = 0, segments = 0;
  double time_error_s = NAN, spin_period_s = 0;
  std::vector<double> z_total, z_random;  // per phase, per axis
  bool noise_estimated = true;
  double noise_arcsec[2] = {NAN, NAN};
  double shift_deg = NAN, shift_z = NAN;  // true MPA shift; against sqrt(2) max sigma_random
  long samples = 0;
  double seconds = 0;
  int nutations = 0;  // fitted by the estimator
  double chi2_per_dof = NAN;
};

// Gnomonic coordinates of v in a segment's frame (docs/attitude.md: mu and
// sigma are in the segment's tangent frame ref, e1, e2, OCS).
Eigen::Vector2d coords(const att::Segment& s, Eigen::Vector3d v) {
  if (v.dot(s.ref) < 0) v = -v;  // an axis: the MPA's sign is a convention
  const double z = v.dot(s.ref);
  return Eigen::Vector2d(v.dot(s.e1) / z, v.dot(s.e2) / z);
}

int segment_at(const att::Estimate& e, double t) {
  for (size_t k = 0; k < e.segments.size(); ++k)
    if (t <= e.segments[k].t_end || k + 1 == e.segments.size()) return static_cast<int>(k);
  return static_cast<int>(e.segments.size()) - 1;
}

// The file through the project's reader and estimator, as `boomtab attitude
// --att FILE --spacecraft S --fuel F` does (the spacecraft intact at the
// fuel: what an operator knows), default options otherwise.
Outcome run_trial(const Spacecraft& sc, const Trial& t, xsim::Result* keep = nullptr) {
  Outcome r;
  const auto t0 = std::chrono::steady_clock::now();
  r.spin_period_s = 60 / t.o.spin_rpm;
  try {
    xsim::Result sim = xsim::simulate(sc, t.o);
    const att::AttData d = att::read_att_text(sim.text, "xsim-" + std::to_string(t.index));
    att::EstimateOptions eo;
    eo.inertia = solve(sc, intact_state(sc, t.o.fuel)).inertia;
    const att::Estimate e = att::estimate_attitude(d, eo);
    r.samples = e.n_samples;
    r.events = static_cast<int>(e.events.size());
    r.segments = static_cast<int>(e.segments.size());
    const double off = sim.t_first;  // estimator times count from the first row
    if (t.kind == Kind::Break && r.events > 0) {
      r.time_error_s = INFINITY;
      for (const auto& v : e.events)
        r.time_error_s = std::min(r.time_error_s, std::abs(v.time_s - (t.o.t_event - off)));
    }
    double sig = 0;
    const auto& ph = sim.phases;
    for (size_t k = 0; k < ph.size(); ++k) {
      const double a = ph[k].start_s - off;
      const double b = k + 1 < ph.size() ? ph[k + 1].start_s - off : e.span_s;
      const att::Segment& s = e.segments[segment_at(e, 0.5 * (a + b))];
      const Eigen::Vector2d dv = coords(s, ph[k].mpa) - s.mu;
      for (int ax = 0; ax < 2; ++ax) {
        r.z_total.push_back(dv(ax) / (s.sigma_deg[ax] / kDeg));
        r.z_random.push_back(dv(ax) / (s.sigma_random_deg[ax] / kDeg));
      }
      sig = std::max({sig, s.sigma_random_deg[0], s.sigma_random_deg[1]});
    }
    if (ph.size() == 2) {
      r.shift_deg = std::acos(std::min(1.0, std::abs(ph[0].mpa.dot(ph[1].mpa)))) * kDeg;
      r.shift_z = r.shift_deg / (std::sqrt(2.0) * sig);
    }
    r.noise_estimated = e.noise.estimated;
    r.nutations = static_cast<int>(e.nutations.size());
    r.chi2_per_dof = e.noise.chi2_per_dof;
    r.noise_arcsec[0] = e.noise.sigma_arcsec[0];
    r.noise_arcsec[1] = e.noise.sigma_arcsec[1];
    r.ok = true;
    if (keep) *keep = std::move(sim);
  } catch (const std::exception& ex) {
    r.error = ex.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

xsim::Options base(const Spacecraft& sc, double fuel) {
  xsim::Options o;
  o.fuel = fuel;
  o.before = intact_state(sc, fuel);
  o.after = o.before;
  return o;
}

// Slope of ln(angle between the body-frame H and the MPA) over [t0, t1):
// -1 / tau of the nutation, from the noise-free motion.
double measured_tau(const xsim::Result& r, int phase, double t0, double t1) {
  const xsim::PhaseTruth& p = r.phases[phase];
  const Eigen::Matrix3d Ib = xsim::body_inertia(p, r.J);
  double S = 0, St = 0, Sy = 0, Stt = 0, Sty = 0;
  for (const auto& s : r.truth) {
    if (s.t < t0 || s.t >= t1) continue;
    const Eigen::Vector3d hb = (Ib * s.w + r.J * s.ws).normalized();
    const double y = std::log(std::acos(std::min(1.0, hb.dot(p.mpa))));
    S += 1, St += s.t, Sy += y, Stt += s.t * s.t, Sty += s.t * y;
  }
  return -(S * Stt - St * St) / (S * Sty - St * Sy);
}

double boom_length(const Spacecraft& sc, int b) {
  return sc.booms[b].parts.length();
}

// ------------------------------------------------------------ the suite

// The simulator itself: per phase the inertial H is constant and the energy
// never rises; at a severed-boom event H drops (the piece leaves with its
// momentum) and the body settles on the after state's MPA; the decay time
// is measured from the motion (the damper is not designed to a number).
void physics_of_the_spherical_damper(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  xsim::Options o = base(sc, 0.5);
  o.has_event = true;
  o.t_event = 300.37;
  o.after.booms[1].fraction = 0.5;  // severed at mid-boom
  o.duration_s = 7000;
  o.rate_hz = 0.2;
  o.sigma_arcsec = 0;
  const xsim::Result r = xsim::simulate(sc, o);
  assert_int_equal(r.phases.size(), 2);
  double hmax[2] = {0, 0}, erise = 0, hnorm[2] = {0, 0};
  Eigen::Vector3d h0[2];
  double e_prev = INFINITY;
  int prev_phase = 0;
  for (const auto& s : r.truth) {
    const Eigen::Matrix3d Ib = xsim::body_inertia(r.phases[s.phase], r.J);
    const Eigen::Vector3d h = xsim::momentum_inertial(Ib, r.J, s);
    const double en = xsim::energy(Ib, r.J, s);
    if (s.phase != prev_phase) e_prev = INFINITY;
    if (hnorm[s.phase] == 0) h0[s.phase] = h, hnorm[s.phase] = h.norm();
    hmax[s.phase] = std::max(hmax[s.phase], (h - h0[s.phase]).norm() / hnorm[s.phase]);
    if (std::isfinite(e_prev)) erise = std::max(erise, (en - e_prev) / en);
    e_prev = en, prev_phase = s.phase;
  }
  std::printf("xsim: inertial H, largest relative change: %.2e before, %.2e after the event\n",
              hmax[0], hmax[1]);
  std::printf("xsim: energy rise between samples, largest relative: %.2e\n", erise);
  assert_true(hmax[0] <= 1e-9);
  assert_true(hmax[1] <= 1e-9);
  assert_true(erise <= 1e-13);
  // The severed piece carried momentum away: |H| after < |H| before.
  assert_true(hnorm[1] < hnorm[0] * (1 - 1e-4));
  // Settled on the after state's MPA (H and w), which moved.
  const xsim::Sample& last = r.truth.back();
  const Eigen::Matrix3d Ib1 = xsim::body_inertia(r.phases[1], r.J);
  const Eigen::Vector3d hb = (Ib1 * last.w + r.J * last.ws).normalized();
  const double ang_h = std::atan2(hb.cross(r.phases[1].mpa).norm(), hb.dot(r.phases[1].mpa)) * kDeg;
  const double ang_w =
      std::atan2(last.w.cross(r.phases[1].mpa).norm(), last.w.dot(r.phases[1].mpa)) * kDeg;
  const double shift = std::acos(std::min(1.0, r.phases[0].mpa.dot(r.phases[1].mpa))) * kDeg;
  const double tau = measured_tau(r, 1, o.t_event + 200, o.t_event + 2500);
  std::printf(
      "xsim: settled %.0f s after the event: H %.2e deg, w %.2e deg from the MPA "
      "(MPA shift %.4f deg); J %.1f kg m^2, c %.2f N m s, measured tau %.1f s\n",
      o.duration_s - o.t_event, ang_h, ang_w, shift, r.J, r.c, tau);
  assert_true(shift > 0.01);
  assert_true(ang_h < 1e-5);
  assert_true(ang_w < 1e-5);
  assert_true(tau > 100 && tau < 1000);  // "a few hundred seconds"
}

// Break on boom 2 at mid-boom, ISO times, sign flips, a gap in the decay.
Trial break_trial(const Spacecraft& sc) {
  Trial t;
  t.kind = Kind::Break;
  t.index = 1;
  t.boom = 1;
  t.x_m = 0.5 * boom_length(sc, 1);
  t.o = base(sc, 0.4);
  t.o.has_event = true;
  t.o.t_event = 1500.37;
  t.o.after.booms[1].fraction = 0.5;
  t.o.duration_s = 4000;
  t.o.sigma_arcsec = 15;
  t.o.iso_time = true;
  t.o.sign_flip_prob = 0.05;
  t.o.gaps = {{2100, 200}};
  t.o.seed = 11;
  return t;
}

void check_common(const Trial& t, const Outcome& r) {
  if (!r.ok) bt_fail_msg(r.error.c_str(), __FILE__, __LINE__);
  for (size_t k = 0; k < r.z_total.size(); ++k) {
    std::printf("xsim %d: MPA error axis %zu: %.2f sigma (%.2f sigma_random)\n", t.index, k,
                r.z_total[k], r.z_random[k]);
    assert_true(std::abs(r.z_total[k]) < 3);
  }
  assert_true(r.noise_estimated);
  for (int a = 0; a < 2; ++a) {
    std::printf("xsim %d: noise axis %d: %.2f arcsec estimated, %.2f true\n", t.index, a,
                r.noise_arcsec[a], t.o.sigma_arcsec);
    assert_rel_near(r.noise_arcsec[a], t.o.sigma_arcsec, 0.15, 1);
  }
}

void break_found_within_a_spin_period(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  const Trial t = break_trial(sc);
  const Outcome r = run_trial(sc, t);
  check_common(t, r);
  std::printf("xsim %d: %d event(s), time error %.2f s (spin period %.1f s), shift %.4f deg\n",
              t.index, r.events, r.time_error_s, r.spin_period_s, r.shift_deg);
  assert_int_equal(r.events, 1);
  assert_true(r.time_error_s < r.spin_period_s);
  assert_int_equal(r.z_total.size(), 4);
}

void quiet_file_has_no_event(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  Trial t;
  t.index = 2;
  t.o = base(sc, 0.7);
  t.o.duration_s = 3000;
  t.o.sigma_arcsec = 10;
  t.o.gyro = true;
  t.o.gaps = {{800, 120}};
  t.o.seed = 12;
  const Outcome r = run_trial(sc, t);
  check_common(t, r);
  assert_int_equal(r.events, 0);
}

void kick_is_not_a_break(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  Trial t;
  t.kind = Kind::Kick;
  t.index = 3;
  t.o = base(sc, 0.2);
  t.o.has_kick = true;
  t.o.t_kick = 1200.6;
  t.o.kick_deg = 0.3;
  t.o.kick_dir_deg = 40;
  t.o.duration_s = 4000;
  t.o.sigma_arcsec = 20;
  t.o.sign_flip_prob = 0.05;
  t.o.iso_time = true;
  t.o.seed = 13;
  const Outcome r = run_trial(sc, t);
  check_common(t, r);
  assert_int_equal(r.events, 0);
}

// The writer's variations reach the reader: ISO times, sign flips, the gap.
void file_variations_are_read(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  Trial t = break_trial(sc);
  t.o.duration_s = 2600;
  const xsim::Result sim = xsim::simulate(sc, t.o);
  const att::AttData d = att::read_att_text(sim.text, "xsim-variations");
  assert_true(d.iso_time);
  assert_true(d.sign_flips > 0);
  assert_int_equal(static_cast<long>(d.size()), sim.rows);
  assert_int_equal(sim.rows, static_cast<long>(sim.truth.size()) - 200);
  assert_near(d.epoch, t.o.epoch_s, 1e-3);
  // Each row's quaternion is the truth within the noise (a 6-sigma bound per
  // sample over three axes), whatever the sign written.
  size_t j = 0;
  double worst = 0;
  for (const auto& s : sim.truth) {
    if (s.t >= 2100 && s.t < 2300) continue;
    const double c = std::abs(s.q.dot(d.q[j++]));
    worst = std::max(worst, 2 * std::acos(std::min(1.0, c)));
  }
  assert_true(worst * 206264.8 < 6 * std::sqrt(3.0) * t.o.sigma_arcsec);
}

// xcheck seed 2, break 6 (0.1 Hz, a 0.55 deg nutation at the event): the
// first placement put the boundary one sample late, so one sample of the
// nutation sat on the steady side of the fit the noise was estimated from
// (23.9 arcsec on one axis for 19.8 true) until the noise was re-estimated
// after the event-time scan moved the boundary.  Drawn by the xcheck's own
// draw (defined below).
Trial draw(const std::vector<Spacecraft>& scs, Kind kind, int index, uint64_t seed);

void noise_estimated_after_the_boundary_moves(void** state) {
  (void)state;
  const Spacecraft sc = default_spacecraft();
  const Trial t = draw({sc}, Kind::Break, 6, 2);
  assert_near(t.o.rate_hz, 0.1, 1e-12);
  const Outcome r = run_trial(sc, t);
  check_common(t, r);
  assert_int_equal(r.events, 1);
  assert_true(r.time_error_s < r.spin_period_s);
  for (int a = 0; a < 2; ++a) assert_rel_near(r.noise_arcsec[a], t.o.sigma_arcsec, 0.10, 1);
}

// ------------------------------------------------------------ --xcheck

const char* goal(bool met) {
  return met ? "met" : "MISSED";
}

void line(const char* what, double pct, size_t n, const char* g, bool met) {
  std::printf("%-62s %7.2f %% of %5zu  (goal %s) %s\n", what, pct, n, g, goal(met));
}

Trial draw(const std::vector<Spacecraft>& scs, Kind kind, int index, uint64_t seed) {
  std::mt19937_64 rng(seed * 1000003ull + static_cast<uint64_t>(kind) * 100000ull +
                      static_cast<uint64_t>(index));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Trial t;
  t.kind = kind;
  t.index = index;
  t.sc = scs.size() > 1 && index % 3 == 2 ? 1 : 0;
  const Spacecraft& sc = scs[t.sc];
  static const double kRates[] = {0.1, 0.2, 0.5, 1, 2, 5};
  const double fuel = 0.1 + 0.8 * u(rng);
  t.o = base(sc, fuel);
  t.o.rate_hz = kRates[index % 6];
  t.o.spin_rpm = 2 + 3 * u(rng);
  t.o.sigma_arcsec = 5 + 25 * u(rng);
  const double before = 1500 + 1500 * u(rng) + 0.37 / t.o.rate_hz;
  t.o.duration_s = before + 2400 + 1200 * u(rng);
  if (kind == Kind::Break) {
    const int nb = static_cast<int>(sc.booms.size());
    t.boom = index % nb;
    const BoomParts& bp = sc.booms[t.boom].parts;
    const int part = (index / nb) % static_cast<int>(bp.parts.size());
    const double a = bp.part_start(part), b = bp.part_start(part + 1);
    t.x_m = a + (b - a) * (0.05 + 0.9 * u(rng));
    t.o.has_event = true;
    t.o.t_event = before;
    t.o.after.booms[t.boom].fraction = t.x_m / bp.length();
  } else if (kind == Kind::Kick) {
    t.o.has_kick = true;
    t.o.t_kick = before;
    t.o.kick_deg = std::exp(std::log(0.02) + u(rng) * std::log(100.0));
    t.o.kick_dir_deg = 360 * u(rng);
  }
  t.o.gyro = u(rng) < 0.5;
  t.o.iso_time = u(rng) < 0.5;
  t.o.sign_flip_prob = u(rng) < 0.5 ? 0.05 : 0;
  t.o.sigma_column = u(rng) < 0.25;
  if (u(rng) < 0.5) {
    // A gap inside the decay (or elsewhere in a quiet file).
    const double start =
        kind == Kind::Quiet ? u(rng) * (t.o.duration_s - 600) : before + 200 + 400 * u(rng);
    t.o.gaps.push_back({start, 60 + 240 * u(rng)});
  }
  t.o.seed = rng();
  return t;
}

int xcheck(int argc, char** argv) {
  uint64_t seed = 20261225;
  int n_break = 40, n_quiet = 20, n_kick = 20;
  std::string dump_kind, dump_file;
  int dump_index = -1;
  for (int i = 2; i < argc; ++i) {
    auto num = [&](const char* name) {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", name);
        std::exit(2);
      }
      char* end = nullptr;
      const unsigned long long v = std::strtoull(argv[++i], &end, 10);
      if (!end || *end || v > 100000000ull) {
        std::fprintf(stderr, "%s: not a non-negative integer: %s\n", name, argv[i]);
        std::exit(2);
      }
      return v;
    };
    if (!std::strcmp(argv[i], "--seed"))
      seed = num("--seed");
    else if (!std::strcmp(argv[i], "--breaks"))
      n_break = static_cast<int>(num("--breaks"));
    else if (!std::strcmp(argv[i], "--quiet"))
      n_quiet = static_cast<int>(num("--quiet"));
    else if (!std::strcmp(argv[i], "--kicks"))
      n_kick = static_cast<int>(num("--kicks"));
    else if (!std::strcmp(argv[i], "--dump") && i + 2 < argc) {
      const std::string spec = argv[++i];
      dump_file = argv[++i];
      const size_t colon = spec.find(':');
      char* end = nullptr;
      dump_kind = spec.substr(0, colon);
      if (colon != std::string::npos)
        dump_index = static_cast<int>(std::strtol(spec.c_str() + colon + 1, &end, 10));
      if (colon == std::string::npos || !end || *end || dump_index < 0 ||
          (dump_kind != "break" && dump_kind != "quiet" && dump_kind != "kick")) {
        std::fprintf(stderr, "--dump: want break:N, quiet:N or kick:N and a file, got %s\n",
                     spec.c_str());
        return 2;
      }
    } else {
      std::fprintf(
          stderr,
          "unknown option %s (--seed S --breaks N --quiet N --kicks N --dump KIND:N FILE)\n",
          argv[i]);
      return 2;
    }
  }
  std::vector<Spacecraft> scs{default_spacecraft()};
  const char* other = "tests/data/spacecraft/cluster-like.json";
  if (std::filesystem::is_regular_file(other)) scs.push_back(load_spacecraft(other));
  if (!dump_file.empty()) {
    const Kind k = dump_kind == "break"   ? Kind::Break
                   : dump_kind == "quiet" ? Kind::Quiet
                                          : Kind::Kick;
    const Trial t = draw(scs, k, dump_index, seed);
    const xsim::Result sim = xsim::simulate(scs[t.sc], t.o);
    std::FILE* f = std::fopen(dump_file.c_str(), "wb");
    const bool written =
        f && std::fwrite(sim.text.data(), 1, sim.text.size(), f) == sim.text.size();
    if (f && std::fclose(f) != 0) f = nullptr;
    if (!f || !written) {
      std::fprintf(stderr, "--dump: cannot write %s\n", dump_file.c_str());
      return 1;
    }
    std::printf("%s %d written to %s (%ld rows; truth: MPA", dump_kind.c_str(), dump_index,
                dump_file.c_str(), sim.rows);
    for (const auto& p : sim.phases)
      std::printf(" from %.2f s [%.9f %.9f %.9f]", p.start_s, p.mpa(0), p.mpa(1), p.mpa(2));
    std::printf(")\n");
    att::EstimateOptions eo;
    eo.inertia = solve(scs[t.sc], intact_state(scs[t.sc], t.o.fuel)).inertia;
    const att::Estimate e = att::estimate_attitude(att::read_att_text(sim.text, dump_file), eo);
    std::printf("%s", att::estimate_text(e).c_str());
    return 0;
  }
  std::printf(
      "attitude-xcheck: %d break files, %d without an event, %d with a thruster pulse; "
      "simulator tests/gen/xsim.hpp (spherical damper, GSL rkck); %s; seed %llu\n\n",
      n_break, n_quiet, n_kick,
      scs.size() > 1 ? "every third on cluster-like, the rest on mms-like"
                     : "mms-like only (cluster-like not found)",
      static_cast<unsigned long long>(seed));
  size_t axes = 0, in3 = 0, in3r = 0, breaks = 0, timed = 0, det = 0, det_timed = 0;
  size_t quiet = 0, quiet_false = 0, kicks = 0, kick_false = 0, ran = 0, total = 0;
  size_t noise_n = 0, noise_ok = 0;
  long samples = 0;
  double secs = 0;
  std::vector<std::string> notes;
  auto describe = [&](const Trial& t) {
    char b[400];
    std::snprintf(b, sizeof b,
                  "%s %d (%s, fuel %.3f, %.2f Hz, %.1f rpm, noise %.1f\", %s%s%s%s, seed %llu",
                  t.kind == Kind::Break   ? "break"
                  : t.kind == Kind::Quiet ? "quiet"
                                          : "kick",
                  t.index, t.sc ? "cluster-like" : "mms-like", t.o.fuel, t.o.rate_hz, t.o.spin_rpm,
                  t.o.sigma_arcsec, t.o.gyro ? "gyro" : "no gyro", t.o.iso_time ? ", ISO" : "",
                  t.o.sign_flip_prob > 0 ? ", flips" : "", t.o.sigma_column ? ", sigma column" : "",
                  static_cast<unsigned long long>(t.o.seed));
    std::string s = b;
    if (t.kind == Kind::Break) {
      std::snprintf(b, sizeof b, "; boom %d at X = %.3f m (%s), event %.2f s", t.boom + 1, t.x_m,
                    scs[t.sc].booms[t.boom].parts.region_name(t.x_m).c_str(), t.o.t_event);
      s += b;
    }
    if (t.kind == Kind::Kick) {
      std::snprintf(b, sizeof b, "; pulse %.3f deg at %.2f s", t.o.kick_deg, t.o.t_kick);
      s += b;
    }
    for (const auto& g : t.o.gaps) {
      std::snprintf(b, sizeof b, "; gap %.0f s + %.0f s", g.first, g.second);
      s += b;
    }
    return s + ")";
  };
  const auto t_wall = std::chrono::steady_clock::now();
  const Kind kinds[] = {Kind::Break, Kind::Quiet, Kind::Kick};
  const int counts[] = {n_break, n_quiet, n_kick};
  for (int kk = 0; kk < 3; ++kk)
    for (int i = 0; i < counts[kk]; ++i) {
      const Trial t = draw(scs, kinds[kk], i, seed);
      const Outcome r = run_trial(scs[t.sc], t);
      ++total;
      samples += r.samples;
      secs += r.seconds;
      std::string bad;
      char b[200];
      if (!r.ok) {
        bad = "did not run: " + r.error;
      } else {
        ++ran;
        for (size_t k = 0; k < r.z_total.size(); ++k) {
          ++axes;
          in3 += std::abs(r.z_total[k]) <= 3;
          in3r += std::abs(r.z_random[k]) <= 3;
          if (std::abs(r.z_total[k]) > 3) {
            std::snprintf(b, sizeof b, "MPA error %.2f sigma (phase %zu axis %zu); ", r.z_total[k],
                          k / 2, k % 2);
            bad += b;
          }
        }
        if (!t.o.sigma_column) {
          ++noise_n;
          const bool ok = std::abs(r.noise_arcsec[0] / t.o.sigma_arcsec - 1) <= 0.15 &&
                          std::abs(r.noise_arcsec[1] / t.o.sigma_arcsec - 1) <= 0.15;
          noise_ok += ok;
          if (!ok) {
            std::snprintf(b, sizeof b, "noise %.1f\"/%.1f\" for %.1f\"; ", r.noise_arcsec[0],
                          r.noise_arcsec[1], t.o.sigma_arcsec);
            bad += b;
          }
        }
      }
      if (t.kind == Kind::Break) {
        ++breaks;
        const bool good = r.ok && r.events == 1 && r.time_error_s < r.spin_period_s;
        timed += good;
        const bool d = r.ok && r.shift_z >= 8;
        det += d;
        det_timed += d && good;
        if (r.ok && !good) {
          std::snprintf(b, sizeof b,
                        "%d event(s), time error %.1f s (spin period %.1f s), true "
                        "shift %.5f deg = %.1f sigma of the shift; ",
                        r.events, r.time_error_s, r.spin_period_s, r.shift_deg, r.shift_z);
          bad += b;
        }
      } else if (t.kind == Kind::Quiet) {
        ++quiet;
        quiet_false += !r.ok || r.events > 0;
      } else {
        ++kicks;
        kick_false += !r.ok || r.events > 0;
      }
      if (r.ok && t.kind != Kind::Break && r.events > 0) {
        std::snprintf(b, sizeof b, "%d false event(s); ", r.events);
        bad += b;
      }
      if (!bad.empty()) {
        std::snprintf(b, sizeof b, "estimator: %d segment(s), %d nutation(s), chi2/dof %.2f",
                      r.segments, r.nutations, r.chi2_per_dof);
        notes.push_back(describe(t) + ": " + bad + b);
      }
    }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_wall).count();
  auto pct = [](size_t a, size_t n) { return n ? 100.0 * a / n : 0.0; };
  const double p3 = pct(in3, axes), p3r = pct(in3r, axes);
  line("MPA errors within 3 sigma (per axis, reported sigma)", p3, axes, "99.73 +- 0.5",
       p3 >= 99.23);
  line("  random part within 3 sigma_random (no misalignment)", p3r, axes, "-", p3r >= 99.23);
  line("event time within one spin period (breaks)", pct(timed, breaks), breaks, ">= 99",
       pct(timed, breaks) >= 99);
  std::printf("  breaks with the true MPA shift >= 8 sigma of the shift (detectable): %zu of %zu\n",
              det, breaks);
  line("  event time within one spin period, detectable breaks", pct(det_timed, det), det, "-",
       pct(det_timed, det) >= 99);
  line("false events, files without an event", pct(quiet_false, quiet), quiet, "<= 0.5",
       pct(quiet_false, quiet) <= 0.5);
  line("false events, files with a pulse, no inertia change", pct(kick_false, kicks), kicks, "<= 1",
       pct(kick_false, kicks) <= 1);
  line("noise estimate within 15 % of the truth (no sigma column)", pct(noise_ok, noise_n), noise_n,
       "100", noise_ok == noise_n);
  line("trials that ran to the end", pct(ran, total), total, "100", ran == total);
  std::printf("\n%ld samples in %.1f s of trials; wall %.1f s on 1 thread\n", samples, secs, wall);
  if (!notes.empty()) {
    std::printf("\nfiles with a miss:\n");
    for (const auto& n : notes) std::printf("  %s\n", n.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && !std::strcmp(argv[1], "--xcheck")) return xcheck(argc, argv);
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(physics_of_the_spherical_damper),
      cmocka_unit_test(file_variations_are_read),
      cmocka_unit_test(break_found_within_a_spin_period),
      cmocka_unit_test(quiet_file_has_no_event),
      cmocka_unit_test(kick_is_not_a_break),
      cmocka_unit_test(noise_estimated_after_the_boundary_moves),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
