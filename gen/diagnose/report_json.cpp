// The boomtab.diagnosis/2 JSON writer (the keys are listed in the README's
// format notes). Non-finite numbers (an unconstrained sigma) are null.
#include <cmath>

#include "diagnose/report.hpp"

namespace boomtab::diag {

namespace {

using nlohmann::json;

json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json vec2(const Vector2d& v) {
  return json::array({num(v.x()), num(v.y())});
}

json params(const Spacecraft& sc, const Effect& e, const std::vector<double>* sigma) {
  json j = json::object();
  if (e.name == "none") return j;
  const auto names = effect_param_names(e.name, sc);
  for (size_t i = 0; i < names.size(); ++i) {
    const double v =
        sigma ? (i < sigma->size() ? (*sigma)[i] : NAN) : (i < e.params.size() ? e.params[i] : NAN);
    j[names[i]] = num(v);
  }
  return j;
}

json regimes(const std::vector<RegimeStat>& rs) {
  json a = json::array();
  for (const auto& r : rs)
    a.push_back({{"regime", r.regime},
                 {"n", r.n},
                 {"rms_deg", num(r.rms_deg)},
                 {"chi2_per_dof", num(r.chi2_per_dof)},
                 {"dimension", r.dimension},
                 {"chi2", num(r.chi2)},
                 {"dof", num(r.dof)},
                 {"gap_share", num(r.gap_share)},
                 {"p_value", num(r.p_value)}});
  return a;
}

json time_json(const TimeAxis& t) {
  json j{{"has_time", t.has_time}, {"n", t.n}};
  if (!t.has_time) return j;
  j["iso8601"] = t.iso;
  j["first"] = num(t.first);
  j["last"] = num(t.last);
  j["trend"] = {{"slope_deg_per_unit", vec2(t.slope_deg)},
                {"slope_sigma_deg_per_unit", vec2(t.slope_sigma_deg)},
                {"unit", t.iso ? "day" : "time unit of the file"},
                {"chi2", num(t.trend_chi2)},
                {"p_value", num(t.trend_p)}};
  auto cp = [](const ChangePoint& c) {
    return json{{"found", c.found},
                {"epoch", num(c.epoch)},
                {"epoch_lo", num(c.epoch_lo)},
                {"epoch_hi", num(c.epoch_hi)},
                {"interval", "likelihood within chi2 4"},
                {"n_before", c.n_before},
                {"n_after", c.n_after},
                {"chi2", num(c.chi2)},
                {"dof", c.dof},
                {"p_value", num(c.p_value)},
                {"shift_deg", vec2(c.shift_deg)},
                {"rms_before_deg", num(c.rms_before_deg)},
                {"rms_after_deg", num(c.rms_after_deg)}};
  };
  j["step"] = cp(t.step);
  j["size"] = cp(t.size);
  if (t.model.found) j["model"] = cp(t.model);
  j["p_value"] = num(t.p_value());
  return j;
}

json effect_json(const Spacecraft& sc, const EffectScore& e) {
  json j{{"name", e.name},
         {"params", e.ok ? params(sc, e.fitted, nullptr) : json::object()},
         {"sigma", e.ok ? params(sc, e.fitted, &e.sigma) : json::object()},
         {"delta_bic", e.ok ? num(e.delta_bic) : json(nullptr)},
         {"heldout_rms_before_deg", num(e.heldout_rms_before_deg)},
         {"heldout_rms_after_deg", e.ok ? num(e.heldout_rms_after_deg) : json(nullptr)},
         {"shrink", e.ok ? num(e.shrink) : json(nullptr)},
         {"confused_with", e.confused_with},
         {"n_params", e.n_params},
         {"chi2", num(e.chi2)},
         {"p_value", num(e.p_value)},
         {"heldout_chi2", num(e.heldout_chi2)},
         {"heldout_gain", num(e.heldout_gain)},
         {"beats_noise", e.beats_noise},
         {"heldout_rank", e.heldout_rank},
         {"refit", e.refit}};
  if (!e.error.empty()) j["error"] = e.error;
  return j;
}

json change_json(const ChangePoint& c) {
  return {{"found", c.found},      {"at", num(c.epoch)},    {"lo", num(c.epoch_lo)},
          {"hi", num(c.epoch_hi)}, {"n_below", c.n_before}, {"n_above", c.n_after},
          {"chi2", num(c.chi2)},   {"dof", c.dof},          {"p_value", num(c.p_value)}};
}

json structure_json(const StructureScan& s) {
  json tests = json::array();
  for (const auto& t : s.tests)
    tests.push_back(
        {{"axis", t.axis}, {"dof", t.dof}, {"chi2", num(t.chi2)}, {"p_value", num(t.p_value)}});
  return {{"tests", tests},
          {"worst", s.worst >= 0 ? json(s.tests[size_t(s.worst)].axis) : json(nullptr)},
          {"p_value", num(s.p_value)},
          {"simulations", s.simulations}};
}

json adequacy_json(const Adequacy& a) {
  return {{"heldout_chi2", num(a.heldout_chi2)},
          {"dof", num(a.dof)},
          {"p_value", num(a.p_value)},
          {"insample_chi2", num(a.insample_chi2)},
          {"insample_dof", num(a.insample_dof)},
          {"insample_p_value", num(a.insample_p)},
          {"by_regime", regimes(a.remaining_by_regime)},
          {"regime_p_value", num(a.regime_p)},
          {"time", time_json(a.remaining_time)},
          {"fuel_stability", change_json(a.fuel_change)},
          {"cut_stability", change_json(a.cut_change)},
          {"structure", structure_json(a.structure)},
          {"alpha", a.alpha},
          {"reason", a.reason},
          {"hidden_gap_chi2_95", num(a.hidden_chi2_95)},
          {"untested_rows", a.untested_rows}};
}

json verdict_json(const Spacecraft& sc, const Diagnosis& d) {
  const Verdict& v = d.verdict;
  json added = json::array(), fitted = json::array(), model = json::array();
  for (size_t k = 0; k < v.members.size(); ++k) {
    const Member& m = v.members[k];
    model.push_back(m.name);
    fitted.push_back({{"name", m.name},
                      {"params", params(sc, m.fitted, nullptr)},
                      {"sigma", params(sc, m.fitted, &m.sigma)}});
    if (k == 0) continue;
    added.push_back({{"name", m.name},
                     {"delta_bic", num(m.delta_bic)},
                     {"confused_with", m.confused_with},
                     {"params", params(sc, m.fitted, nullptr)},
                     {"sigma", params(sc, m.fitted, &m.sigma)},
                     {"p_value", num(m.p_value)},
                     {"heldout_rms_before_deg", num(m.heldout_before_deg)},
                     {"heldout_rms_after_deg", num(m.heldout_after_deg)}});
  }
  return {{"effect", v.effect},
          {"evidence", v.evidence},
          {"explained", v.explained},
          {"headline", v.headline},
          {"confused_with", v.confused_with},
          {"added", added},
          {"model", model},
          {"fitted", fitted},
          {"delta_bic", num(v.delta_bic)},
          {"heldout_gain", num(v.heldout_gain)},
          {"heldout_rms_before_deg", num(v.heldout_before_deg)},
          {"heldout_rms_after_deg", num(v.heldout_after_deg)},
          {"shrink", num(v.shrink)},
          {"gap_removed", num(d.adequacy.gap_removed)},
          {"remaining_chi2_per_dof", num(v.remaining_chi2_per_dof)},
          {"time_dependent_gap", v.time_dependent_gap},
          {"time_note", v.time_note},
          {"remaining", adequacy_json(d.adequacy)}};
}

json next_json(const NextObservation& n) {
  json plan = json::array(), against = json::array(), between = json::array();
  for (const auto& r : n.plan)
    plan.push_back({{"fuel_fraction", num(r.fuel)},
                    {"fuel_band", r.fuel_band},
                    {"state", r.state},
                    {"boom_fractions", r.probe.f},
                    {"rows", r.rows},
                    {"outside_domain", r.outside_domain}});
  for (const auto& a : n.against)
    against.push_back({{"versus", a.versus},
                       {"delta_bic_now", num(a.now_delta_bic)},
                       {"expected_delta_bic", num(a.expected_delta_bic)}});
  for (const auto& b : n.between)
    between.push_back({{"a", b.a}, {"b", b.b}, {"expected_delta_bic", num(b.expected_delta_bic)}});
  return {{"group", n.group},
          {"plan", plan},
          {"against", against},
          {"between", between},
          {"total_rows", n.total_rows},
          {"separates_all", n.separates_all},
          {"note", n.note}};
}

json domain_json(const Domain& dm) {
  json probes = json::array();
  for (const auto& p : dm.probes)
    probes.push_back({{"probe", p.probe},
                      {"fuel_fraction", num(p.fuel)},
                      {"observed", p.observed},
                      {"sigma_pred_deg", p.unconstrained ? json(nullptr) : num(p.sigma_pred_deg)},
                      {"unconstrained", p.unconstrained},
                      {"change_deg", num(p.change_deg)}});
  json j{{"fuel_range", {num(dm.fuel_lo), num(dm.fuel_hi)}},
         {"states", dm.states},
         {"probes", probes},
         {"warnings", dm.warnings}};
  if (dm.has_time) j["time_span"] = {dm.time_first, dm.time_last};
  return j;
}

json rows_json(const std::vector<RowResult>& rows) {
  json a = json::array();
  for (const auto& r : rows)
    a.push_back({{"id", r.id},
                 {"line", r.line},
                 {"fuel_fraction", num(r.fuel)},
                 {"state", r.state},
                 {"time", r.time},
                 {"before_deg", vec2(r.before_deg)},
                 {"after_fit_deg", vec2(r.after_fit_deg)},
                 {"after_deg", vec2(r.after_deg)},
                 {"heldout_chi2", num(r.heldout_chi2)},
                 {"dof", r.dof}});
  return a;
}

}  // namespace

nlohmann::json to_json(const Spacecraft& sc, const Diagnosis& d) {
  json j;
  j["format"] = kDiagnosisFormat;
  j["tool"] = {{"name", "boomtab"}, {"version", d.prov.tool_version}};
  j["spacecraft"] = {{"name", d.prov.spacecraft_name},
                     {"hash", hex_hash(d.prov.spacecraft_hash)},
                     {"source", d.prov.spacecraft_source}};
  j["inputs"] = d.prov.inputs;
  j["observations_declare_spacecraft"] = d.prov.obs_declares_hash;
  j["n_obs"] = d.n_obs;
  j["noise_floor_deg"] = d.noise_floor_deg;
  j["folds"] = d.folds;
  j["gap"] = {{"rms_deg", num(d.gap.rms_deg)},
              {"chi2_per_dof", num(d.gap.chi2_per_dof)},
              {"chi2", num(d.gap.chi2)},
              {"dof", num(d.gap.dof)},
              {"by_regime", regimes(d.gap.by_regime)},
              {"time", time_json(d.gap.time)}};
  json effects = json::array();
  for (const auto& e : d.effects) effects.push_back(effect_json(sc, e));
  j["effects"] = effects;
  j["verdict"] = verdict_json(sc, d);
  j["next_observation"] = next_json(d.next);
  j["domain"] = domain_json(d.domain);
  j["rows"] = rows_json(d.rows);
  j["dropped_rows"] = d.prov.dropped;
  j["seconds"] = d.seconds;
  j["model_solves"] = d.solves;
  return j;
}

}  // namespace boomtab::diag
