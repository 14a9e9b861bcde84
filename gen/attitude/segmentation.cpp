#include "attitude/segmentation.hpp"

#include <algorithm>
#include <cmath>

#include "attitude/nutation.hpp"

namespace boomtab::att {

namespace {

double excess(const Window& w) {
  const double nu = 2.0 * w.n() - 4;
  return w.z * std::sqrt(2 * nu);
}

// Usable windows before index w (nearest first), at most `count`.
std::vector<size_t> usable_before(const std::vector<Window>& ws, size_t w, size_t count,
                                  size_t min_sample) {
  std::vector<size_t> out;
  for (size_t k = w; k-- > 0 && out.size() < count;)
    if (ws[k].usable && ws[k].i0 >= min_sample) out.push_back(k);
  return out;
}

std::vector<size_t> usable_after(const std::vector<Window>& ws, size_t w, size_t count,
                                 size_t max_sample) {
  std::vector<size_t> out;
  for (size_t k = w; k < ws.size() && out.size() < count; ++k)
    if (ws[k].usable && ws[k].i1 <= max_sample) out.push_back(k);
  return out;
}

// The nutation of the block [i0, next_k) whose first window is w_first:
// tau from the windows, lambda from the periodogram, both refined by Ceres.
NutationFit guess_nutation(const Prepared& p, const std::vector<Window>& ws,
                           const Eigen::Vector2d& sigma, size_t i0, size_t next_k, size_t w_first,
                           size_t max_samples, NutationTerm* start) {
  Block blk;
  blk.i0 = i0;
  blk.i1 = next_k;
  const SteadyFit f =
      steady_fit(p, i0, std::min(next_k, i0 + 4 * static_cast<size_t>(ws[w_first].n()) + 8));
  blk.H = f.H;
  blk.frame = TangentFrame(f.m);
  blk.t_ref = 0.5 * (p.d->t[blk.i0] + p.d->t[blk.i1 - 1]);
  size_t w_end = w_first;
  while (w_end < ws.size() && ws[w_end].i1 <= next_k) ++w_end;
  const double len = ws[w_first].t1 - ws[w_first].t0;
  start->onset = p.d->t[i0];
  start->i_start = i0;
  start->tau = tau_from_windows(ws, w_first, w_end, start->onset, len,
                                1e3 * (p.d->t[next_k - 1] - start->onset + len), 10 * len);
  return fit_nutation(p, blk, blk.i0, blk.i1, *start, 1.5 * p.spin, sigma, nullptr, max_samples);
}

}  // namespace

std::vector<Onset> onset_candidates(const std::vector<Window>& ws, double z_threshold,
                                    bool* initial_nutation) {
  // An onset is a nutating window well above the three usable windows
  // before the previous one, so the tail of a decaying nutation, which
  // hovers about the threshold, does not start new ones.  The previous
  // window is left out of the baseline: an onset inside it raises its
  // scatter part-way, which would hide a rise on top of a nutation already
  // present (an event during the decay of an earlier one).  After an
  // onset the next three windows start none: their baseline still holds
  // the rise of the first (a window the onset straddled would otherwise
  // make the full window after it look like a second onset).
  std::vector<size_t> usable;
  for (size_t k = 0; k < ws.size(); ++k)
    if (ws[k].usable) usable.push_back(k);
  std::vector<bool> fired(usable.size(), false);
  // Each window's baseline (NaN before two windows) and the bar it sets.
  std::vector<double> base(usable.size(), NAN), bar(usable.size(), NAN);
  std::vector<double> recent;  // usable windows, oldest first, at most four
  *initial_nutation = false;
  int quiet_for = 0;  // usable windows left that may not start an onset
  for (size_t u = 0; u < usable.size(); ++u) {
    const Window& w = ws[usable[u]];
    if (recent.empty()) *initial_nutation = w.nutating;
    if (recent.size() >= 2) {
      base[u] = *std::max_element(recent.begin(), recent.end() - 1);
      bar[u] = 4 * std::max(base[u], 1.0) + z_threshold;
    }
    const bool fire = recent.size() >= 2 && quiet_for == 0 && w.nutating && w.z > bar[u];
    fired[u] = fire;
    quiet_for = fire ? 3 : std::max(quiet_for - 1, 0);
    recent.push_back(w.z);
    if (recent.size() > 4) recent.erase(recent.begin());
  }
  // A nutation a few times the noise raises each window only a little,
  // but for as long as it decays.  So, out of a quiet stretch (the same
  // baseline, of three windows there, below z = 2) and with no onset of the rule
  // above from three windows before to three after, a nutating window
  // also starts one when the sum of its and the next three usable
  // windows' z, over sqrt(4) (a z itself on noise), clears the same bar
  // (seed 11 kick file 10: an 88 arcsec pulse in 29.6 arcsec of noise at
  // 1 Hz gave windows of z 9.9, 8.1, 4.7, 13.9 after one it straddled, the
  // first 0.1 under the single-window bar and the others behind a baseline
  // the straddled one had raised; missed, the pulse's nutation passed for
  // noise and raised the noise estimate by a quarter).  The quiet stretch
  // keeps it out of a decaying nutation (whose windows wander about the
  // threshold), the distance from the other rule's onsets keeps it from
  // placing one disturbance twice (a window just before a large onset
  // would sum that onset's windows).
  constexpr size_t kAhead = 4;
  for (size_t u = 4; u + kAhead <= usable.size(); ++u) {
    const Window& w = ws[usable[u]];
    if (!w.nutating) continue;
    bool near = false;
    for (size_t j = u - 3; j < u + kAhead; ++j) near = near || fired[j];
    if (near) continue;
    if (!(base[u] < 2)) continue;
    double sum = 0;
    for (size_t j = 0; j < kAhead; ++j) sum += ws[usable[u + j]].z;
    if (sum / std::sqrt(double(kAhead)) > bar[u]) {
      fired[u] = true;
      u += kAhead;  // its own windows start no second one
    }
  }
  std::vector<Onset> out;
  for (size_t u = 0; u < usable.size(); ++u) {
    if (!fired[u]) continue;
    Onset o;
    o.w_first = usable[u];
    out.push_back(o);
  }
  return out;
}

std::vector<Onset> residual_onsets(const std::vector<Window>& ws,
                                   const std::vector<Eigen::Vector2d>& resid,
                                   const Eigen::Vector2d& sigma, double z_threshold,
                                   const std::vector<size_t>& avoid) {
  std::vector<Onset> out;
  std::vector<double> recent;
  for (size_t k = 0; k < ws.size(); ++k) {
    const Window& w = ws[k];
    if (!w.usable) continue;
    double chi2 = 0;
    for (size_t i = w.i0; i < w.i1; ++i) chi2 += resid[i].cwiseQuotient(sigma).squaredNorm();
    const double nu = 2.0 * w.n(), z = (chi2 - nu) / std::sqrt(2 * nu);
    bool near = false;
    const size_t guard = 3 * static_cast<size_t>(w.n());
    for (size_t a : avoid) near = near || (a + guard >= w.i0 && a <= w.i1 + guard);
    if (recent.size() == 3 && !near) {
      const double base = *std::max_element(recent.begin(), recent.end());
      if (z > z_threshold && z > 4 * std::max(base, 1.0) + z_threshold) {
        Onset o;
        o.w_first = k;
        out.push_back(o);
      }
    }
    recent.push_back(z);
    if (recent.size() > 3) recent.erase(recent.begin());
  }
  return out;
}

bool place_onset(const Prepared& p, const std::vector<Window>& ws, const Eigen::Vector2d& sigma,
                 size_t prev_k, size_t next_k, size_t max_samples, Onset* o) {
  const std::vector<size_t> before = usable_before(ws, o->w_first, 4, prev_k);
  const std::vector<size_t> after = usable_after(ws, o->w_first, 4, next_k);
  if (before.size() < 2 || after.size() < 2) return false;
  const size_t i_a = ws[before.back()].i0;
  const size_t k_lo = ws[before[std::min<size_t>(1, before.size() - 1)]].i0;
  const size_t k_hi = ws[o->w_first].i1 - 1;
  const size_t i_b = ws[after.back()].i1;
  const SteadyFit f1 = steady_fit(p, i_a, k_lo), f2 = steady_fit(p, ws[o->w_first].i0, i_b);
  NutationTerm start;
  const NutationFit nf =
      guess_nutation(p, ws, sigma, ws[o->w_first].i0, next_k, o->w_first, max_samples, &start);
  o->has_nut = nf.ok && nf.chi2_gain > 40;
  o->tau = o->has_nut ? nf.tau : start.tau;
  o->lambda = o->has_nut ? nf.lambda : 0;
  NutationTerm n = start;
  n.tau = o->tau;
  n.lambda = o->lambda;
  const ChangePoint cp = locate_onset(p, i_a, i_b, k_lo, k_hi, f1.H, f1.m, f2.H, f2.m,
                                      o->has_nut ? &n : nullptr, sigma);
  if (!cp.ok) return false;
  o->k = cp.k;
  o->t = cp.t;
  o->sigma_t = cp.sigma_t;
  o->lo = cp.lo;
  o->hi = cp.hi;
  return true;
}

namespace {

// Windowed residual sums over samples [i0, i1), away from existing onsets.
struct WinSum {
  size_t w;
  Eigen::Vector2d sum;
  double n;
};

std::vector<WinSum> window_sums(const std::vector<Window>& ws,
                                const std::vector<Eigen::Vector2d>& resid,
                                const std::vector<Eigen::Vector2d>& nut,
                                const Eigen::Vector2d& sigma, size_t i0, size_t i1,
                                const std::vector<size_t>& avoid) {
  std::vector<WinSum> L;
  for (size_t k = 0; k < ws.size(); ++k) {
    const Window& w = ws[k];
    if (!w.usable || w.i0 < i0 || w.i1 > i1) continue;
    bool near = false;
    const size_t guard = 3 * static_cast<size_t>(w.n());
    for (size_t a : avoid) near = near || (a + guard >= w.i0 && a <= w.i1 + guard);
    if (near) continue;
    // Where a fitted nutation is large, what its model misses would pass
    // for steps: such windows are not scanned (an event small enough to
    // need the scan excites no large nutation).
    double nut2 = 0;
    for (size_t i = w.i0; i < w.i1; ++i) nut2 += nut[i].squaredNorm();
    if (nut2 / w.n() > 9 * sigma.squaredNorm()) continue;
    WinSum x{k, Eigen::Vector2d::Zero(), static_cast<double>(w.n())};
    for (size_t i = w.i0; i < w.i1; ++i) x.sum += resid[i];
    L.push_back(x);
  }
  return L;
}

// Places a step between samples k_lo and k_hi of stretch [i_a, i_b), with
// the nutation it started when one is seen; false when it cannot be placed.
bool place_step(const Prepared& p, const std::vector<Window>& ws, const Eigen::Vector2d& sigma,
                size_t i1, size_t max_samples, size_t i_a, size_t i_b, size_t k_lo, size_t k_hi,
                Onset* o) {
  const SteadyFit f1 = steady_fit(p, i_a, k_lo), f2 = steady_fit(p, k_hi, i_b);
  ChangePoint cp = locate_onset(p, i_a, i_b, k_lo, k_hi, f1.H, f1.m, f2.H, f2.m, nullptr, sigma);
  if (!cp.ok) return false;
  // A step is an event too: look for the nutation it started, and place
  // the onset with it when it is there.
  size_t wk = o->w_first;
  while (wk < ws.size() && ws[wk].i1 <= cp.k) ++wk;
  NutationTerm n;
  const NutationFit nf =
      guess_nutation(p, ws, sigma, cp.k, i1, std::min(wk, ws.size() - 1), max_samples, &n);
  if (nf.ok && nf.chi2_gain > 40) {
    n.tau = nf.tau;
    n.lambda = nf.lambda;
    const ChangePoint c2 = locate_onset(p, i_a, i_b, k_lo, k_hi, f1.H, f1.m, f2.H, f2.m, &n, sigma);
    if (c2.ok) {
      cp = c2;
      o->has_nut = true;
      o->tau = nf.tau;
      o->lambda = nf.lambda;
    }
  }
  o->k = cp.k;
  o->t = cp.t;
  o->sigma_t = cp.sigma_t;
  o->lo = cp.lo;
  o->hi = cp.hi;
  return true;
}

}  // namespace

std::vector<Onset> scan_steps(const Prepared& p, const std::vector<Window>& ws,
                              const std::vector<Eigen::Vector2d>& resid,
                              const std::vector<Eigen::Vector2d>& nut, const Eigen::Vector2d& sigma,
                              size_t i0, size_t i1, const std::vector<size_t>& avoid,
                              double threshold, size_t max_samples) {
  const std::vector<WinSum> L = window_sums(ws, resid, nut, sigma, i0, i1, avoid);
  std::vector<Onset> out;
  const Eigen::Vector2d s2 = sigma.cwiseProduct(sigma);
  // Binary segmentation over L[a, b), depth-limited.
  auto scan = [&](auto&& self, size_t a, size_t b, int depth) -> void {
    if (b - a < 6 || depth > 3) return;
    Eigen::Vector2d tot = Eigen::Vector2d::Zero();
    double ntot = 0;
    for (size_t k = a; k < b; ++k) tot += L[k].sum, ntot += L[k].n;
    Eigen::Vector2d left = Eigen::Vector2d::Zero();
    double nl = 0, best = 0;
    size_t split = 0;
    for (size_t k = a; k + 3 < b; ++k) {
      left += L[k].sum, nl += L[k].n;
      if (k < a + 2) continue;
      const double nr = ntot - nl;
      const Eigen::Vector2d d = left / nl - (tot - left) / nr;
      const double T = d.cwiseProduct(d).cwiseQuotient(s2).sum() / (1 / nl + 1 / nr);
      if (T > best) best = T, split = k;
    }
    if (best <= threshold) return;
    Onset o;
    o.from_scan = true;
    o.has_nut = false;
    o.w_first = L[split + 1].w;
    // The split of the window means is only roughly where the step is (a
    // weak step with its small nutation): the change point is searched
    // two windows either side of it, with steady stretches beyond.
    const size_t wa = L[std::max(a, split >= 5 ? split - 5 : a)].w;
    const size_t wb = L[std::min(b - 1, split + 6)].w;
    const size_t i_a = ws[wa].i0, i_b = ws[wb].i1;
    const size_t k_lo = ws[L[std::max(a, split >= 2 ? split - 2 : a)].w].i0;
    const size_t k_hi = ws[L[std::min(b - 1, split + 3)].w].i1 - 1;
    if (place_step(p, ws, sigma, i1, max_samples, i_a, i_b, k_lo, k_hi, &o)) out.push_back(o);
    self(self, a, split + 1, depth + 1);
    self(self, split + 1, b, depth + 1);
  };
  scan(scan, 0, L.size(), 0);
  std::sort(out.begin(), out.end(), [](const Onset& x, const Onset& y) { return x.k < y.k; });
  return out;
}

}  // namespace boomtab::att
