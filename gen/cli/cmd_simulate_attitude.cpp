// boomtab simulate-attitude: attitude telemetry (boomtab.att/1) of the
// spacecraft with a nutation damper, the inertia from the model in each
// boom state (gen/attitude/simulate.hpp), and a truth record.
#include <cmath>
#include <cstdio>

#include "attitude/iso_time.hpp"
#include "attitude/simulate.hpp"
#include "cli/common.hpp"
#include "cli/commands.hpp"
#include "io/files.hpp"

namespace boomtab::cli {

namespace {

struct Args {
  StateArgs state;
  att::SimOptions sim;
  double event = NAN, kick_time = NAN;
  std::vector<std::string> gaps;
  std::string out, truth, epoch;
  bool iso = false;
  double gyro_bias_deg_h = NAN;
};

std::vector<att::Gap> parse_gaps(const std::vector<std::string>& items) {
  std::vector<att::Gap> g;
  for (const auto& s : items) {
    const std::vector<double> v = parse_list(s, "--gap");
    if (v.size() != 2 || !(v[1] > 0))
      throw InputError("--gap: give START,LENGTH in seconds with LENGTH > 0 (got \"" + s + "\")");
    g.push_back({v[0], v[1]});
  }
  return g;
}

void run(Args& a) {
  const Spacecraft sc = a.state.spacecraft();
  att::SimOptions& o = a.sim;
  o.fuel = a.state.fuel;
  o.before = intact_state(sc, o.fuel);
  const bool shortened = !a.state.booms.empty() || !a.state.undeployed.empty();
  o.has_event = !std::isnan(a.event);
  if (shortened && !o.has_event)
    throw InputError(
        "simulate-attitude: --booms/--undeployed describe the state after --event; "
        "give --event TIME");
  if (o.has_event) {
    if (!shortened) throw InputError("simulate-attitude: --event needs --booms (the state after)");
    o.event_time_s = a.event;
    o.after = a.state.state(sc);
  }
  o.has_kick = !std::isnan(a.kick_time) || o.kick_deg > 0;
  if (o.has_kick && (std::isnan(a.kick_time) || !(o.kick_deg > 0)))
    throw InputError("simulate-attitude: a thruster pulse needs both --kick-deg and --kick-time");
  if (o.has_kick) o.kick_time_s = a.kick_time;
  o.gaps = parse_gaps(a.gaps);
  if (!std::isnan(a.gyro_bias_deg_h)) o.gyro_bias_rad_s = a.gyro_bias_deg_h / 3600 / kDeg;
  o.iso_time = a.iso;
  if (!a.epoch.empty()) {
    std::string why;
    if (!att::parse_iso8601(a.epoch, &o.epoch, &why)) throw InputError("--epoch: " + why);
    o.iso_time = true;
  }
  const att::SimResult r = att::simulate(sc, o);
  io::write_file_atomic(a.out, att::sim_att_text(r, o));
  if (!a.truth.empty())
    io::write_file_atomic(a.truth, att::sim_truth_json(sc, r, o).dump(2) + "\n");
  std::fprintf(stderr, "simulate-attitude: %zu samples to %s (tau %.6g s chosen", r.samples.size(),
               a.out.c_str(), o.tau_s);
  for (const auto& p : r.truth.phases)
    std::fprintf(stderr, "; phase at %.6g s: tau %.6g s, nutation %.4g rad/s", p.start_s,
                 p.modes.tau_s, p.modes.nutation_rad_s);
  std::fprintf(stderr, ")\n");
}

}  // namespace

void add_simulate_attitude(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "simulate-attitude",
      "Attitude telemetry (boomtab.att/1) of the spacecraft with a nutation damper, with an "
      "optional event and thruster pulse");
  auto a = std::make_shared<Args>();
  a->state.add_to(sub, /*require_fuel=*/true);
  att::SimOptions& o = a->sim;
  sub->add_option("--event", a->event,
                  "event time, s: the booms become --booms/--undeployed (default: no event)")
      ->check(finite());
  sub->add_option("--kick-deg", o.kick_deg,
                  "thruster pulse: nutation half-angle it excites, deg (default: no pulse)")
      ->check(finite());
  sub->add_option("--kick-time", a->kick_time, "thruster pulse time, s (default: no pulse)")
      ->check(finite());
  sub->add_option("--kick-dir-deg", o.kick_dir_deg,
                  "direction of the pulse's momentum in the MPA's tangent plane, deg")
      ->capture_default_str()
      ->check(finite());
  sub->add_option("--initial-nutation-deg", o.initial_nutation_deg,
                  "nutation half-angle present at the start, deg")
      ->capture_default_str();
  sub->add_option("--duration", o.duration_s, "file length, s")->capture_default_str();
  sub->add_option("--rate-hz", o.rate_hz, "sample rate, Hz")->capture_default_str();
  sub->add_option("--jitter-s", o.jitter_s, "1-sigma jitter of the time tags, s")
      ->capture_default_str();
  sub->add_option("--spin-rpm", o.spin_rpm, "spin rate at the start, rpm")->capture_default_str();
  sub->add_option("--tau-s", o.tau_s,
                  "chosen nutation decay time constant (amplitude e-folding), s; the damper is "
                  "designed for it in the last phase")
      ->capture_default_str();
  sub->add_option("--sigma-arcsec", o.sigma_arcsec, "star tracker noise, 1-sigma per axis, arcsec")
      ->capture_default_str();
  sub->add_option("--misalign-arcsec", o.misalign_arcsec,
                  "star tracker alignment error, 1-sigma per axis (one draw per file), arcsec")
      ->capture_default_str();
  sub->add_flag("--gyro", o.gyro, "write gyro rates w_x, w_y, w_z");
  sub->add_option("--gyro-noise", o.gyro_noise_rad_s, "gyro noise, 1-sigma per axis, rad/s")
      ->capture_default_str();
  sub->add_option("--gyro-bias-deg-h", a->gyro_bias_deg_h,
                  "gyro bias magnitude (random direction), deg/h (default 1.03)");
  sub->add_option("--gap", a->gaps, "no samples in START,LENGTH (s); repeatable")->take_all();
  sub->add_option("--sign-flips", o.sign_flip_prob,
                  "probability of writing -q instead of q (q_w >= 0 otherwise)")
      ->capture_default_str();
  sub->add_flag("--sigma-column", o.sigma_column, "write sigma_arcsec on every row");
  sub->add_flag("--fuel-column", o.fuel_column, "write fuel_fraction on every row");
  sub->add_flag("--iso-time", a->iso, "ISO 8601 time tags (from --epoch)");
  sub->add_option("--epoch", a->epoch, "ISO 8601 time of t = 0 (implies --iso-time)");
  sub->add_option("--seed", o.seed, "random seed")->capture_default_str();
  sub->add_option("--out", a->out, "telemetry file to write (boomtab.att/1)")->required();
  sub->add_option("--truth", a->truth, "truth record to write (JSON)");
  sub->callback([a] { run(*a); });
}

}  // namespace boomtab::cli
