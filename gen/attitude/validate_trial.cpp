#include "attitude/validate_trial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "attitude/estimate.hpp"
#include "attitude/geometry.hpp"
#include "attitude/locate_input.hpp"
#include "tables/build_table.hpp"
#include "tables/table_write.hpp"

namespace boomtab::att {

namespace {

constexpr double kRates[] = {0.1, 0.2, 0.5, 1, 2, 5, 10};
constexpr double kShortRates[] = {0.5, 1, 2};

// Where the tip hardware begins: after the last cylinder (the probe and the
// wire leading to it), or the last part when there is no cylinder.
double tip_start(const BoomParts& bp) {
  size_t k = bp.parts.size() - 1;
  for (size_t i = 0; i + 1 < bp.parts.size(); ++i)
    if (bp.parts[i].kind == PartKind::Cylinder) k = i + 1;
  return bp.part_start(k);
}

void draw_gaps(std::mt19937_64& rng, TrialSpec& t, double spin_period) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SimOptions& m = t.sim;
  const double ev = m.has_event ? m.event_time_s : m.has_kick ? m.kick_time_s : -1e9;
  if (ev > 0 && u(rng) < 0.7)  // one inside the nutation decay
    m.gaps.push_back({ev + 3 * spin_period + u(rng) * 1.5 * m.tau_s, 30 + 570 * u(rng)});
  const int more = static_cast<int>(u(rng) * 3);
  for (int k = 0; k < more; ++k) {
    const double len = 30 + 570 * u(rng), start = u(rng) * (m.duration_s - len);
    // Not over the event itself (its time could not be told better than the gap).
    if (start + len > ev - 3 * spin_period && start < ev + 3 * spin_period) continue;
    m.gaps.push_back({start, len});
  }
}

}  // namespace

TrialSpec draw_trial(const ValidateOptions& o, const std::vector<Spacecraft>& sc, TrialKind kind,
                     int index) {
  std::mt19937_64 rng(o.seed * 1000003ull + static_cast<unsigned long long>(kind) * 100000ull +
                      static_cast<unsigned long long>(index));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  TrialSpec t;
  t.kind = kind;
  t.sc = o.other_every > 0 && index % o.other_every == o.other_every - 1 ? 1 : 0;
  const Spacecraft& s = sc[t.sc];
  SimOptions& m = t.sim;
  t.fuel_nominal = (1 + (index * 7) % 9) / 10.0;
  t.fuel_sigma = index % 2 ? 0.01 : 0;
  m.fuel = std::clamp(t.fuel_nominal + t.fuel_sigma * g(rng), 0.0, 1.0);
  m.before = intact_state(s, m.fuel);
  m.after = m.before;
  m.spin_rpm = 2 + 3 * u(rng);
  m.tau_s = o.short_run ? 300 : std::exp(std::log(300.0) + u(rng) * std::log(2000.0 / 300));
  m.rate_hz = o.short_run ? kShortRates[index % 3] : kRates[index % 7];
  m.jitter_s = 0.02 / m.rate_hz;
  m.sigma_arcsec = 5 + 25 * u(rng);
  m.misalign_arcsec = 3.6;  // the default alignment floor, 0.001 deg
  const double before = o.short_run ? 1200 : 1800 + 3600 * u(rng);
  const double after = o.short_run ? 1500 : std::max(1800.0, m.tau_s * (2.5 + 3.5 * u(rng)));
  m.duration_s = before + after;
  if (kind == TrialKind::Break) {
    const int nb = static_cast<int>(s.booms.size());
    const BoomParts& bp = s.booms[index % nb].parts;
    t.boom = index % nb;
    t.part = (index / nb) % static_cast<int>(bp.parts.size());
    const double a = bp.part_start(t.part), b = bp.part_start(t.part + 1);
    t.x = a + (b - a) * (1e-6 + (1 - 2e-6) * u(rng));
    t.mode = (index / nb) / static_cast<int>(bp.parts.size()) % 4 == 3 ? BoomMode::Undeployed
                                                                       : BoomMode::Severed;
    m.has_event = true;
    m.event_time_s = before;
    m.after.booms[t.boom] = {t.x / bp.length(), t.mode};
  } else if (kind == TrialKind::Kick) {
    m.has_kick = true;
    m.kick_time_s = before;
    m.kick_deg = std::exp(std::log(0.02) + u(rng) * std::log(2 / 0.02));
    m.kick_dir_deg = 360 * u(rng);
  }
  if (u(rng) < 0.25) m.initial_nutation_deg = std::exp(std::log(0.01) + u(rng) * std::log(50.0));
  m.gyro = u(rng) < 0.5;
  m.iso_time = u(rng) < 0.5;
  m.sign_flip_prob = u(rng) < 0.5 ? 0.2 : 0;
  m.sigma_column = u(rng) < 0.25;
  draw_gaps(rng, t, 60 / m.spin_rpm);
  m.seed = rng();
  return t;
}

const TableCache::Entry& TableCache::get(int sc, int node) {
  std::lock_guard<std::mutex> lock(mu_);
  if (e_.size() < sc_.size()) e_.resize(sc_.size());
  auto& row = e_[sc];
  if (row.size() < 11) row.resize(11);
  if (!row[node]) {
    auto e = std::make_unique<Entry>();
    const std::vector<uint8_t> b = table_bytes(build_table(sc_[sc], node / 10.0, GenOptions{}));
    e->bytes.assign(b.begin(), b.end());
    const int rc = bt_table_load(&e->t, e->bytes.data(), e->bytes.size());
    if (rc != BT_OK)
      throw std::runtime_error("validate-attitude: table does not load: " +
                               std::string(bt_strerror(rc)));
    row[node] = std::move(e);
  }
  return *row[node];
}

std::vector<const bt_table*> TableCache::around(int sc, double fuel, double* budget_rad) {
  const int node = static_cast<int>(std::lround(fuel * 10));
  std::vector<const bt_table*> out;
  *budget_rad = 0;
  for (int k = std::max(0, node - 1); k <= std::min(10, node + 1); ++k) {
    const Entry& e = get(sc, k);
    out.push_back(&e.t);
    *budget_rad = std::max(*budget_rad, e.t.budget.tilt_deg / kDegPerRad);
  }
  return out;
}

namespace {

// The segment holding time t (estimator's clock).
int segment_at(const Estimate& e, double t) {
  for (size_t k = 0; k < e.segments.size(); ++k)
    if (t <= e.segments[k].t_end || k + 1 == e.segments.size()) return static_cast<int>(k);
  return static_cast<int>(e.segments.size()) - 1;
}

// Coordinates of v in segment s's own frame (those of its mu and sigma).
Eigen::Vector2d coords(const Segment& s, const Eigen::Vector3d& v) {
  const double z = v.dot(s.ref);
  return Eigen::Vector2d(v.dot(s.e1) / z, v.dot(s.e2) / z);
}

void check_segments(const SimResult& sim, const Estimate& e, double offset, TrialResult* r) {
  const auto& ph = sim.truth.phases;
  r->segmented_right = e.segments.size() == ph.size();
  for (size_t k = 0; k < ph.size(); ++k) {
    const double t0 = ph[k].start_s - offset;
    const double t1 = k + 1 < ph.size() ? ph[k + 1].start_s - offset : e.span_s;
    const Segment& s = e.segments[segment_at(e, 0.5 * (t0 + t1))];
    const Eigen::Vector2d dt = coords(s, ph[k].mpa) - s.mu;
    const Eigen::Vector2d dr = coords(s, ph[k].mpa_measured) - s.mu;
    SegmentCheck c;
    for (int a = 0; a < 2; ++a) {
      c.z_total[a] = dt(a) / (s.sigma_deg[a] / kDegPerRad);
      c.z_random[a] = dr(a) / (s.sigma_random_deg[a] / kDegPerRad);
      if (r->segmented_right) c.crb_ratio[a] = s.sigma_random_deg[a] / s.crb_deg[a];
    }
    r->seg.push_back(c);
  }
  if (ph.size() == 2) {
    double sig = 0;
    for (size_t k = 0; k < ph.size(); ++k) {
      const double t0 = ph[k].start_s - offset;
      const double t1 = k + 1 < ph.size() ? ph[k + 1].start_s - offset : e.span_s;
      const Segment& s = e.segments[segment_at(e, 0.5 * (t0 + t1))];
      sig = std::max({sig, s.sigma_random_deg[0], s.sigma_random_deg[1]});
    }
    r->shift_deg = angle_rad(ph[0].mpa, ph[1].mpa) * kDegPerRad;
    r->shift_z = r->shift_deg / (std::sqrt(2.0) * sig);
  }
}

void check_locate(const TrialSpec& t, const Estimate& e, TableCache& tables, TrialResult* r) {
  const LocateInput li = locate_input(e);
  double budget = 0;
  const std::vector<const bt_table*> tb = tables.around(t.sc, t.fuel_nominal, &budget);
  bt_locate_options o;
  bt_locate_options_init(&o);
  o.mpa_sigma_rad = li.sigma_deg / kDegPerRad;
  o.fuel_fraction = t.fuel_nominal;
  o.fuel_sigma = t.fuel_sigma;
  o.model_sigma_rad = budget;
  bt_locate_result lr;
  const int rc = bt_locate(tb.data(), static_cast<uint32_t>(tb.size()), li.before.data(),
                           li.after[0].data(), &o, &lr);
  if (rc != BT_OK && rc != BT_E_NO_FIT) return;
  r->located = true;
  double pb[BT_MAX_BOOMS] = {0};
  for (uint32_t c = 0; c < lr.n_candidates; ++c)
    pb[lr.candidate[c].boom] += lr.candidate[c].probability;
  int best = 0;
  for (int k = 1; k < static_cast<int>(BT_MAX_BOOMS); ++k)
    if (pb[k] > pb[best]) best = k;
  r->boom_right = best == t.boom && pb[best] > lr.no_break_probability;
  const uint32_t mode = t.mode == BoomMode::Severed ? BT_MODE_SEVERED : BT_MODE_UNDEPLOYED;
  for (uint32_t c = 0; c < lr.n_candidates; ++c) {
    const auto& cd = lr.candidate[c];
    if (static_cast<int>(cd.boom) != t.boom || cd.mode != mode) continue;
    r->x_ml = cd.x_m;
    for (uint32_t s = 0; s < cd.n_segments; ++s)
      if (t.x >= cd.segment_m[s][0] && t.x <= cd.segment_m[s][1]) r->covered = true;
  }
}

}  // namespace

TrialResult run_trial(const TrialSpec& t, TableCache& tables) {
  TrialResult r;
  const auto t0 = std::chrono::steady_clock::now();
  r.spin_period_s = 60 / t.sim.spin_rpm;
  const Spacecraft& s = tables.spacecraft(t.sc);
  if (t.kind == TrialKind::Break) {
    r.region = s.booms[t.boom].parts.region_name(t.x);
    r.beyond_tip = t.x >= tip_start(s.booms[t.boom].parts);
  }
  try {
    const SimResult sim = simulate(s, t.sim);
    const AttData d = read_att_text(sim_att_text(sim, t.sim), "trial");
    EstimateOptions eo;
    eo.alignment_sigma_deg = t.sim.misalign_arcsec / 3600;
    eo.crb_noise_arcsec = t.sim.sigma_arcsec;
    // What an operator knows: the spacecraft intact at the nominal fuel.
    eo.inertia = solve(s, intact_state(s, t.fuel_nominal)).inertia;
    eo.threads = 1;  // the trials already run in parallel
    const Estimate e = estimate_attitude(d, eo);
    r.samples = e.n_samples;
    const double offset = d.epoch - (t.sim.iso_time ? t.sim.epoch : 0);
    r.events = static_cast<int>(e.events.size());
    if (t.kind == TrialKind::Break && r.events > 0) {
      double best = INFINITY;
      for (const auto& v : e.events) {
        const double tt = t.sim.event_time_s - offset;
        if (std::abs(v.time_s - tt) >= best) continue;
        best = std::abs(v.time_s - tt);
        r.time_in68 = v.time_lo_s <= tt && tt <= v.time_hi_s;
        r.time_in997 = v.time_lo3_s <= tt && tt <= v.time_hi3_s;
        const double half = tt < v.time_s ? v.time_s - v.time_lo_s : v.time_hi_s - v.time_s;
        r.time_z68 = (v.time_s - tt) / std::max(half, 1e-9);
        r.time_width68_s = v.time_hi_s - v.time_lo_s;
      }
      r.time_error_s = best;
    }
    check_segments(sim, e, offset, &r);
    // With no event seen, locate_input gives the set of "no detectable
    // shift", which must hold the truth like any other located set.
    if (t.kind == TrialKind::Break) check_locate(t, e, tables, &r);
    r.ok = true;
  } catch (const std::exception& ex) {
    r.error = ex.what();
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace boomtab::att
