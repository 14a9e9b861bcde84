// Text reports of a diagnosis: brief (what a flight-dynamics engineer reads
// first) and full (every section, the order of the JSON).
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <sstream>

#include "diagnose/regimes.hpp"
#include "diagnose/report.hpp"
#include "io/text.hpp"

namespace boomtab::diag {

namespace {

using io::fmt;

std::string join(const std::vector<std::string>& v, const char* sep = " ") {
  std::string s;
  for (size_t k = 0; k < v.size(); ++k) s += (k ? sep : "") + v[k];
  return s;
}

std::string param_text(const Spacecraft& sc, const Effect& e, const std::vector<double>& sigma) {
  std::string ps;
  const auto names = effect_param_names(e.name, sc);
  for (size_t k = 0; k < names.size() && k < e.params.size(); ++k) {
    const double s = k < sigma.size() ? sigma[k] : NAN;
    ps += fmt("%s%s=%.4g", k ? " " : "", names[k].c_str(), e.params[k]);
    ps += std::isfinite(s) ? fmt("±%.2g", s) : std::string("±free");
  }
  return ps;
}

std::string time_text(const TimeAxis& t) {
  if (!t.has_time)
    return t.n > 0 ? fmt("  (%d timed rows: too few for a time analysis)\n", t.n) : "";
  std::string s = fmt("  trend %.3g, %.3g deg per %s (±%.2g, %.2g), p = %.2g\n", t.slope_deg.x(),
                      t.slope_deg.y(), t.iso ? "day" : "time unit", t.slope_sigma_deg.x(),
                      t.slope_sigma_deg.y(), t.trend_p);
  auto line = [&](const char* what, const ChangePoint& c) {
    if (!c.found) return;
    s += fmt("  %s near %s (between %s and %s), chi2 %.1f, p = %.2g", what,
             format_time(c.epoch, t.iso).c_str(), format_time(c.epoch_lo, t.iso).c_str(),
             format_time(c.epoch_hi, t.iso).c_str(), c.chi2, c.p_value);
    if (&c == &t.step) s += fmt(", step %.3g deg", c.shift_deg.norm());
    if (&c == &t.size) s += fmt(", RMS %.3g -> %.3g deg", c.rms_before_deg, c.rms_after_deg);
    s += "\n";
  };
  line("step in the mean", t.step);
  line("change in size", t.size);
  line("change in the fitted parameters", t.model);
  return s;
}

void where_text(std::ostringstream& os, const Diagnosis& d) {
  os << fmt("gap of the nominal model: RMS %.4g deg, chi2/dof %.3g\n", d.gap.rms_deg,
            d.gap.chi2_per_dof);
  os << "where (most of the gap first):\n";
  for (size_t k = 0; k < d.gap.by_regime.size() && k < 8; ++k) {
    const RegimeStat& r = d.gap.by_regime[k];
    os << fmt("  %-48s n=%-4d RMS %.4g deg  chi2/dof %.3g\n", r.regime.c_str(), r.n, r.rms_deg,
              r.chi2_per_dof);
  }
  if (d.gap.time.has_time || d.gap.time.n > 0) os << "when:\n" << time_text(d.gap.time);
}

void which_text(std::ostringstream& os, const Spacecraft& sc, const Diagnosis& d) {
  os << "which (each effect alone, best BIC first):\n";
  for (const EffectScore& e : d.effects) {
    const bool none = e.name == "none";
    os << fmt("  %-20s dBIC %9.1f  held-out %.4g -> %.4g deg%s  %s\n", e.name.c_str(),
              none ? 0.0 : e.delta_bic, e.heldout_rms_before_deg, e.heldout_rms_after_deg,
              e.beats_noise ? "  beats noise" : "",
              e.ok && !none ? param_text(sc, e.fitted, e.sigma).c_str() : e.error.c_str());
    if (!e.confused_with.empty())
      os << "                       confused with: " << join(e.confused_with) << "\n";
  }
}

void verdict_text(std::ostringstream& os, const Spacecraft& sc, const Diagnosis& d) {
  const Verdict& v = d.verdict;
  os << "verdict: " << v.headline << "\n";
  if (!v.confused_with.empty())
    os << "  " << v.effect << " is indistinguishable here from: " << join(v.confused_with) << "\n";
  for (size_t k = 0; k < v.members.size(); ++k) {
    const Member& m = v.members[k];
    os << fmt("  %s %-20s dBIC %9.1f  %s\n", k ? "+" : " ", m.name.c_str(), m.delta_bic,
              param_text(sc, m.fitted, m.sigma).c_str());
    if (k && !m.confused_with.empty())
      os << "      confused with: " << join(m.confused_with) << "\n";
  }
  os << fmt(
      "how far: held-out RMS %.4g -> %.4g deg (noise alone: %.4g); %.0f %% of the gap "
      "removed on held-out rows\n",
      v.heldout_before_deg, v.heldout_after_deg, d.noise_floor_deg * std::sqrt(2.0),
      100 * d.adequacy.gap_removed);
}

void remaining_text(std::ostringstream& os, const Diagnosis& d) {
  const Adequacy& a = d.adequacy;
  os << fmt(
      "is anything left: held-out chi2 %.1f for %.0f dof (p = %.2g), in-sample %.1f for %.0f "
      "(p = %.2g)\n",
      a.heldout_chi2, a.dof, a.p_value, a.insample_chi2, a.insample_dof, a.insample_p);
  if (!a.explained)
    os << "  not explained: " << a.reason << "\n";
  else
    os << fmt(
        "  consistent with noise; a further gap of up to chi2 %.0f could hide in these rows "
        "(95 %%)\n",
        a.hidden_chi2_95);
  for (size_t k = 0; !a.explained && k < a.remaining_by_regime.size() && k < 4; ++k) {
    const RegimeStat& r = a.remaining_by_regime[k];
    os << fmt("    %-46s n=%-4d RMS %.4g deg  chi2/dof %.3g\n", r.regime.c_str(), r.n, r.rms_deg,
              r.chi2_per_dof);
  }
  if (!a.explained && a.remaining_time.has_time) os << time_text(a.remaining_time);
  if (!a.untested_rows.empty())
    os << "  rows a held-out fit cannot predict (the effect rests on them): "
       << join(a.untested_rows) << "\n";
  if (!d.verdict.time_note.empty()) os << "  note: " << d.verdict.time_note << "\n";
}

void next_text(std::ostringstream& os, const NextObservation& n) {
  if (n.group.empty()) return;
  os << "what to observe next (to separate " << join(n.group, ", ") << "):\n";
  for (const auto& r : n.plan) {
    // Where each boom is cut, as a fraction of its length: a plan may ask
    // for the same region cut at two places.
    std::string at;
    for (size_t b = 0; b < r.probe.f.size(); ++b)
      if (r.probe.f[b] < 1)
        at += fmt("%s%.3g %% of boom %zu", at.empty() ? "" : ", ", 100 * r.probe.f[b], b + 1);
    os << fmt("  %d rows at %s, %s%s%s\n", r.rows, r.fuel_band.c_str(), r.state.c_str(),
              at.empty() ? "" : (" (cut at " + at + ")").c_str(),
              r.outside_domain ? " (outside the observed domain)" : "");
  }
  for (const auto& a : n.against)
    os << fmt("  vs %-30s |dBIC| now %.1f, expected with these rows %.1f\n", a.versus.c_str(),
              a.now_delta_bic, a.expected_delta_bic);
  for (const auto& b : n.between)
    os << fmt("  %s vs %s: expected |dBIC| with these rows %.1f\n", b.a.c_str(), b.b.c_str(),
              b.expected_delta_bic);
  if (!n.note.empty()) os << "  " << n.note << "\n";
}

void domain_text(std::ostringstream& os, const Diagnosis& d) {
  const Domain& dm = d.domain;
  os << fmt("domain of the fit: fuel %.3g-%.3g, boom states: %s", dm.fuel_lo, dm.fuel_hi,
            join(dm.states, ", ").c_str());
  if (dm.has_time) os << ", time " << dm.time_first << " to " << dm.time_last;
  os << "\n";
  for (const auto& w : dm.warnings) os << "  warning: " << w << "\n";
}

}  // namespace

std::string brief_report(const Diagnosis& d) {
  std::ostringstream os;
  os << "verdict: " << d.verdict.headline << "\n";
  if (!d.verdict.confused_with.empty())
    os << "  indistinguishable here from: " << join(d.verdict.confused_with) << "\n";
  if (!d.adequacy.explained) os << "  " << d.adequacy.reason << "\n";
  os << fmt("held-out RMS %.4g -> %.4g deg (noise alone %.4g)\n", d.verdict.heldout_before_deg,
            d.verdict.heldout_after_deg, d.noise_floor_deg * std::sqrt(2.0));
  for (const auto& r : d.next.plan)
    os << fmt("observe next: %d rows at %s, %s\n", r.rows, r.fuel_band.c_str(), r.state.c_str());
  for (const auto& w : d.domain.warnings) os << "warning: " << w << "\n";
  return os.str();
}

std::string full_report(const Spacecraft& sc, const Diagnosis& d) {
  std::ostringstream os;
  os << "diagnosis of "
     << (d.prov.inputs.empty() ? std::string("observations") : join(d.prov.inputs, ", "))
     << " against " << d.prov.spacecraft_name << " (" << hex_hash(d.prov.spacecraft_hash) << ")"
     << (d.prov.tool_version.empty() ? "" : ", " + d.prov.tool_version) << "\n";
  os << fmt("%d observations, noise floor %.4g deg per axis (pure noise: RMS %.4g deg), %d folds\n",
            d.n_obs, d.noise_floor_deg, d.noise_floor_deg * std::sqrt(2.0), d.folds);
  where_text(os, d);
  which_text(os, sc, d);
  verdict_text(os, sc, d);
  remaining_text(os, d);
  next_text(os, d.next);
  domain_text(os, d);
  return os.str();
}

}  // namespace boomtab::diag
