#include "diagnose/diagnose.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "diagnose/adequacy.hpp"
#include "diagnose/domain.hpp"
#include "diagnose/next_obs.hpp"
#include "diagnose/regimes.hpp"
#include "diagnose/stats.hpp"

namespace boomtab::diag {

namespace {

constexpr double kRadDeg = 180.0 / M_PI;

std::vector<std::string> vocabulary(const Spacecraft& sc, const DiagnoseOptions& opt) {
  std::vector<std::string> vocab;
  for (const auto& e : (opt.effects.empty() ? effect_names() : opt.effects)) {
    if (!is_effect(e))
      throw InputError("--effects: unknown effect \"" + e + "\" (see formats README sec. 5)");
    if (e == "none" || std::find(vocab.begin(), vocab.end(), e) != vocab.end()) continue;
    if (effect_applicable(e, sc) || !opt.effects.empty()) vocab.push_back(e);
  }
  for (const auto& e : vocab)
    if (!effect_applicable(e, sc))
      throw InputError("--effects: " + e + " changes nothing on spacecraft \"" + sc.name + "\"");
  if (vocab.size() > 20) throw InputError("--effects: at most 20 effects");
  return vocab;
}

void prepare(const Spacecraft& sc, const ObsSet& obs, const DiagnoseOptions& opt, FitData& d) {
  d.sc = &sc;
  d.threads = opt.threads;
  d.progress = opt.progress;
  for (const auto& r : obs.rows) {
    if (r.state.f.size() != sc.booms.size())
      throw InputError(obs.source + ":" + std::to_string(r.line) + ": boom count mismatch");
    d.states.push_back(r.state);
    d.obs.push_back(r.mpa);
    d.sigma_rad.push_back(r.sigma_deg / kRadDeg);
  }
  const int n = int(d.n());
  if (n < 2) throw InputError(obs.source + ": at least 2 observations are needed for a diagnosis");
  if (opt.folds < 2 || opt.folds > n)
    throw InputError("--folds " + std::to_string(opt.folds) + ": must be in 2.." +
                     std::to_string(n) + " (the number of observations; " + std::to_string(n) +
                     " is leave-one-out)");
  if (opt.threads < 1) throw InputError("--threads: must be at least 1");
  if (opt.max_added < 0) throw InputError("--max-added: must be >= 0");
  if (!(opt.alpha > 0 && opt.alpha < 1)) throw InputError("alpha: must be in (0, 1)");
  if (!(opt.adequacy_alpha > 0 && opt.adequacy_alpha < 1))
    throw InputError("adequacy alpha: must be in (0, 1)");
}

double median_sigma_deg(const ObsSet& obs) {
  std::vector<double> s;
  for (const auto& r : obs.rows) s.push_back(r.sigma_deg);
  std::sort(s.begin(), s.end());
  const size_t n = s.size();
  return n % 2 ? s[n / 2] : 0.5 * (s[n / 2 - 1] + s[n / 2]);
}

// Stratified: rows sorted by regime, dealt round-robin, so a regime with
// few rows has each of them in a different fold (leave-one-out for it).
std::vector<std::vector<int>> make_folds(const Spacecraft& sc, const FitData& d, int k) {
  const int n = int(d.n());
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::vector<std::string> key(n);
  for (int i = 0; i < n; ++i)
    key[i] = state_class(sc, d.states[i]) + "|" + fuel_band(d.states[i].fuel);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    return key[a] != key[b] ? key[a] < key[b] : d.states[a].fuel < d.states[b].fuel;
  });
  std::vector<std::vector<int>> folds(k);
  for (int j = 0; j < n; ++j) folds[j % k].push_back(idx[j]);
  return folds;
}

struct Timing {
  std::vector<double> t;
  std::vector<bool> has;
  std::vector<double> spin;
  std::vector<bool> has_spin;
  bool iso = false;
};

Timing timing(const ObsSet& obs) {
  Timing tm;
  tm.iso = obs.time_iso;
  for (const auto& r : obs.rows) {
    tm.t.push_back(r.t);
    tm.has.push_back(!r.time.empty());
    tm.spin.push_back(r.spin_rate_rpm);
    tm.has_spin.push_back(r.has_spin);
  }
  return tm;
}

Where nominal_where(const FitData& d, const std::vector<Vector2d>& r0, const Timing& tm) {
  Where w;
  RowTerms terms;
  terms.t = tm.t;
  terms.has_time = tm.has;
  terms.iso = tm.iso;
  std::vector<Eigen::Matrix2d> W;
  double sq = 0;
  for (size_t i = 0; i < d.n(); ++i) {
    const double s2 = d.sigma_rad[i] * d.sigma_rad[i];
    terms.chi2.push_back(r0[i].squaredNorm() / s2);
    terms.dof.push_back(2);
    terms.sq.push_back(r0[i].squaredNorm());
    W.push_back(Eigen::Matrix2d::Identity() / s2);
    sq += r0[i].squaredNorm();
    w.chi2 += terms.chi2.back();
  }
  w.dof = 2.0 * d.n();
  w.chi2_per_dof = w.chi2 / w.dof;
  w.rms_deg = std::sqrt(sq / d.n()) * kRadDeg;
  w.by_regime = by_regime(*d.sc, d.states, terms);
  w.time = time_axis(tm.t, tm.has, tm.iso, r0, W);
  return w;
}

// Held-out residuals of the final model evaluated exactly at each fold's
// parameters (the linear prediction where a fold's model cannot be solved).
std::vector<Vector2d> heldout_exact(const FitData& d, const Selection& S) {
  std::vector<Vector2d> lin = heldout_residuals(S.at, S.fit), out(d.n());
  if (S.fit.k == 0) {
    std::vector<Vector2d> r;
    if (model_residuals(d, S.fit.model, {}, r)) return r;
    return lin;
  }
  for (size_t f = 0; f < S.at.folds.size(); ++f) {
    std::vector<Vector2d> r;
    const bool ok = model_physical(*d.sc, S.fit.model, S.fit.fold_u[f]) &&
                    model_residuals(d, S.fit.model, S.fit.fold_u[f], r, S.at.folds[f]);
    for (int i : S.at.folds[f]) out[i] = ok ? r[i] : lin[i];
  }
  return out;
}

double rms_deg(const std::vector<Vector2d>& r) {
  double s = 0;
  for (const auto& v : r) s += v.squaredNorm();
  return r.empty() ? 0 : std::sqrt(s / r.size()) * kRadDeg;
}

const char* word(double dbic) {
  if (dbic <= -10) return "decisive";
  if (dbic <= -6) return "strong";
  if (dbic <= -2) return "positive";
  return "weak";
}

int strength(const std::string& w) {
  return w == "decisive" ? 3 : w == "strong" ? 2 : w == "positive" ? 1 : 0;
}

std::string model_text(const Verdict& v) {
  std::string s;
  for (size_t k = 0; k < v.members.size(); ++k) s += (k ? " + " : "") + v.members[k].name;
  return s;
}

// The most telling of the nominal gap's time tests, in words.
std::string when_text(const TimeAxis& t) {
  char b[512];
  const ChangePoint* c =
      t.size.found && (!t.step.found || t.size.p_value <= t.step.p_value) ? &t.size : &t.step;
  if (c->found && c->p_value <= t.trend_p) {
    if (c == &t.size)
      std::snprintf(
          b, sizeof b,
          "the gap changes size near %s (between %s and %s): RMS %.3g deg before, %.3g after",
          format_time(c->epoch, t.iso).c_str(), format_time(c->epoch_lo, t.iso).c_str(),
          format_time(c->epoch_hi, t.iso).c_str(), c->rms_before_deg, c->rms_after_deg);
    else
      std::snprintf(b, sizeof b, "the gap steps by %.3g deg near %s (between %s and %s)",
                    c->shift_deg.norm(), format_time(c->epoch, t.iso).c_str(),
                    format_time(c->epoch_lo, t.iso).c_str(),
                    format_time(c->epoch_hi, t.iso).c_str());
  } else {
    std::snprintf(b, sizeof b, "the gap trends with time: %.3g deg per %s", t.slope_deg.norm(),
                  t.iso ? "day" : "time unit");
  }
  return b;
}

void time_note(const Where& gap, const Adequacy& a, double alpha, Verdict& v) {
  const TimeAxis& t = gap.time;
  if (!t.has_time || !(t.p_value() < alpha / 3)) return;
  v.time_dependent_gap = true;
  std::string note = when_text(t);
  if (v.members.empty())
    note += "; no effect of the vocabulary takes it up";
  else if (a.explained)
    note += "; every effect of the vocabulary is constant in time, so " + model_text(v) +
            " explains it only through the fuel and boom states observed at those times";
  else
    note += "; every effect of the vocabulary is constant in time, and " + model_text(v) +
            " leaves the time dependence unexplained";
  v.time_note = note;
}

void headline(const Adequacy& a, Verdict& v) {
  char b[512];
  const std::string m = model_text(v);
  if (v.members.empty())
    std::snprintf(b, sizeof b, "%s",
                  a.explained ? "no gap beyond noise: the nominal model explains the observations"
                              : "not explained; no effect of the vocabulary reduces the gap");
  else if (!a.explained)
    std::snprintf(b, sizeof b, "not explained; closest: %s, which removes %.0f %% of the gap",
                  m.c_str(), 100 * a.gap_removed);
  else
    std::snprintf(b, sizeof b, "explained by %s (%s), which removes %.0f %% of the gap", m.c_str(),
                  v.evidence.c_str(), 100 * a.gap_removed);
  v.headline = b;
}

Verdict make_verdict(const FitData& d, const Selection& S, const Where& gap, const Adequacy& a,
                     const std::vector<Vector2d>& h, double alpha) {
  Verdict v;
  v.members = S.members;
  v.explained = a.explained;
  const double final_chi2 = chi2_of(d, S.at.rstar);
  v.delta_bic = final_chi2 + S.fit.k * std::log(2.0 * d.n()) - gap.chi2;
  v.heldout_gain = gap.chi2 - chi2_of(d, h);
  v.heldout_before_deg = gap.rms_deg;
  v.heldout_after_deg = rms_deg(h);
  v.shrink = gap.rms_deg > 0 ? 1 - v.heldout_after_deg / gap.rms_deg : 0;
  v.remaining_chi2_per_dof = final_chi2 / std::max(1.0, 2.0 * d.n() - S.fit.k);
  if (!v.members.empty()) {
    v.effect = v.members[0].name;
    v.confused_with = v.members[0].confused_with;
    // The weaker of the in-sample (BIC) and held-out words: nothing is
    // decisive that does not predict rows it was not fitted to.
    const std::string a1 = word(v.delta_bic), a2 = word(-v.heldout_gain);
    v.evidence = !a.explained ? "partial" : strength(a1) <= strength(a2) ? a1 : a2;
  } else {
    v.evidence = a.explained ? "noise" : "none";
  }
  time_note(gap, a, alpha, v);
  headline(a, v);
  return v;
}

std::vector<RowResult> row_results(const FitData& d, const ObsSet& obs, const Selection& S,
                                   const std::vector<Vector2d>& h, const std::vector<double>& c2,
                                   const std::vector<int>& dof) {
  std::vector<RowResult> out;
  for (size_t i = 0; i < d.n(); ++i) {
    RowResult r;
    r.id = obs.rows[i].id;
    r.line = obs.rows[i].line;
    r.fuel = obs.rows[i].state.fuel;
    r.state = state_class(*d.sc, obs.rows[i].state);
    r.time = obs.rows[i].time;
    r.before_deg = S.nominal.rstar[i] * kRadDeg;
    r.after_fit_deg = S.at.rstar[i] * kRadDeg;
    r.after_deg = h[i] * kRadDeg;
    r.heldout_chi2 = c2[i];
    r.dof = dof[i];
    out.push_back(r);
  }
  return out;
}

// Probes for the design of further rows and the domain of validity; their
// failure (a probe state the model cannot solve) costs those two sections only.
void outlook(const FitData& d, const Selection& S, double floor_deg, Diagnosis& D) {
  if (S.members.empty()) return;
  std::vector<std::string> cols;
  for (const auto& e : S.at.vocab) {
    bool need = std::find(S.fit.model.begin(), S.fit.model.end(), e) != S.fit.model.end();
    for (const auto& m : S.confused_models)
      need = need || std::find(m.begin(), m.end(), e) != m.end();
    if (need) cols.push_back(e);
  }
  try {
    const ProbeSet P =
        make_probes(d, D.domain, S.point, cols, floor_deg / kRadDeg, !S.confused_masks.empty());
    if (P.unsolved > 0)
      D.domain.warnings.push_back(std::to_string(P.unsolved) +
                                  " probe state(s) left out: the model does not solve there");
    if (P.unsolved_nodes > 0)
      D.domain.warnings.push_back(std::to_string(P.unsolved_nodes) +
                                  " fuel-band node(s) left out: the model does not solve there;"
                                  " those probes are planned at their band centre");
    D.next = next_observation(S, P);
    extrapolate(S, P, floor_deg, D.domain);
  } catch (const ConvergenceError& e) {
    D.next.note = std::string("not planned: ") + e.what();
  }
}

}  // namespace

long expected_solves(const Spacecraft& sc, size_t n_rows, const DiagnoseOptions& opt) {
  long cols = 0;
  for (const auto& e : opt.effects.empty() ? effect_names() : opt.effects)
    if (is_effect(e) && e != "none" && effect_applicable(e, sc))
      cols += std::max(1, 2 * effect_free_dim(e, sc));
  // nominal and final linearisations, single-effect checks, held-out rows
  return long(n_rows) * (3 * cols + 12);
}

Diagnosis diagnose(const Spacecraft& sc, const ObsSet& obs, const DiagnoseOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  FitData d;
  prepare(sc, obs, opt, d);
  Diagnosis D;
  D.n_obs = int(d.n());
  D.noise_floor_deg = median_sigma_deg(obs);
  D.folds = opt.folds;
  const std::vector<std::string> vocab = vocabulary(sc, opt);
  const auto folds = make_folds(sc, d, opt.folds);
  const Selection S = select_model(d, folds, vocab, {opt.max_added + 1, opt.alpha});
  const Timing tm = timing(obs);
  D.gap = nominal_where(d, S.nominal.rstar, tm);
  D.effects = S.effects;
  const std::vector<Vector2d> h = heldout_exact(d, S);
  AdequacyInput ai{&d,     &S.at,   &S.fit,      h,      {},         tm.t,
                   tm.has, tm.spin, tm.has_spin, tm.iso, D.gap.chi2, opt.adequacy_alpha};
  for (const auto& r : obs.rows) ai.ids.push_back(r.id);
  std::vector<double> c2;
  std::vector<int> dof;
  D.adequacy = assess(ai, c2, dof);
  D.verdict = make_verdict(d, S, D.gap, D.adequacy, h, opt.alpha);
  D.rows = row_results(d, obs, S, h, c2, dof);
  D.domain = observed_domain(sc, obs);
  outlook(d, S, D.noise_floor_deg, D);
  D.prov = opt.prov;
  D.prov.spacecraft_name = sc.name;
  D.prov.spacecraft_hash = spacecraft_hash(sc);
  D.prov.obs_declares_hash = obs.declares_hash;
  D.prov.dropped = obs.dropped;
  D.solves = d.solves.load();
  D.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return D;
}

std::vector<std::string> Diagnosis::added() const {
  std::vector<std::string> v;
  for (size_t k = 1; k < verdict.members.size(); ++k) v.push_back(verdict.members[k].name);
  return v;
}
std::vector<std::vector<std::string>> Diagnosis::added_confused_with() const {
  std::vector<std::vector<std::string>> v;
  for (size_t k = 1; k < verdict.members.size(); ++k) v.push_back(verdict.members[k].confused_with);
  return v;
}
std::vector<Effect> Diagnosis::final_effects() const {
  std::vector<Effect> v;
  for (const auto& m : verdict.members) v.push_back(m.fitted);
  return v;
}
std::vector<std::vector<double>> Diagnosis::final_sigma() const {
  std::vector<std::vector<double>> v;
  for (const auto& m : verdict.members) v.push_back(m.sigma);
  return v;
}

}  // namespace boomtab::diag
