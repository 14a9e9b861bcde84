#include "attitude/report.hpp"

#include <cmath>
#include <cstdio>

#include "attitude/geometry.hpp"
#include "attitude/iso_time.hpp"
#include "diagnose/obs.hpp"

namespace boomtab::att {

namespace {

nlohmann::json v3(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}
nlohmann::json fin(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json segment_json(const Estimate& e, const Segment& s) {
  nlohmann::json j;
  j["start"] = time_tag(e, s.t_start);
  j["end"] = time_tag(e, s.t_end);
  j["start_s"] = s.t_start;
  j["end_s"] = s.t_end;
  j["samples"] = s.n_samples;
  j["steady_samples"] = s.n_steady;
  j["mpa"] = v3(s.mpa);
  j["frame"] = {{"e1", v3(s.e1)}, {"e2", v3(s.e2)}};
  j["tilt_deg"] = {std::atan(s.mpa.x() / s.mpa.z()) * kDegPerRad,
                   std::atan(s.mpa.y() / s.mpa.z()) * kDegPerRad};
  j["sigma_random_deg"] = {s.sigma_random_deg[0], s.sigma_random_deg[1]};
  j["sigma_deg"] = {s.sigma_deg[0], s.sigma_deg[1]};
  j["correlation"] = fin(s.correlation);
  j["obs_sigma_deg"] = obs_sigma_deg(s, e.alignment_sigma_deg);
  j["spin_rate_rpm"] = s.spin_rate_rpm;
  j["spin_rate_sigma_rpm"] = s.spin_rate_sigma_rpm;
  j["fuel_fraction"] = fin(s.fuel);
  j["nutations"] = s.nutations;
  return j;
}

nlohmann::json nutation_json(const Nutation& n) {
  return {{"kind", n.kind},
          {"onset_s", n.onset_s},
          {"amplitude_deg", n.amplitude_deg},
          {"amplitude_sigma_deg", fin(n.amplitude_sigma_deg)},
          {"tau_s", n.tau_s},
          {"tau_sigma_s", fin(n.tau_sigma_s)},
          {"frequency_rad_s", n.frequency_rad_s},
          {"frequency_sigma_rad_s", fin(n.frequency_sigma_rad_s)},
          {"kappa_rad", n.kappa_rad},
          {"aliases", n.aliases},
          {"alias_dchi2", fin(n.alias_dchi2)},
          {"frequency_chosen_by", n.chosen_by},
          {"above_nyquist", n.above_nyquist}};
}

}  // namespace

std::string time_tag(const Estimate& e, double t) {
  if (e.iso_time) return format_iso8601(e.epoch + t);
  char b[64];
  std::snprintf(b, sizeof b, "%.6f", e.epoch + t);
  return b;
}

double obs_sigma_deg(const Segment& s, double A) {
  const double a = A / kDegPerRad;
  const Eigen::Matrix2d C = s.cov + a * a * Eigen::Matrix2d::Identity();
  return std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(C).eigenvalues()(1)) * kDegPerRad;
}

nlohmann::json estimate_json(const Estimate& e) {
  nlohmann::json j;
  j["format"] = "boomtab.attitude/1";
  j["file"] = e.source;
  j["samples"] = e.n_samples;
  j["dropped_rows"] = e.n_dropped;
  j["sign_flips"] = e.sign_flips;
  j["normalised_rows"] = e.normalised;
  nlohmann::json gaps = nlohmann::json::array();
  for (const auto& g : e.gaps)
    gaps.push_back({{"start", time_tag(e, g.first)}, {"start_s", g.first}, {"length_s", g.second}});
  j["time"] = {
      {"iso_8601", e.iso_time},
      {"epoch", e.iso_time ? nlohmann::json(format_iso8601(e.epoch)) : nlohmann::json(e.epoch)},
      {"span_s", e.span_s},
      {"median_step_s", e.median_dt_s},
      {"gaps", gaps}};
  j["spin_rate_rpm"] = e.spin_rate_rpm;
  j["tangent_frame"] = {{"ref", v3(e.ref)}, {"e1", v3(e.e1)}, {"e2", v3(e.e2)}};
  j["noise"] = {{"estimated", e.noise.estimated},
                {"sigma_arcsec", {e.noise.sigma_arcsec[0], e.noise.sigma_arcsec[1]}},
                {"residual_rms_arcsec", {e.noise.residual_arcsec[0], e.noise.residual_arcsec[1]}},
                {"given_arcsec", fin(e.noise.given_arcsec)},
                {"chi2_per_dof", e.noise.chi2_per_dof}};
  j["alignment_sigma_deg"] = e.alignment_sigma_deg;
  j["segments"] = nlohmann::json::array();
  for (const auto& s : e.segments) j["segments"].push_back(segment_json(e, s));
  j["events"] = nlohmann::json::array();
  for (const auto& v : e.events)
    j["events"].push_back(
        {{"time", time_tag(e, v.time_s)},
         {"time_s", v.time_s},
         {"time_sigma_s", v.time_sigma_s},
         {"time_interval_s", {v.time_lo_s, v.time_hi_s}},
         {"time_interval_997_s", {v.time_lo3_s, v.time_hi3_s}},
         {"mpa_shift_deg", v.shift_deg},
         {"mpa_shift_sigma_deg", v.shift_sigma_deg},
         {"chi2", v.chi2},
         {"found_by", v.from_scan ? "step scan" : "nutation onset"},
         {"nutation", v.nutation < 0 ? nlohmann::json(nullptr) : nlohmann::json(v.nutation)}});
  j["disturbances"] = nlohmann::json::array();
  for (const auto& v : e.disturbances)
    j["disturbances"].push_back(
        {{"time", time_tag(e, v.time_s)},
         {"time_s", v.time_s},
         {"time_sigma_s", v.time_sigma_s},
         {"mpa_shift_chi2", fin(v.chi2)},
         {"nutation", v.nutation < 0 ? nlohmann::json(nullptr) : nlohmann::json(v.nutation)},
         {"break", false}});
  j["nutations"] = nlohmann::json::array();
  for (const auto& n : e.nutations) j["nutations"].push_back(nutation_json(n));
  j["gyro"] = e.gyro.present ? nlohmann::json({{"samples", e.gyro.samples},
                                               {"bias_rad_s", v3(e.gyro.bias)},
                                               {"noise_rad_s", e.gyro.noise_rad_s}})
                             : nlohmann::json(nullptr);
  j["notes"] = e.notes;
  return j;
}

std::string estimate_text(const Estimate& e) {
  std::string o;
  char b[512];
  std::snprintf(b, sizeof b,
                "%s: %ld samples over %.1f s (median step %.3g s, %zu gap(s), %ld bad row(s) "
                "dropped, %ld sign flip(s)); spin %.4f rpm\n",
                e.source.c_str(), e.n_samples, e.span_s, e.median_dt_s, e.gaps.size(), e.n_dropped,
                e.sign_flips, e.spin_rate_rpm);
  o += b;
  std::snprintf(b, sizeof b, "noise %s: %.3g, %.3g arcsec per axis (chi2/dof %.3f)\n",
                e.noise.estimated ? "estimated" : "from sigma_arcsec", e.noise.sigma_arcsec[0],
                e.noise.sigma_arcsec[1], e.noise.chi2_per_dof);
  o += b;
  for (size_t k = 0; k < e.segments.size(); ++k) {
    const Segment& s = e.segments[k];
    std::snprintf(b, sizeof b,
                  "segment %zu  %s .. %s  %ld samples (%ld steady)\n"
                  "  MPA (%.9f, %.9f, %.9f)  1-sigma %.2e, %.2e deg (random %.2e, %.2e; "
                  "alignment %.2e)\n  spin %.5f +- %.2g rpm\n",
                  k + 1, time_tag(e, s.t_start).c_str(), time_tag(e, s.t_end).c_str(), s.n_samples,
                  s.n_steady, s.mpa.x(), s.mpa.y(), s.mpa.z(), s.sigma_deg[0], s.sigma_deg[1],
                  s.sigma_random_deg[0], s.sigma_random_deg[1], e.alignment_sigma_deg,
                  s.spin_rate_rpm, s.spin_rate_sigma_rpm);
    o += b;
    for (int n : s.nutations) {
      const Nutation& u = e.nutations[n];
      std::snprintf(b, sizeof b,
                    "  nutation (%s) from %s: %.4g deg, decay time %.4g +- %.2g s, %.4g rad/s\n",
                    u.kind.c_str(), time_tag(e, u.onset_s).c_str(), u.amplitude_deg, u.tau_s,
                    u.tau_sigma_s, u.frequency_rad_s);
      o += b;
      if (u.above_nyquist || u.alias_dchi2 < 25) {
        std::snprintf(b, sizeof b,
                      "    frequency%s: %d aliases compared, next best chi2 +%.3g, chosen by the "
                      "%s\n",
                      u.above_nyquist ? " above the Nyquist limit" : "", u.aliases, u.alias_dchi2,
                      u.chosen_by == "model" ? "spacecraft model's predicted rate" : "fit");
        o += b;
      }
    }
  }
  for (const auto& v : e.events) {
    std::snprintf(b, sizeof b,
                  "EVENT at %s (+- %.3g s): MPA shift %.5f +- %.2g deg (chi2 %.4g, %s)\n",
                  time_tag(e, v.time_s).c_str(), v.time_sigma_s, v.shift_deg, v.shift_sigma_deg,
                  v.chi2, v.from_scan ? "found as a step" : "at a nutation onset");
    o += b;
  }
  for (const auto& v : e.disturbances) {
    std::snprintf(b, sizeof b,
                  "nutation excited at %s (+- %.3g s) without an MPA change (chi2 %.3g): not a "
                  "break\n",
                  time_tag(e, v.time_s).c_str(), v.time_sigma_s, v.chi2);
    o += b;
  }
  if (e.gyro.present) {
    std::snprintf(
        b, sizeof b, "gyro: %ld samples, bias (%.3g, %.3g, %.3g) rad/s, noise %.3g rad/s\n",
        e.gyro.samples, e.gyro.bias.x(), e.gyro.bias.y(), e.gyro.bias.z(), e.gyro.noise_rad_s);
    o += b;
  }
  for (const auto& n : e.notes) o += "note: " + n + "\n";
  return o;
}

std::string obs_rows_text(const Estimate& e, size_t n_booms, const ObsRowsOptions& o,
                          std::vector<std::string>* skipped) {
  std::vector<diag::ObsRow> rows;
  for (size_t k = 0; k < e.segments.size(); ++k) {
    const Segment& s = e.segments[k];
    const State* st = k == 0 ? &o.first : (k - 1 < o.after.size() ? &o.after[k - 1] : nullptr);
    const double fuel = std::isnan(o.fuel) ? s.fuel : o.fuel;
    if (!st || st->booms.size() != n_booms || std::isnan(fuel)) {
      if (skipped)
        skipped->push_back("segment " + std::to_string(k + 1) + ": " +
                           (std::isnan(fuel) ? "no fuel fraction (--fuel or the file's column)"
                                             : "boom state unknown (give --booms-after for event " +
                                                   std::to_string(k) + ")"));
      continue;
    }
    diag::ObsRow r;
    r.id = o.id_prefix + "-s" + std::to_string(k + 1);
    r.state.fuel = fuel;
    for (const auto& b : st->booms) r.state.f.push_back(b.fraction);
    for (size_t i = 0; i < st->booms.size(); ++i)
      if (st->booms[i].mode == BoomMode::Undeployed)
        r.state.undeployed.push_back(static_cast<int>(i));
    r.mpa = s.mpa;
    r.sigma_deg = obs_sigma_deg(s, e.alignment_sigma_deg);
    r.has_spin = s.spin_rate_rpm > 0;
    r.spin_rate_rpm = s.spin_rate_rpm;
    r.time = time_tag(e, 0.5 * (s.t_start + s.t_end));
    rows.push_back(r);
  }
  return diag::write_obs_text(rows, n_booms,
                              {"boomtab.obs/1 from boomtab attitude --att " + e.source,
                               "one row per steady segment; sigma_deg: random part and the "
                               "alignment floor " +
                                   std::to_string(e.alignment_sigma_deg) + " deg in quadrature"});
}

}  // namespace boomtab::att
