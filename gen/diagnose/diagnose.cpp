#include "diagnose/diagnose.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <future>
#include <map>
#include <numeric>
#include <sstream>
#include <thread>

#include "diagnose/fit.hpp"
#include "diagnose/stats.hpp"

namespace boomtab::diag {

namespace {

constexpr double kRadDeg = 180.0 / M_PI;
// Two effects are told apart only with at least "strong" BIC evidence
// (Kass & Raftery: a BIC difference of 6) ...
constexpr double kConfuseBic = 6.0;
// ... and a held-out chi2 (sum over rows of squared held-out residual /
// sigma^2) worse by at least the same margin. A paired z-test is no use here:
// a signal carried by k rows can never reach z > sqrt(k).
constexpr double kConfuseHeldout = 6.0;
// Parameters this correlated with an accepted effect's are not separable.
constexpr double kConfuseCorr = 0.95;
// "Does worse than the base on held-out rows": held-out chi2 worse by more
// than this. A signal carried by one or two rows cannot be cross-validated
// (held out, nothing else constrains it), so the check only rejects effects
// that clearly generalise worse, and then the next candidates are weighed.
constexpr double kCvSlack = 6.0;
// An effect that fails that check hands the verdict to the next candidate
// that passes only if the latter is within this BIC margin: beyond it the
// in-sample evidence is decisive, and the failure is one of cross-validation
// itself (a signal in a row or two, unconstrained once those are held out).
constexpr double kWeighBic = 10.0;

// One fitted model (base effects + one candidate), scored in and out of sample.
struct Cand {
  std::string name;  // the candidate added to the base ("none": the base itself)
  std::vector<std::string> model;
  FitResult fit;
  int dim = 0;
  double chi2 = 0, bic = 0, delta_bic = 0, p = 1;
  std::vector<Vector2d> in, ho;             // residuals (rad): in sample, held out
  std::vector<std::vector<double>> fold_u;  // parameters fitted without each fold
  double ho_rms_deg = 0, ho_before_deg = 0, shrink = 0;
  bool detected = false, cv_better = false, ok = false;
  std::vector<std::string> confused;
};

double rms_deg(const std::vector<Vector2d>& r) {
  double s = 0;
  for (const auto& v : r) s += v.squaredNorm();
  return r.empty() ? 0 : std::sqrt(s / r.size()) * kRadDeg;
}

double chi2_of(const std::vector<Vector2d>& r, const FitData& d, const std::vector<int>& rows) {
  double s = 0;
  for (int i : rows) s += r[i].squaredNorm() / (d.sigma_rad[i] * d.sigma_rad[i]);
  return s;
}

std::string fuel_band(double f) {
  const int b = std::min(4, (int)std::floor(f / 0.2));
  char buf[32];
  std::snprintf(buf, sizeof buf, "fuel %.1f-%.1f", 0.2 * b, 0.2 * (b + 1));
  return buf;
}

// "intact" or "boom 1 cut in main wire" (& further booms).
std::string state_class(const Spacecraft& sc, const ObsState& s) {
  std::string out;
  for (size_t b = 0; b < s.f.size() && b < sc.booms.size(); ++b) {
    if (s.f[b] >= 1) continue;
    const BoomParts& bp = sc.booms[b].parts;
    const bool und =
        std::find(s.undeployed.begin(), s.undeployed.end(), (int)b) != s.undeployed.end();
    out += (out.empty() ? "" : " & ") + std::string("boom ") + std::to_string(b + 1) + " cut in " +
           bp.region_name(s.f[b] * bp.length()) + (und ? " (undeployed)" : "");
  }
  return out.empty() ? "intact" : out;
}

double heldout_chi2(const FitData& d, const Cand& c) {
  double s = 0;
  for (size_t i = 0; i < d.states.size(); ++i)
    s += c.ho[i].squaredNorm() / (d.sigma_rad[i] * d.sigma_rad[i]);
  return s;
}

std::vector<std::vector<int>> make_folds(const Spacecraft& sc, const FitData& d, int k) {
  const int n = (int)d.states.size();
  k = std::max(2, std::min(k, n));
  // Stratified: rows sorted by regime, dealt round-robin, so a regime with
  // few rows has each of them in a different fold (leave-one-out for it).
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

// Fits base + candidate on all rows (with covariance) and per fold.
// Fold fits start from the base model's fit without that fold and zero for
// the candidate, never from the all-rows fit: a direction the training rows
// do not constrain would otherwise keep what the held-out rows taught it.
Cand evaluate(const FitData& d, const std::vector<std::vector<int>>& folds,
              const std::vector<std::string>& base, const std::vector<double>& base_u,
              const std::vector<std::vector<double>>& base_fold_u, const std::string& cand) {
  Cand c;
  c.name = cand;
  c.model = base;
  if (cand != "none") c.model.push_back(cand);
  c.dim = model_dim(*d.sc, c.model);
  std::vector<int> all(d.states.size());
  std::iota(all.begin(), all.end(), 0);
  std::vector<double> u0 = base_u;
  u0.resize(c.dim, 0.0);
  c.fit = fit_model(d, c.model, all, u0, true);
  c.ok = c.fit.ok && model_residuals(d, c.model, c.fit.u, c.in);
  if (!c.ok) return c;
  c.chi2 = chi2_of(c.in, d, all);
  const double N = 2.0 * d.states.size();
  c.bic = c.chi2 + c.dim * std::log(N);
  c.ho = c.in;
  if (c.dim > 0) {
    for (size_t fi = 0; fi < folds.size(); ++fi) {
      const auto& f = folds[fi];
      std::vector<bool> out(d.states.size(), false);
      for (int i : f) out[i] = true;
      std::vector<int> train;
      for (int i : all)
        if (!out[i]) train.push_back(i);
      std::vector<double> start = fi < base_fold_u.size() ? base_fold_u[fi] : std::vector<double>{};
      start.resize(c.dim, 0.0);
      const FitResult ff = fit_model(d, c.model, train, start, false, true);
      c.fold_u.push_back(ff.u);
      std::vector<Vector2d> r;
      if (!ff.ok || !model_residuals(d, c.model, ff.u, r)) {
        c.ok = false;
        return c;
      }
      for (int i : f) c.ho[i] = r[i];
    }
  }
  c.ho_rms_deg = rms_deg(c.ho);
  return c;
}

std::vector<Cand> evaluate_all(const FitData& d, const std::vector<std::vector<int>>& folds,
                               const std::vector<std::string>& base,
                               const std::vector<double>& base_u,
                               const std::vector<std::vector<double>>& base_fold_u,
                               const std::vector<std::string>& cands, int threads) {
  std::vector<Cand> out(cands.size());
  if (threads <= 1) {
    for (size_t i = 0; i < cands.size(); ++i)
      out[i] = evaluate(d, folds, base, base_u, base_fold_u, cands[i]);
    return out;
  }
  // Work queue over the candidates; results keep the candidates' order.
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i; (i = next++) < cands.size();)
      out[i] = evaluate(d, folds, base, base_u, base_fold_u, cands[i]);
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  return out;
}

bool indistinguishable(const FitData& d, const Cand& a, const Cand& b) {
  if (!a.detected || !b.detected) return false;
  if (std::fabs(a.bic - b.bic) < kConfuseBic) return true;
  return std::fabs(heldout_chi2(d, a) - heldout_chi2(d, b)) < kConfuseHeldout;
}

// Detection: likelihood-ratio test of base+candidate against the base, with
// Bonferroni over the candidates of the step. For a parameter-free candidate
// the prediction change dv is known, so under "no effect" (r0 . dv)/|dv| is
// standard normal: the test is one-sided in that direction.
double lrt_p(const FitData& d, const Cand& base, const Cand& c) {
  const int k = c.dim - base.dim;
  const double gain = base.chi2 - c.chi2;
  if (k > 0) return chi2_sf(std::max(0.0, gain), k);
  double dv2 = 0;
  for (size_t i = 0; i < d.states.size(); ++i)
    dv2 += (base.in[i] - c.in[i]).squaredNorm() / (d.sigma_rad[i] * d.sigma_rad[i]);
  if (dv2 <= 1e-12) return 1.0;
  const double z = (gain + dv2) / (2 * std::sqrt(dv2));
  return normal_sf(z);
}

// Sorted by BIC: the first detected candidate, unless it fails on held-out
// rows and a detected candidate that passes is within kWeighBic of it.
const Cand* pick_best(const std::vector<Cand>& cs) {
  const Cand* first = nullptr;
  for (const Cand& c : cs)
    if (c.name != "none" && c.ok && c.detected) {
      first = &c;
      break;
    }
  if (!first || first->cv_better) return first;
  for (const Cand& c : cs)
    if (c.name != "none" && c.ok && c.detected && c.cv_better && c.bic - first->bic < kWeighBic)
      return &c;
  return first;
}

const char* evidence_label(double dbic) {
  if (dbic <= -10) return "decisive";
  if (dbic <= -6) return "strong";
  if (dbic <= -2) return "positive";
  return "weak";
}

nlohmann::json params_json(const Spacecraft& sc, const Effect& e,
                           const std::vector<double>* sigma) {
  nlohmann::json j = nlohmann::json::object();
  const auto names = effect_param_names(e.name, sc);
  for (size_t i = 0; i < names.size(); ++i) {
    const double v = sigma ? (*sigma)[i] : e.params[i];
    j[names[i]] = std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
  }
  return j;
}

// Index of the effect's own parameters inside a model's free vector.
std::pair<int, int> block_of(const Spacecraft& sc, const std::vector<std::string>& model,
                             const std::string& name) {
  int at = 0;
  for (const auto& m : model) {
    const int k = effect_free_dim(m, sc);
    if (m == name) return {at, k};
    at += k;
  }
  return {at, 0};
}

}  // namespace

Diagnosis diagnose(const Spacecraft& sc, const ObsSet& obs, const DiagnoseOptions& opt) {
  Diagnosis out;
  FitData d;
  d.sc = &sc;
  for (const auto& r : obs.rows) {
    if (r.state.f.size() != sc.booms.size())
      throw InputError(obs.source + ":" + std::to_string(r.line) + ": boom count mismatch");
    d.states.push_back(r.state);
    d.obs.push_back(r.mpa);
    d.sigma_rad.push_back(r.sigma_deg / kRadDeg);
  }
  const size_t n = d.states.size();
  if (n < 2) throw InputError(obs.source + ": at least 2 observations are needed for a diagnosis");
  const double N = 2.0 * n;
  std::vector<double> sig;
  for (const auto& r : obs.rows) sig.push_back(r.sigma_deg);
  std::sort(sig.begin(), sig.end());
  out.noise_floor_deg =
      sig.size() % 2 ? sig[sig.size() / 2] : 0.5 * (sig[sig.size() / 2 - 1] + sig[sig.size() / 2]);

  std::vector<std::string> vocab;
  for (const auto& e : (opt.effects.empty() ? effect_names() : opt.effects)) {
    if (!is_effect(e))
      throw InputError("--effects: unknown effect \"" + e + "\" (see formats README sec. 5)");
    if (e != "none" && std::find(vocab.begin(), vocab.end(), e) == vocab.end()) vocab.push_back(e);
  }
  const int threads =
      opt.threads > 0 ? opt.threads : std::max(1u, std::thread::hardware_concurrency());
  const auto folds = make_folds(sc, d, opt.folds);

  // ---- the nominal model and where its gap lies
  Cand nominal = evaluate(d, folds, {}, {}, {}, "none");
  if (!nominal.ok)
    throw ConvergenceError("diagnose: the nominal model cannot be solved for every observation");
  nominal.detected = true;  // it is the reference, never "confused"
  nlohmann::json j;
  j["format"] = "boomtab.diagnosis/1";
  j["n_obs"] = n;
  j["noise_floor_deg"] = out.noise_floor_deg;
  nlohmann::json gap;
  gap["rms_deg"] = rms_deg(nominal.in);
  gap["chi2_per_dof"] = nominal.chi2 / N;
  {
    struct Acc {
      std::string dim;
      int n = 0;
      double s2 = 0, chi2 = 0;
    };
    std::map<std::string, Acc> reg;
    for (size_t i = 0; i < n; ++i) {
      const ObsState& s = d.states[i];
      const double c2 = nominal.in[i].squaredNorm() / (d.sigma_rad[i] * d.sigma_rad[i]);
      std::vector<std::pair<std::string, std::string>> keys;
      const std::string cls = state_class(sc, s);
      keys.push_back({"fuel", fuel_band(s.fuel)});
      keys.push_back({"state", cls == "intact" ? "intact" : "broken"});
      for (size_t b = 0; b < s.f.size(); ++b)
        if (s.f[b] < 1) {
          keys.push_back({"boom", "boom " + std::to_string(b + 1) + " broken"});
          const BoomParts& bp = sc.booms[b].parts;
          keys.push_back({"region", "boom " + std::to_string(b + 1) + " cut in " +
                                        bp.region_name(s.f[b] * bp.length())});
        }
      keys.push_back({"cell", cls + ", " + fuel_band(s.fuel)});
      for (const auto& [dim, k] : keys) {
        Acc& a = reg[k];
        if (a.dim.empty())
          a.dim = dim;
        else if (a.dim != dim && dim == "cell")
          continue;  // "intact, fuel .." never equals another key
        a.n++;
        a.s2 += nominal.in[i].squaredNorm();
        a.chi2 += c2;
      }
    }
    std::vector<std::pair<std::string, Acc>> v(reg.begin(), reg.end());
    // Most of the gap first: chi2 in excess of the noise expectation (2 per row).
    std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) {
      return a.second.chi2 - 2 * a.second.n > b.second.chi2 - 2 * b.second.n;
    });
    nlohmann::json br = nlohmann::json::array();
    for (const auto& [k, a] : v) {
      br.push_back(
          {{"regime", k},
           {"n", a.n},
           {"rms_deg", std::sqrt(a.s2 / a.n) * kRadDeg},
           {"chi2_per_dof", a.chi2 / (2.0 * a.n)},
           {"x-dimension", a.dim},
           {"x-gap_share", nominal.chi2 - N > 0 ? (a.chi2 - 2 * a.n) / (nominal.chi2 - N) : 0.0}});
    }
    gap["by_regime"] = br;
  }
  j["gap"] = gap;

  // ---- step 1: every effect alone on top of the nominal model
  std::vector<Cand> c1 = evaluate_all(d, folds, {}, {}, {}, vocab, threads);
  const double alpha1 = opt.alpha / std::max<size_t>(1, vocab.size());
  for (Cand& c : c1) {
    c.ho_before_deg = nominal.ho_rms_deg;
    if (!c.ok) continue;
    c.delta_bic = c.bic - nominal.bic;
    c.p = lrt_p(d, nominal, c);
    c.detected = c.p < alpha1;
    c.cv_better = heldout_chi2(d, c) < heldout_chi2(d, nominal) + kCvSlack;
    c.shrink = nominal.ho_rms_deg > 0 ? 1 - c.ho_rms_deg / nominal.ho_rms_deg : 0;
  }
  Cand none_c = nominal;
  none_c.name = "none";
  c1.push_back(none_c);
  std::stable_sort(c1.begin(), c1.end(), [](const Cand& a, const Cand& b) {
    if (a.ok != b.ok) return a.ok;
    if (a.bic != b.bic) return a.bic < b.bic;
    return a.name == "none" && b.name != "none";  // a tie is no evidence
  });
  for (Cand& a : c1)
    for (const Cand& b : c1)
      if (&a != &b && a.name != "none" && b.name != "none" && a.ok && b.ok &&
          indistinguishable(d, a, b))
        a.confused.push_back(b.name);
  // Verdict: the best BIC among effects that beat noise and also predict
  // held-out rows better than the nominal model; a BIC-best effect that fails
  // on held-out rows hands over to the next candidates, not to `none`.
  const Cand* verdict = pick_best(c1);
  std::vector<int> held_ranks(c1.size());
  {
    std::vector<int> idx(c1.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(),
                     [&](int a, int b) { return c1[a].ho_rms_deg < c1[b].ho_rms_deg; });
    for (size_t r = 0; r < idx.size(); ++r) held_ranks[idx[r]] = (int)r + 1;
  }
  nlohmann::json effects = nlohmann::json::array();
  for (size_t i = 0; i < c1.size(); ++i) {
    const Cand& c = c1[i];
    nlohmann::json e;
    e["name"] = c.name;
    if (c.name == "none") {
      e["params"] = nlohmann::json::object();
      e["sigma"] = nlohmann::json::object();
    } else {
      e["params"] =
          c.ok ? params_json(sc, c.fit.effects.back(), nullptr) : nlohmann::json::object();
      e["sigma"] = c.ok ? params_json(sc, c.fit.effects.back(), &c.fit.sigma.back())
                        : nlohmann::json::object();
    }
    e["delta_bic"] = c.ok ? nlohmann::json(c.delta_bic) : nlohmann::json(nullptr);
    e["heldout_rms_before_deg"] = nominal.ho_rms_deg;
    e["heldout_rms_after_deg"] = c.ok ? nlohmann::json(c.ho_rms_deg) : nlohmann::json(nullptr);
    e["shrink"] = c.ok ? nlohmann::json(c.shrink) : nlohmann::json(nullptr);
    e["confused_with"] = c.confused;
    e["x-n_params"] = c.dim;
    e["x-chi2"] = c.chi2;
    e["x-p_value"] = c.p;
    e["x-beats_noise"] = c.name != "none" && c.detected;
    e["x-heldout_rank"] = held_ranks[i];
    if (!c.ok) e["x-error"] = "fit failed (model not solvable near these parameters)";
    effects.push_back(e);
  }
  j["effects"] = effects;

  nlohmann::json vj;
  Cand cur = nominal;
  if (verdict) {
    out.verdict = verdict->name;
    out.confused_with = verdict->confused;
    cur = *verdict;
    vj["effect"] = verdict->name;
    vj["evidence"] = evidence_label(verdict->delta_bic);
    vj["confused_with"] = verdict->confused;
  } else {
    out.verdict = "none";
    vj["effect"] = "none";
    vj["evidence"] = "noise";
    vj["confused_with"] = nlohmann::json::array();
  }

  // ---- forward selection: more effects while a significant gap is left
  nlohmann::json added = nlohmann::json::array();
  nlohmann::json steps = nlohmann::json::array();
  for (int step = 0; verdict && step < opt.max_added; ++step) {
    const double gap_p = chi2_sf(cur.chi2, std::max(1.0, N - cur.dim));
    // The remaining gap is judged along each candidate's own direction (its
    // likelihood-ratio test below), which is sharper than chi2 vs its dof;
    // the latter is reported.
    nlohmann::json sj{
        {"model", cur.model}, {"chi2", cur.chi2}, {"dof", N - cur.dim}, {"gap_p_value", gap_p}};
    std::vector<std::string> rest;
    for (const auto& e : vocab)
      if (std::find(cur.model.begin(), cur.model.end(), e) == cur.model.end()) rest.push_back(e);
    if (rest.empty()) break;
    std::vector<Cand> cs = evaluate_all(d, folds, cur.model, cur.fit.u, cur.fold_u, rest, threads);
    const double alpha = opt.alpha / rest.size();
    for (Cand& c : cs) {
      if (!c.ok) continue;
      c.delta_bic = c.bic - cur.bic;
      c.p = lrt_p(d, cur, c);
      c.detected = c.p < alpha;
      c.ho_before_deg = cur.ho_rms_deg;
      c.cv_better = heldout_chi2(d, c) < heldout_chi2(d, cur) + kCvSlack;
      c.shrink = cur.ho_rms_deg > 0 ? 1 - c.ho_rms_deg / cur.ho_rms_deg : 0;
    }
    std::stable_sort(cs.begin(), cs.end(), [](const Cand& a, const Cand& b) {
      if (a.ok != b.ok) return a.ok;
      return a.bic < b.bic;
    });
    const Cand* pick = pick_best(cs);
    if (pick && !(pick->delta_bic < 0)) pick = nullptr;
    if (!pick) {
      sj["stop"] = "no further effect beats noise";
      steps.push_back(sj);
      break;
    }
    Cand next = *pick;
    for (const Cand& c : cs)
      if (&c != pick && c.ok && indistinguishable(d, *pick, c)) next.confused.push_back(c.name);
    // Parameters strongly correlated with an accepted effect's: not separable.
    const auto [pa, pk] = block_of(sc, next.model, next.name);
    for (const auto& m : cur.model) {
      const auto [qa, qk] = block_of(sc, next.model, m);
      bool corr = false;
      for (int a = pa; a < pa + pk; ++a)
        for (int b = qa; b < qa + qk; ++b)
          corr = corr || std::fabs(next.fit.corr(a, b)) > kConfuseCorr;
      if (corr) next.confused.push_back(m);
    }
    nlohmann::json aj{
        {"name", next.name}, {"delta_bic", next.delta_bic}, {"confused_with", next.confused}};
    aj["x-params"] = params_json(sc, next.fit.effects.back(), nullptr);
    aj["x-sigma"] = params_json(sc, next.fit.effects.back(), &next.fit.sigma.back());
    aj["x-p_value"] = next.p;
    aj["x-heldout_rms_before_deg"] = cur.ho_rms_deg;
    aj["x-heldout_rms_after_deg"] = next.ho_rms_deg;
    added.push_back(aj);
    sj["added"] = next.name;
    steps.push_back(sj);
    out.added.push_back(next.name);
    out.added_confused_with.push_back(next.confused);
    cur = next;
  }
  // Swap test for a model of several effects: an effect outside the model
  // that replaces one inside it at a BIC cost below kConfuseBic is confused
  // with it (judged with the others present, which step 1 could not do).
  if (cur.model.size() >= 2) {
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    for (size_t k = 0; k < cur.model.size(); ++k) {
      std::vector<std::string>& conf = k == 0 ? out.confused_with : out.added_confused_with[k - 1];
      for (const auto& alt : vocab) {
        if (std::find(cur.model.begin(), cur.model.end(), alt) != cur.model.end()) continue;
        if (std::find(conf.begin(), conf.end(), alt) != conf.end()) continue;
        std::vector<std::string> m = cur.model;
        m[k] = alt;
        std::vector<double> u0;
        for (size_t q = 0; q < cur.model.size(); ++q) {
          const auto [a0, ak] = block_of(sc, cur.model, cur.model[q]);
          for (int i = 0; i < (q == k ? effect_free_dim(alt, sc) : ak); ++i)
            u0.push_back(q == k ? 0.0 : cur.fit.u[a0 + i]);
        }
        const FitResult f = fit_model(d, m, all, u0, false);
        if (f.ok && f.chi2 + model_dim(sc, m) * std::log(N) - cur.bic < kConfuseBic)
          conf.push_back(alt);
      }
    }
    vj["confused_with"] = out.confused_with;
    for (size_t k = 1; k < cur.model.size(); ++k)
      added[k - 1]["confused_with"] = out.added_confused_with[k - 1];
  }
  vj["added"] = added;
  // The final model, jointly fitted, and how far it shrinks the held-out gap.
  vj["x-model"] = cur.model;
  nlohmann::json fin = nlohmann::json::array();
  for (size_t k = 0; k < cur.fit.effects.size(); ++k)
    fin.push_back({{"name", cur.fit.effects[k].name},
                   {"params", params_json(sc, cur.fit.effects[k], nullptr)},
                   {"sigma", params_json(sc, cur.fit.effects[k], &cur.fit.sigma[k])}});
  vj["x-fitted"] = fin;
  vj["x-heldout_rms_before_deg"] = nominal.ho_rms_deg;
  vj["x-heldout_rms_after_deg"] = cur.ho_rms_deg;
  vj["x-shrink"] = nominal.ho_rms_deg > 0 ? 1 - cur.ho_rms_deg / nominal.ho_rms_deg : 0;
  vj["x-remaining_chi2_per_dof"] = cur.chi2 / std::max(1.0, N - cur.dim);
  vj["x-selection"] = steps;
  j["verdict"] = vj;
  out.final_effects = cur.fit.effects;
  out.final_sigma = cur.fit.sigma;
  out.heldout_before_deg = nominal.ho_rms_deg;
  out.heldout_after_deg = cur.ho_rms_deg;
  for (size_t i = 0; i < n; ++i) {
    out.before_deg.push_back(nominal.in[i].norm() * kRadDeg);
    out.after_deg.push_back(cur.ho[i].norm() * kRadDeg);
  }
  out.json = j;

  // ---- human-readable summary
  std::ostringstream os;
  char b[256];
  std::snprintf(b, sizeof b,
                "%zu observations, noise floor %.4g deg per axis (pure noise: RMS %.4g deg)\n", n,
                out.noise_floor_deg, out.noise_floor_deg * std::sqrt(2.0));
  os << b;
  std::snprintf(b, sizeof b, "gap of the nominal model: RMS %.4g deg, chi2/dof %.3g\n",
                rms_deg(nominal.in), nominal.chi2 / N);
  os << b << "where (most of the gap first):\n";
  int shown = 0;
  for (const auto& r : gap["by_regime"]) {
    if (shown++ >= 8) break;
    std::snprintf(b, sizeof b, "  %-48s n=%-3d RMS %.4g deg  chi2/dof %.3g\n",
                  r["regime"].get<std::string>().c_str(), r["n"].get<int>(),
                  r["rms_deg"].get<double>(), r["chi2_per_dof"].get<double>());
    os << b;
  }
  os << "which (each effect alone, best BIC first):\n";
  for (const Cand& c : c1) {
    std::string ps;
    if (c.ok && c.name != "none") {
      const Effect& e = c.fit.effects.back();
      const auto names = effect_param_names(e.name, sc);
      for (size_t k = 0; k < names.size(); ++k) {
        char q[96];
        std::snprintf(q, sizeof q, "%s%s=%.4g±%.2g", k ? " " : "", names[k].c_str(), e.params[k],
                      c.fit.sigma.back()[k]);
        ps += q;
      }
    }
    std::snprintf(b, sizeof b, "  %-20s dBIC %9.1f  held-out %.4g -> %.4g deg%s  %s\n",
                  c.name.c_str(), c.name == "none" ? 0.0 : c.delta_bic, nominal.ho_rms_deg,
                  c.ho_rms_deg, c.name != "none" && c.detected ? "  beats noise" : "", ps.c_str());
    os << b;
    if (!c.confused.empty()) {
      os << "                       confused with:";
      for (const auto& s : c.confused) os << " " << s;
      os << "\n";
    }
  }
  os << "verdict: " << out.verdict;
  if (verdict) os << " (" << evidence_label(verdict->delta_bic) << ")";
  if (!out.confused_with.empty()) {
    os << ", indistinguishable here from:";
    for (const auto& s : out.confused_with) os << " " << s;
  }
  os << "\n";
  for (size_t k = 0; k < out.added.size(); ++k)
    os << "  + " << out.added[k] << " (forward selection)\n";
  std::snprintf(b, sizeof b, "how far: held-out RMS %.4g -> %.4g deg (gap shrinks by %.0f %%)\n",
                nominal.ho_rms_deg, cur.ho_rms_deg,
                100 * (nominal.ho_rms_deg > 0 ? 1 - cur.ho_rms_deg / nominal.ho_rms_deg : 0));
  os << b;
  out.summary = os.str();
  return out;
}

}  // namespace boomtab::diag
