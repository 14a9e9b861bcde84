#include "attitude/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "attitude/geometry.hpp"

namespace boomtab::att {

namespace {

void check_options(const Spacecraft& sc, const SimOptions& o) {
  auto bad = [](const std::string& m) { throw InputError("simulate-attitude: " + m); };
  if (!(o.fuel >= 0 && o.fuel <= 1)) bad("--fuel: must be in [0, 1]");
  if (!(o.duration_s > 0 && std::isfinite(o.duration_s))) bad("--duration: must be > 0");
  if (!(o.rate_hz > 0 && o.rate_hz <= 1000)) bad("--rate-hz: must be in (0, 1000]");
  if (!(o.jitter_s >= 0 && o.jitter_s <= 0.1 / o.rate_hz))
    bad("--jitter-s: must be in [0, 0.1 / rate] (time tags must stay in order)");
  if (!(o.spin_rpm > 0 && o.spin_rpm <= 60)) bad("--spin-rpm: must be in (0, 60]");
  if (!(o.tau_s > 0 && std::isfinite(o.tau_s))) bad("--tau-s: must be > 0");
  if (!(o.sigma_arcsec >= 0 && o.sigma_arcsec < 3600)) bad("--sigma-arcsec: must be in [0, 3600)");
  if (!(o.misalign_arcsec >= 0 && o.misalign_arcsec < 3600))
    bad("--misalign-arcsec: must be in [0, 3600)");
  if (o.has_event && !(o.event_time_s > 0 && o.event_time_s < o.duration_s))
    bad("--event: the event time must be inside (0, duration)");
  if (o.has_kick && !(o.kick_time_s >= 0 && o.kick_time_s < o.duration_s))
    bad("--kick-time: must be inside [0, duration)");
  if (o.has_kick && !(o.kick_deg > 0 && o.kick_deg < 30)) bad("--kick-deg: must be in (0, 30)");
  if (!(o.initial_nutation_deg >= 0 && o.initial_nutation_deg < 30))
    bad("--initial-nutation-deg: must be in [0, 30)");
  if (!(o.gyro_noise_rad_s >= 0 && o.gyro_bias_rad_s >= 0)) bad("gyro noise and bias must be >= 0");
  if (!(o.sign_flip_prob >= 0 && o.sign_flip_prob <= 1)) bad("--sign-flips: must be in [0, 1]");
  for (const auto& g : o.gaps)
    if (!(g.length_s > 0 && std::isfinite(g.start_s))) bad("--gap: length must be > 0");
  if (o.before.booms.size() != sc.booms.size() ||
      (o.has_event && o.after.booms.size() != sc.booms.size()))
    bad("a state has the wrong number of booms");
}

PhaseTruth phase_of(const Spacecraft& sc, const State& st, double start) {
  const MassProps mp = solve(sc, st);
  PhaseTruth p;
  p.start_s = start;
  p.state = st;
  p.inertia = mp.inertia;
  p.moments = mp.moments;
  p.mpa = mp.mpa;
  return p;
}

// Does the event let the severed pieces go (rates continuous) or keep the
// wire on board (momentum continuous)?
bool event_conserves_momentum(const State& before, const State& after) {
  bool any = false;
  for (size_t k = 0; k < after.booms.size(); ++k) {
    if (after.booms[k].fraction == before.booms[k].fraction &&
        after.booms[k].mode == before.booms[k].mode)
      continue;
    if (after.booms[k].mode == BoomMode::Severed) return false;
    any = true;
  }
  return any;
}

Eigen::Matrix3d body_part(const Phase& p) {
  return p.inertia - p.damper.inertia * p.damper.axis * p.damper.axis.transpose();
}

// Angular-momentum impulse |h| tan(angle) perpendicular to `mpa`, direction
// `dir` in the MPA's tangent plane; acts on the body, not the rotor.
void kick(const Phase& p, BodyState& x, const Eigen::Vector3d& mpa, double angle_deg,
          double dir_deg) {
  const TangentFrame tf(mpa);
  const double d = dir_deg / kDegPerRad;
  const Eigen::Vector3d u = std::cos(d) * tf.e1 + std::sin(d) * tf.e2;
  const Eigen::Vector3d dh = momentum_body(p, x).norm() * std::tan(angle_deg / kDegPerRad) * u;
  x.w += body_part(p).inverse() * dh;
}

std::vector<double> sample_times(const SimOptions& o, std::mt19937_64& rng) {
  std::normal_distribution<double> jit(0.0, 1.0);
  const double dt = 1.0 / o.rate_hz;
  const long n = static_cast<long>(std::floor(o.duration_s * o.rate_hz));
  std::vector<double> t;
  t.reserve(n + 1);
  for (long k = 0; k <= n; ++k) {
    double tk = k * dt;
    if (o.jitter_s > 0) tk += std::clamp(o.jitter_s * jit(rng), -0.4 * dt, 0.4 * dt);
    if (tk < 0 || tk > o.duration_s) continue;
    bool in_gap = false;
    for (const auto& g : o.gaps)
      in_gap = in_gap || (tk >= g.start_s && tk < g.start_s + g.length_s);
    if (!in_gap) t.push_back(tk);
  }
  return t;
}

Eigen::Vector3d random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    const double a = n(rng), b = n(rng), c = n(rng);
    v = Eigen::Vector3d(a, b, c);
  } while (v.norm() < 1e-6);
  return v.normalized();
}

// A boom that stops deploying keeps its wire on board: the body's
// momentum is continuous and its rates jump (I2 w+ = I1 w-); the rotor's
// absolute rate is unchanged.
void keep_momentum(const Phase& from, const Phase& to, BodyState& x) {
  const Eigen::Vector3d& n = from.damper.axis;
  const double w_abs = n.dot(x.w) + x.s;
  x.w = body_part(to).inverse() * (body_part(from) * x.w);
  x.s = w_abs - n.dot(x.w);
}

// What the sensors report at time ts for the true state x: the star
// tracker's quaternion (misaligned, noisy, q_w >= 0 unless flipped) and
// the gyro's rates (bias and noise).
// The distributions are the caller's: one stream of draws for the whole
// file (std::normal_distribution keeps the second value of a pair).
SimSample measure(const SimOptions& o, const SimTruth& tr, double ts, const BodyState& x,
                  std::mt19937_64& rng, std::normal_distribution<double>& gauss,
                  std::uniform_real_distribution<double>& uni) {
  SimSample s;
  s.t = ts;
  s.x = x;
  s.x.q.normalize();
  const Eigen::Vector3d dth(gauss(rng), gauss(rng), gauss(rng));
  Quaterniond qm =
      s.x.q * tr.misalignment * quat_from_rotvec(dth * (o.sigma_arcsec / kArcsecPerRad));
  if (qm.w() < 0) qm.coeffs() *= -1;
  if (o.sign_flip_prob > 0 && uni(rng) < o.sign_flip_prob) qm.coeffs() *= -1;
  s.measured.t = ts;
  s.measured.q = qm;
  if (o.gyro)
    s.measured.w = x.w + tr.gyro_bias +
                   o.gyro_noise_rad_s * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
  if (o.sigma_column) s.measured.sigma_arcsec = o.sigma_arcsec;
  if (o.fuel_column) s.measured.fuel = o.fuel;
  return s;
}

}  // namespace

SimResult simulate(const Spacecraft& sc, const SimOptions& o) {
  check_options(sc, o);
  SimResult r;
  SimTruth& tr = r.truth;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(0.0, 1.0);

  tr.phases.push_back(phase_of(sc, o.before, 0));
  if (o.has_event) tr.phases.push_back(phase_of(sc, o.after, o.event_time_s));
  const bool conserve = o.has_event && event_conserves_momentum(o.before, o.after);

  // The damper is designed for the phase whose nutation the file is about
  // (after the event, if any), at that phase's settled spin rate.
  const double W1 = o.spin_rpm * 2 * kPi / 60;
  const PhaseTruth& p0 = tr.phases.front();
  const PhaseTruth& pd = tr.phases.back();
  const double C0 = p0.moments(0), Cd = pd.moments(0);
  const double h_after = !o.has_event ? C0 * W1
                         : conserve   ? C0 * W1
                                      : (pd.inertia * p0.mpa).norm() * W1;
  tr.damper = design_damper(pd.inertia, h_after / Cd, o.tau_s);

  std::vector<Phase> ph;
  for (const auto& p : tr.phases) ph.push_back(Phase{p.inertia, tr.damper});

  // Initial state: steady spin about the first MPA, which points along a
  // random inertial direction, at a random spin phase.
  BodyState x;
  x.w = W1 * p0.mpa;
  const Eigen::Vector3d H_dir = random_unit(rng);
  x.q = Quaterniond::FromTwoVectors(p0.mpa, H_dir) *
        Quaterniond(Eigen::AngleAxisd(2 * kPi * uni(rng), p0.mpa));
  if (o.initial_nutation_deg > 0) kick(ph[0], x, p0.mpa, o.initial_nutation_deg, 360 * uni(rng));

  tr.misalignment = quat_from_rotvec(Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)) *
                                     (o.misalign_arcsec / kArcsecPerRad));
  if (o.gyro) tr.gyro_bias = random_unit(rng) * o.gyro_bias_rad_s;
  for (auto& p : tr.phases) p.mpa_measured = tr.misalignment.conjugate() * p.mpa;

  const std::vector<double> times = sample_times(o, rng);
  r.samples.reserve(times.size());
  size_t phase = 0;
  auto integ = std::make_unique<Integrator>(ph[0], o.tol);
  tr.phases[0].h_inertial = momentum_inertial(ph[0], x);
  double t = 0;
  bool kicked = !o.has_kick, switched = !o.has_event;
  for (double ts : times) {
    // Instants (kick, event) up to this sample, in time order.
    for (;;) {
      const double tk = kicked ? INFINITY : o.kick_time_s;
      const double te = switched ? INFINITY : o.event_time_s;
      const double next = std::min(tk, te);
      if (next > ts) break;
      integ->advance(x, t, next);
      t = next;
      if (tk <= te) {
        kick(ph[phase], x, tr.phases[phase].mpa, o.kick_deg, o.kick_dir_deg);
        kicked = true;
      } else {
        if (conserve) keep_momentum(ph[0], ph[1], x);
        phase = 1;
        switched = true;
      }
      integ = std::make_unique<Integrator>(ph[phase], o.tol);
      tr.phases[phase].h_inertial = momentum_inertial(ph[phase], x);
    }
    integ->advance(x, t, ts);
    t = ts;
    r.samples.push_back(measure(o, tr, ts, x, rng, gauss, uni));
  }
  // A phase no sample reached (event in a trailing gap) keeps h = 0 and is
  // described at the predicted momentum.
  for (size_t k = 0; k < tr.phases.size(); ++k) {
    auto& p = tr.phases[k];
    const double h = p.h_inertial.norm() > 0 ? p.h_inertial.norm() : h_after;
    p.spin_settled_rpm = h / p.moments(0) * 60 / (2 * kPi);
    p.modes = linear_modes(p.inertia, tr.damper, h / p.moments(0));
  }
  tr.samples = r.samples.size();
  return r;
}

std::string sim_att_text(const SimResult& r, const SimOptions& o) {
  std::vector<AttRow> rows;
  rows.reserve(r.samples.size());
  for (const auto& s : r.samples) rows.push_back(s.measured);
  AttWriteOptions w;
  w.iso_time = o.iso_time;
  w.epoch = o.iso_time ? o.epoch : 0;
  w.gyro = o.gyro;
  w.sigma = o.sigma_column;
  w.fuel = o.fuel_column;
  w.comment = {"boomtab.att/1 written by boomtab simulate-attitude (seed " +
               std::to_string(o.seed) + ")"};
  return write_att_text(rows, w);
}

nlohmann::json sim_truth_json(const Spacecraft& sc, const SimResult& r, const SimOptions& o) {
  auto v3 = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  const SimTruth& tr = r.truth;
  nlohmann::json j;
  j["format"] = "boomtab.att-truth/1";
  j["spacecraft"] = sc.name;
  j["spacecraft_hash"] = spacecraft_hash(sc);
  j["fuel_fraction"] = o.fuel;
  j["seed"] = o.seed;
  j["samples"] = tr.samples;
  j["rate_hz"] = o.rate_hz;
  j["duration_s"] = o.duration_s;
  j["epoch"] = o.iso_time ? nlohmann::json(o.epoch) : nlohmann::json(0.0);
  j["sigma_arcsec"] = o.sigma_arcsec;
  j["tau_chosen_s"] = o.tau_s;
  j["damper"] = {
      {"axis", v3(tr.damper.axis)}, {"inertia_kgm2", tr.damper.inertia}, {"c_nms", tr.damper.c}};
  j["event_time_s"] = o.has_event ? nlohmann::json(o.event_time_s) : nlohmann::json(nullptr);
  j["kick"] =
      o.has_kick
          ? nlohmann::json(
                {{"time_s", o.kick_time_s}, {"deg", o.kick_deg}, {"dir_deg", o.kick_dir_deg}})
          : nlohmann::json(nullptr);
  j["initial_nutation_deg"] = o.initial_nutation_deg;
  const Eigen::AngleAxisd aa(tr.misalignment);
  j["misalignment_rotvec_arcsec"] = v3(aa.axis() * aa.angle() * kArcsecPerRad);
  j["gyro"] =
      o.gyro
          ? nlohmann::json({{"noise_rad_s", o.gyro_noise_rad_s}, {"bias_rad_s", v3(tr.gyro_bias)}})
          : nlohmann::json(nullptr);
  nlohmann::json gaps = nlohmann::json::array();
  for (const auto& g : o.gaps) gaps.push_back({g.start_s, g.length_s});
  j["gaps"] = gaps;
  j["phases"] = nlohmann::json::array();
  for (const auto& p : tr.phases) {
    nlohmann::json f = nlohmann::json::array(), und = nlohmann::json::array();
    for (size_t k = 0; k < p.state.booms.size(); ++k) {
      f.push_back(p.state.booms[k].fraction);
      if (p.state.booms[k].mode == BoomMode::Undeployed) und.push_back(k + 1);
    }
    j["phases"].push_back({{"start_s", p.start_s},
                           {"booms", f},
                           {"undeployed", und},
                           {"mpa", v3(p.mpa)},
                           {"mpa_measured_frame", v3(p.mpa_measured)},
                           {"principal_moments_kgm2", v3(p.moments)},
                           {"h_inertial", v3(p.h_inertial)},
                           {"spin_settled_rpm", p.spin_settled_rpm},
                           {"tau_s", p.modes.tau_s},
                           {"nutation_rad_s", p.modes.nutation_rad_s},
                           {"damper_mode_rate_1_s", p.modes.damper_rate_1_s}});
  }
  return j;
}

}  // namespace boomtab::att
