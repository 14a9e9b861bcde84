#include "diagnose/select.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "diagnose/fit.hpp"
#include "diagnose/stats.hpp"

namespace boomtab::diag {

namespace {

constexpr double kRadDeg = 180.0 / M_PI;

// Linear fits of one linearization, each subset fitted once.
struct Engine {
  const Linearization& L;
  std::map<unsigned, LinFit> cache;
  explicit Engine(const Linearization& l) : L(l) {}
  const LinFit& get(unsigned m) {
    auto it = cache.find(m);
    if (it == cache.end()) it = cache.emplace(m, lin_fit(L, m, true)).first;
    return it->second;
  }
};

double log_n(const FitData& d) {
  return std::log(2.0 * d.n());
}

// Likelihood-ratio test of a model against itself without vocab effect v
// (`without`: the mask of that smaller model). For a parameter-free effect
// the prediction change dv is fixed, so under "no effect" (r0 . dv)/|dv| is
// standard normal: one-sided in its direction, and an effect that makes the
// fit worse never passes. The free parameters of the other members are
// refitted with and without the switch, so only the part of dv they cannot
// absorb counts: dv projected off their columns (a switch of a huge raw
// change that the others almost cancel is judged by what is left of it).
double lrt_p(const Linearization& L, double chi2_without, double chi2_with, int v,
             unsigned without) {
  const double gain = chi2_without - chi2_with;
  if (L.ncol[v] > 0) return chi2_sf(std::max(0.0, gain), L.ncol[v]);
  if (!(gain > 0)) return 1.0;
  const int c = L.P + 1 + L.toggle[v];
  double dv2 = L.Q(c, c);
  const std::vector<int> cols = lin_columns(L, without);
  if (!cols.empty()) {
    const int k = int(cols.size());
    Eigen::MatrixXd G(k, k);
    Eigen::VectorXd g(k);
    for (int i = 0; i < k; ++i) {
      g(i) = L.Q(cols[i], c);
      for (int j = 0; j < k; ++j) G(i, j) = L.Q(cols[i], cols[j]);
    }
    dv2 -= g.dot(G.completeOrthogonalDecomposition().pseudoInverse() * g);
  }
  if (dv2 <= 1e-12) return 1.0;
  return normal_sf((gain + dv2) / (2 * std::sqrt(dv2)));
}

// Every member beats noise against the model without it (Bonferroni over
// the vocabulary), lowers the BIC and does not make held-out rows worse.
bool admissible(Engine& E, unsigned mask, double alpha_each) {
  const LinFit& f = E.get(mask);
  if (!f.ok) return false;
  for (size_t v = 0; v < E.L.vocab.size(); ++v) {
    if (!(mask >> v & 1u)) continue;
    const LinFit& s = E.get(mask & ~(1u << v));
    if (!(f.bic < s.bic) || f.ho_chi2 > s.ho_chi2 + kHeldoutWorse) return false;
    if (!(lrt_p(E.L, s.chi2, f.chi2, int(v), mask & ~(1u << v)) < alpha_each)) return false;
  }
  return true;
}

int popcount(unsigned m) {
  return __builtin_popcount(m);
}

unsigned best_subset(Engine& E, int max_members, double alpha_each) {
  unsigned best = 0;
  double best_bic = E.get(0).bic;
  const unsigned all = (1u << E.L.vocab.size()) - 1;
  for (unsigned m = 1; m <= all; ++m) {
    if (popcount(m) > max_members) continue;
    const double b = E.get(m).bic;
    if (b < best_bic - 1e-9 && admissible(E, m, alpha_each)) {
      best = m;
      best_bic = b;
    }
  }
  return best;
}

double rms_deg(const std::vector<Vector2d>& r) {
  double s = 0;
  for (const auto& v : r) s += v.squaredNorm();
  return r.empty() ? 0 : std::sqrt(s / r.size()) * kRadDeg;
}

struct SingleCtx {
  const FitData& d;
  const std::vector<std::vector<int>>& folds;
  const Linearization& L0;
  double nominal_chi2, nominal_rms, alpha_each;
};

EffectScore score_single(const SingleCtx& c, size_t v) {
  const Spacecraft& sc = *c.d.sc;
  EffectScore e;
  e.name = c.L0.vocab[v];
  e.n_params = c.L0.ncol[v];
  e.heldout_rms_before_deg = c.nominal_rms;
  const LinFit f0 = lin_fit(c.L0, 1u << v, true);
  const Refined r = refine(c.d, f0);
  e.ok = r.ok;
  if (!r.ok) {
    e.error = "fit failed (model not solvable or unphysical near these parameters)";
    return e;
  }
  e.refit = r.refit;
  // A refitted effect is relinearised at its own solution for its held-out
  // scores and covariance; otherwise the nominal linearisation is exact enough.
  Linearization Le;
  if (r.refit) Le = linearize(c.d, r.point, {e.name}, c.folds);
  const Linearization& L = r.refit ? Le : c.L0;
  const LinFit f = r.refit ? lin_fit(Le, 1u, true) : f0;
  e.fitted = model_effects(sc, {e.name}, r.point.u)[0];
  e.sigma = physical_sigma(sc, {e.name}, f.cov, f.null)[0];
  e.chi2 = r.chi2;
  e.delta_bic = r.chi2 + e.n_params * log_n(c.d) - c.nominal_chi2;
  e.p_value = lrt_p(c.L0, c.nominal_chi2, r.chi2, int(v), 0);
  e.heldout_chi2 = f.ho_chi2;
  e.heldout_gain = c.nominal_chi2 - f.ho_chi2;
  e.heldout_rms_after_deg = rms_deg(heldout_residuals(L, f));
  e.shrink = c.nominal_rms > 0 ? 1 - e.heldout_rms_after_deg / c.nominal_rms : 0;
  e.beats_noise = e.p_value < c.alpha_each && e.delta_bic < 0 && e.heldout_gain >= -kHeldoutWorse;
  return e;
}

void rank_and_confuse(std::vector<EffectScore>& es) {
  std::stable_sort(es.begin(), es.end(), [](const EffectScore& a, const EffectScore& b) {
    if (a.ok != b.ok) return a.ok;
    if (a.delta_bic != b.delta_bic) return a.delta_bic < b.delta_bic;
    return a.name == "none" && b.name != "none";  // a tie is no evidence
  });
  std::vector<size_t> idx(es.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
    return es[a].heldout_rms_after_deg < es[b].heldout_rms_after_deg;
  });
  for (size_t r = 0; r < idx.size(); ++r) es[idx[r]].heldout_rank = int(r) + 1;
  for (auto& a : es)
    for (const auto& b : es)
      if (&a != &b && a.beats_noise && b.beats_noise &&
          (std::fabs(a.delta_bic - b.delta_bic) < kConfuseBic ||
           std::fabs(a.heldout_chi2 - b.heldout_chi2) < kConfuseHeldout))
        a.confused_with.push_back(b.name);
}

EffectScore none_score(const LinFit& nom, double nominal_rms) {
  EffectScore e;
  e.name = "none";
  e.fitted = {"none", {}};
  e.ok = true;
  e.chi2 = nom.chi2;
  e.heldout_chi2 = nom.chi2;
  e.heldout_rms_before_deg = e.heldout_rms_after_deg = nominal_rms;
  return e;
}

// The model the search settles on: the best admissible subset on a
// linearisation at the model itself (so its own nonlinearity is accounted
// for), starting at the best single effect.
unsigned settle(const FitData& d, const std::vector<std::vector<int>>& folds,
                const std::vector<std::string>& vocab, const SelectOptions& opt, double alpha_each,
                Linearization& L) {
  unsigned chosen = 0;
  for (int round = 0; round < 5; ++round) {
    Engine E(L);
    chosen = best_subset(E, opt.max_members, alpha_each);
    if (chosen == mask_of(L, L.at.model)) return chosen;
    const Refined r = refine(d, E.get(chosen));
    if (!r.ok) return mask_of(L, L.at.model);  // cannot move there: stay
    L = linearize(d, r.point, vocab, folds);
  }
  return mask_of(L, L.at.model);
}

// Alternatives that fit as well as member v of the final model when they
// replace it (each beating noise in its place), checked by an exact fit.
std::vector<std::string> swaps_of(const FitData& d, Engine& E, unsigned chosen, size_t v,
                                  double chosen_bic, double alpha_each,
                                  std::vector<unsigned>* masks) {
  const Linearization& L = E.L;
  const LinFit& f = E.get(chosen);
  std::vector<std::string> out;
  for (size_t a = 0; a < L.vocab.size(); ++a) {
    if (chosen >> a & 1u) continue;
    const unsigned m = (chosen & ~(1u << v)) | (1u << a);
    const LinFit& g = E.get(m);
    const LinFit& g0 = E.get(m & ~(1u << a));
    if (!g.ok) continue;
    if (std::fabs(g.bic - f.bic) > 2 * kConfuseBic &&
        std::fabs(g.ho_chi2 - f.ho_chi2) > 2 * kConfuseHeldout)
      continue;
    const Refined r = refine(d, g);  // the linear model far from its point: check exactly
    if (!r.ok) continue;
    const double bic = r.chi2 + g.k * log_n(d);
    const bool beats =
        bic < g0.bic && lrt_p(L, g0.chi2, r.chi2, int(a), m & ~(1u << a)) < alpha_each;
    if (beats && (std::fabs(bic - chosen_bic) < kConfuseBic ||
                  std::fabs(g.ho_chi2 - f.ho_chi2) < kConfuseHeldout)) {
      out.push_back(L.vocab[a]);
      if (masks) masks->push_back(m);
    }
  }
  return out;
}

void order_members(const FitData& d, Engine& E, unsigned chosen, Selection& S, double alpha_each) {
  const Linearization& L = E.L;
  std::vector<size_t> vs;
  for (size_t v = 0; v < L.vocab.size(); ++v)
    if (chosen >> v & 1u) vs.push_back(v);
  auto gain = [&](size_t v) { return E.get(chosen & ~(1u << v)).chi2 - E.get(chosen).chi2; };
  std::stable_sort(vs.begin(), vs.end(), [&](size_t a, size_t b) { return gain(a) > gain(b); });
  const auto fitted = model_effects(*d.sc, S.point.model, S.point.u);
  const auto sig = physical_sigma(*d.sc, S.fit.model, S.fit.cov, S.fit.null);
  const double chosen_bic = chi2_of(d, L.rstar) + S.fit.k * log_n(d);
  unsigned prefix = 0;
  for (size_t v : vs) {
    const LinFit& before = E.get(prefix);
    prefix |= 1u << v;
    const LinFit& now = E.get(prefix);
    Member m;
    m.name = L.vocab[v];
    const size_t at = size_t(std::find(S.point.model.begin(), S.point.model.end(), m.name) -
                             S.point.model.begin());
    m.fitted = fitted[at];
    m.sigma = sig[at];
    m.delta_bic = now.bic - before.bic;
    m.p_value = lrt_p(L, before.chi2, now.chi2, int(v), before.mask);
    m.heldout_before_deg = rms_deg(heldout_residuals(L, before));
    m.heldout_after_deg = rms_deg(heldout_residuals(L, now));
    m.confused_with = swaps_of(d, E, chosen, v, chosen_bic, alpha_each,
                               S.members.empty() ? &S.confused_masks : nullptr);
    S.members.push_back(m);
  }
}

// Members whose parameters the rows cannot tell apart (|correlation| > 0.95).
void correlated_members(const Spacecraft& sc, Selection& S) {
  const Eigen::MatrixXd& C = S.fit.cov;
  for (auto& a : S.members)
    for (const auto& b : S.members) {
      if (&a == &b) continue;
      const Block ba = block_of(sc, S.fit.model, a.name), bb = block_of(sc, S.fit.model, b.name);
      bool corr = false;
      for (int i = ba.at; i < ba.at + ba.k; ++i)
        for (int j = bb.at; j < bb.at + bb.k; ++j)
          corr = corr || std::fabs(C(i, j)) > kConfuseCorr * std::sqrt(C(i, i) * C(j, j));
      if (corr && std::find(a.confused_with.begin(), a.confused_with.end(), b.name) ==
                      a.confused_with.end())
        a.confused_with.push_back(b.name);
    }
}

}  // namespace

Selection select_model(const FitData& d, const std::vector<std::vector<int>>& folds,
                       const std::vector<std::string>& vocab, const SelectOptions& opt) {
  Selection S;
  S.nominal = linearize(d, {}, vocab, folds);
  const LinFit nom = lin_fit(S.nominal, 0, true);
  const double nominal_rms = rms_deg(S.nominal.rstar);
  const double alpha_each = opt.alpha / std::max<size_t>(1, vocab.size());
  const SingleCtx ctx{d, folds, S.nominal, nom.chi2, nominal_rms, alpha_each};
  for (size_t v = 0; v < vocab.size(); ++v) S.effects.push_back(score_single(ctx, v));
  // Start where the best single effect is (exact numbers), so a large,
  // nonlinear effect is linearised at its own solution.
  const EffectScore* best = nullptr;
  for (const auto& e : S.effects)
    if (e.ok && e.beats_noise && (!best || e.delta_bic < best->delta_bic)) best = &e;
  Linearization L = S.nominal;
  if (best) {
    const LinFit f = lin_fit(S.nominal, mask_of(S.nominal, {best->name}), false);
    const Refined r = refine(d, f);
    if (r.ok) L = linearize(d, r.point, vocab, folds);
  }
  S.effects.push_back(none_score(nom, nominal_rms));
  rank_and_confuse(S.effects);
  const unsigned chosen = settle(d, folds, vocab, opt, alpha_each, L);
  S.at = L;
  S.point = L.at;
  Engine E(S.at);
  S.fit = E.get(chosen);
  order_members(d, E, chosen, S, alpha_each);
  correlated_members(*d.sc, S);
  for (unsigned m : S.confused_masks) S.confused_models.push_back(model_of(S.at, m));
  return S;
}

std::vector<std::vector<double>> physical_sigma(const Spacecraft& sc,
                                                const std::vector<std::string>& effects,
                                                const Eigen::MatrixXd& cov,
                                                const Eigen::MatrixXd& null) {
  std::vector<std::vector<double>> out;
  int at = 0;
  for (const auto& name : effects) {
    const int k = effect_free_dim(name, sc);
    const std::vector<double> s = effect_param_scales(name, sc);
    const Eigen::MatrixXd T = full_from_free_jacobian(name, sc);
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(k, k);
    for (int i = 0; i < k; ++i) S(i, i) = s[i];
    const Eigen::MatrixXd A = T * S;  // physical per free unit
    const Eigen::MatrixXd F = A * cov.block(at, at, k, k) * A.transpose();
    std::vector<double> sg(F.rows());
    for (int i = 0; i < F.rows(); ++i) {
      sg[i] = std::sqrt(std::max(0.0, F(i, i)));
      for (int j = 0; j < null.cols(); ++j)
        if (std::fabs((A.row(i) * null.col(j).segment(at, k))(0)) > 1e-9 * (s.empty() ? 1 : s[0]))
          sg[i] = INFINITY;
    }
    out.push_back(sg);
    at += k;
  }
  return out;
}

Refined refine(const FitData& d, const LinFit& f) {
  Refined r;
  r.point = {f.model, f.u};
  std::vector<Vector2d> res;
  if (f.ok && model_residuals(d, f.model, f.u, res)) {
    r.chi2 = chi2_of(d, res);
    // One Gauss-Newton step landed where the linear model said: done.
    if (std::fabs(r.chi2 - f.chi2) <= 1 + 1e-3 * f.chi2) {
      r.ok = true;
      return r;
    }
  }
  std::vector<double> start = f.u;
  size_t at = 0;
  for (const auto& name : f.model) {
    const int k = effect_free_dim(name, *d.sc);
    const std::vector<double> s = effect_param_scales(name, *d.sc);
    if (effect_bounded(name))
      for (int i = 0; i < k; ++i) start[at + i] = std::max(start[at + i], -0.85 / s[i]);
    at += k;
  }
  const FitResult fr = fit_model(d, f.model, start);
  r.point.u = fr.u;
  r.chi2 = fr.chi2;
  r.refit = true;
  r.ok = fr.ok && model_physical(*d.sc, f.model, fr.u);
  return r;
}

std::vector<Vector2d> heldout_residuals(const Linearization& L, const LinFit& f) {
  std::vector<Vector2d> out(L.d->n(), Vector2d::Zero());
  for (size_t fo = 0; fo < L.folds.size(); ++fo) {
    const Eigen::VectorXd z =
        f.k > 0 ? lin_coeffs(L, f.mask, f.fold_u[fo]) : lin_coeffs(L, f.mask, {});
    for (int i : L.folds[fo]) out[i] = (L.X.middleRows(2 * i, 2) * z) * L.d->sigma_rad[i];
  }
  return out;
}

}  // namespace boomtab::diag
