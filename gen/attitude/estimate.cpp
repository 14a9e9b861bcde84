#include "attitude/estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "attitude/estimate_work.hpp"
#include "attitude/event_time.hpp"
#include "attitude/nutation_kink.hpp"
#include "locate/monte_carlo.hpp"
#include "model/spacecraft.hpp"

namespace boomtab::att {

static bool dbg() {
  static bool b = std::getenv("BT_ATT_DEBUG") != nullptr;
  return b;
}

#define DBG(...)                                  \
  do {                                            \
    if (dbg()) std::fprintf(stderr, __VA_ARGS__); \
  } while (0)

namespace {

// Windows, the first noise estimate and the nutating windows.
void look(Work& w) {
  w.ws = make_windows(w.p);
  int usable = 0;
  for (const auto& x : w.ws) usable += x.usable;
  if (usable < 4)
    throw InputError(w.d.source + ": only " + std::to_string(usable) +
                     " window(s) of a spin period with samples spread over the spin phase; at "
                     "least 4 are needed");
  w.sigma = noise_from_windows(w.ws);
  if (w.p.sigma_given) {
    std::vector<double> s(w.p.sigma_rad);
    w.sigma = Eigen::Vector2d::Constant(median(s));
  }
  score_windows(w.ws, w.sigma, w.opt.window_z);
}

// Block structure and nutation terms for the current onsets (one MPA per block).
void build_spec(Work& w) {
  ModelSpec s;
  std::vector<size_t> cuts{0};
  for (const auto& o : w.onsets) cuts.push_back(o.k);
  cuts.push_back(w.p.n);
  for (size_t b = 0; b + 1 < cuts.size(); ++b) {
    Block blk;
    blk.i0 = cuts[b];
    blk.i1 = cuts[b + 1];
    blk.mu = static_cast<int>(b);
    const SteadyFit f = steady_fit(w.p, blk.i0, blk.i1);
    blk.H = f.H;
    blk.frame = TangentFrame(f.m);
    blk.t_ref = 0.5 * (w.d.t[blk.i0] + w.d.t[blk.i1 - 1]);
    s.blocks.push_back(blk);
  }
  s.n_mu = static_cast<int>(s.blocks.size());
  const double len = w.ws.front().t1 - w.ws.front().t0;
  if (w.initial_nut) {
    NutationTerm n;
    n.onset = w.d.t.front();
    n.tau = w.initial_tau > 0 ? w.initial_tau : 10 * len;
    n.i_end = w.onsets.empty() ? w.p.n : w.onsets.front().k;
    n.lambda = w.initial_lambda;
    n.kappa = w.initial_kappa;
    s.nut.push_back(n);
  }
  for (size_t k = 0; k < w.onsets.size(); ++k) {
    const Onset& o = w.onsets[k];
    NutationTerm n;
    n.onset = w.d.t[o.k];
    n.i_start = o.k;
    n.i_end = k + 1 < w.onsets.size() ? w.onsets[k + 1].k : w.p.n;
    n.tau = o.tau > 0 ? o.tau : 10 * len;
    n.lambda = o.lambda;
    n.kappa = o.kappa;
    n.enabled = o.has_nut || o.lambda > 0;
    s.nut.push_back(n);
  }
  w.spec = s;
  w.nfit.assign(s.nut.size(), NutationFit());
  w.merge_chi2.assign(w.onsets.size(), NAN);
}

void global_fit(Work& w) {
  w.nm.use_given = w.p.sigma_given;
  w.nm.sigma_axis = w.sigma;
  w.fit = fit_linear(w.p, w.spec, w.nm);
  if (std::getenv("BT_ATT_DEBUG")) {
    std::fprintf(
        stderr, "fit: n %ld P %d it %d rms %.4g %.4g arcsec chi2/dof %.4g sigma %.4g %.4g\n",
        w.fit.n, w.fit.n_par, w.fit.iterations, std::sqrt(w.fit.rss(0) / w.fit.n) * kArcsecPerRad,
        std::sqrt(w.fit.rss(1) / w.fit.n) * kArcsecPerRad, w.fit.chi2 / (2 * w.fit.n - w.fit.n_par),
        w.sigma(0) * kArcsecPerRad, w.sigma(1) * kArcsecPerRad);
    for (size_t j = 0; j < w.spec.nut.size(); ++j) {
      const auto& n = w.spec.nut[j];
      std::fprintf(stderr, "   nut %zu on %d onset %.2f tau %.5g lambda %.6g kappa %.3g\n", j,
                   n.enabled, n.onset, n.tau, n.lambda, n.kappa);
    }
  }
}

// Block holding sample i.
size_t block_of(const ModelSpec& s, size_t i) {
  for (size_t b = 0; b < s.blocks.size(); ++b)
    if (i >= s.blocks[b].i0 && i < s.blocks[b].i1) return b;
  return s.blocks.size() - 1;
}

bool accepted(const NutationFit& f) {
  return f.ok && f.chi2_gain > 40;
}

// Nutation term j fitted on block blk from its current start and from
// fresh ones, keeping the accepted fit with the largest chi2 gain (the
// acceptance rule is the same for every start).  A start can sit in a
// local minimum the fit never leaves: a frequency refined across a long
// gap settles on a neighbouring phase wrap, a decay time guessed from two
// windows before a gap leaves too few samples to fit; and a nutation left
// out of its segment makes the residuals carry it as noise.  Always tried
// beside the start: the frequency from the periodogram afresh and the
// spacecraft's predicted rate, at the start's decay time.  Only when none
// of those is accepted: the same with the decay times of the file's other
// accepted nutations (the same damper) and a quarter of the stretch.  A
// start tried once is not fitted again (the same start gives the same fit).
NutationFit fit_with_restarts(const Work& w, const Block& blk, const NutationTerm& n, size_t j,
                              const std::vector<Eigen::Vector2d>& offset) {
  std::vector<Eigen::Vector3d> tried;  // (lambda, tau, kappa) of each start
  // The starts of one round (lambda < 0: the term's own), each fitted once:
  // a start tried before gives the same fit, so it is not fitted again and
  // counts as not accepted.  The fits of one round are independent, so
  // they run on opt.threads threads; they are considered in order.
  auto fit_all = [&](const std::vector<std::pair<double, double>>& starts) {
    std::vector<NutationTerm> s(starts.size(), n);
    std::vector<size_t> i1(starts.size(), blk.i1);
    std::vector<int> todo;
    for (size_t q = 0; q < starts.size(); ++q) {
      const double lambda = starts[q].first, tau = starts[q].second;
      if (lambda >= 0) s[q].lambda = lambda, s[q].tau = tau, s[q].kappa = 0;
      const Eigen::Vector3d key(std::max(s[q].lambda, 0.0), s[q].tau, s[q].kappa);
      bool seen = false;
      for (const auto& k : tried) seen = seen || k == key;
      if (seen) continue;
      tried.push_back(key);
      // Nothing is left of a nutation after 12 e-foldings of its start.
      while (i1[q] > n.i_start + 1 && w.d.t[i1[q] - 1] - n.onset > 12 * s[q].tau) --i1[q];
      todo.push_back(static_cast<int>(q));
    }
    std::vector<NutationFit> out(starts.size());
    // Each fit reads its own copy of the block (sample_track caches the
    // block's H basis in it).
    auto one = [&](int k) {
      const size_t q = todo[k];
      const Block b = blk;
      out[q] = fit_nutation(w.p, b, n.i_start, i1[q], s[q], 1.5 * w.p.spin, w.sigma, &offset,
                            w.opt.max_nonlinear_samples);
    };
    const int nt = std::min(w.opt.threads, static_cast<int>(todo.size()));
    if (nt > 1)
      parallel_for(static_cast<int>(todo.size()), nt, one);
    else
      for (int k = 0; k < static_cast<int>(todo.size()); ++k) one(k);
    return out;
  };
  // Always tried beside the start: the periodogram afresh (lambda 0) and
  // the spacecraft's predicted rate, at the start's decay time.
  std::vector<double> lambdas{0};
  if (std::isfinite(w.p.lambda_model)) lambdas.push_back(w.p.lambda_model);
  std::vector<std::pair<double, double>> first{{-1, n.tau}};
  for (double lam : lambdas) first.emplace_back(lam, n.tau);
  const std::vector<NutationFit> f1 = fit_all(first);
  NutationFit best = f1[0];
  // Two starts can end on two aliases of one nutation (a frequency and
  // |+-f + k 2 pi / dt| fit the samples alike but for the time tags'
  // jitter): the spacecraft's predicted rate chooses between them as in
  // fit_nutation, unless the other fits by a chi2 25 better.
  const double w_s = 2 * kPi / w.p.median_dt, res = 4 * kPi / (w.d.t[blk.i1 - 1] - n.onset);
  auto margin = [&](const NutationFit& f) {
    if (!std::isfinite(w.p.lambda_model)) return 0.0;
    const double a = std::fmod(f.lambda, w_s), b = std::fmod(best.lambda, w_s);
    const bool alias = std::min({std::abs(a - b), std::abs(a + b - w_s), std::abs(w_s - a - b),
                                 w_s - std::abs(a - b)}) < res;
    if (!alias || std::abs(f.lambda - best.lambda) < res) return 0.0;
    return std::abs(f.lambda - w.p.lambda_model) < std::abs(best.lambda - w.p.lambda_model) ? -25.0
                                                                                            : 25.0;
  };
  auto consider = [&](const NutationFit& f) {
    if (accepted(f) && (!accepted(best) || f.chi2_gain > best.chi2_gain + margin(f))) best = f;
  };
  for (size_t q = 1; q < f1.size(); ++q) consider(f1[q]);
  if (accepted(best)) return best;
  // Only when none of those is accepted: the decay times of the file's
  // other accepted nutations (the same damper) and a quarter of the stretch.
  std::vector<double> taus{0.25 * (w.d.t[blk.i1 - 1] - n.onset)};
  for (size_t k = 0; k < w.spec.nut.size(); ++k)
    if (k != j && w.spec.nut[k].enabled) taus.push_back(w.spec.nut[k].tau);
  std::vector<std::pair<double, double>> second;
  for (double lam : lambdas)
    for (double tau : taus)
      if (tau > 0) second.emplace_back(lam, tau);
  for (const NutationFit& f : fit_all(second)) consider(f);
  return best;
}

// Each nutation's lambda, tau, kappa by Ceres with the others subtracted.
void refine_nutations(Work& w) {
  const Residuals res = residuals(w.p, w.spec, w.fit);
  for (size_t j = 0; j < w.spec.nut.size(); ++j) {
    NutationTerm& n = w.spec.nut[j];
    if (!n.enabled && n.lambda <= 0) continue;
    const size_t b = block_of(w.spec, n.i_start);
    const Block& blk = w.spec.blocks[b];
    const int k = w.fit.nut_index(w.spec, static_cast<int>(j));
    std::vector<Eigen::Vector2d> offset(res.nut);
    for (size_t i = blk.i0; i < blk.i1; ++i)
      offset[i] -=
          nutation_value(n, i, w.d.t[i], w.fit.theta.segment<2>(k), w.fit.theta.segment<2>(k + 2));
    const NutationFit f = fit_with_restarts(w, blk, n, j, offset);
    n.enabled = accepted(f);
    w.nfit.resize(w.spec.nut.size());
    w.nfit[j] = f;
    if (n.enabled) {
      n.lambda = f.lambda;
      n.tau = f.tau;
      n.kappa = f.kappa;
    }
  }
}

// chi^2 per degree of freedom of a fit (two axes per sample).
double chi2_per_dof(const LinearFit& f) {
  return f.chi2 / (2 * f.n - f.n_par);
}

// Per-axis noise from the residuals (or the file's sigma, scaled up when
// the residuals say the data are noisier).
void update_noise(Work& w) {
  const double dof_axis = w.fit.n - 0.5 * w.fit.n_par;
  const Eigen::Vector2d est = (w.fit.rss / dof_axis).cwiseSqrt();
  w.out.noise.residual_arcsec[0] = est(0) * kArcsecPerRad;
  w.out.noise.residual_arcsec[1] = est(1) * kArcsecPerRad;
  w.out.noise.chi2_per_dof = chi2_per_dof(w.fit);
  if (!w.p.sigma_given) w.sigma = est;
}

std::vector<size_t> onset_samples(const Work& w) {
  std::vector<size_t> a;
  for (const auto& o : w.onsets) a.push_back(o.k);
  return a;
}

// Steps too small to excite a visible nutation; true if any was added.
bool add_steps(Work& w, const Residuals& res) {
  std::vector<Onset> found;
  for (const auto& b : w.spec.blocks) {
    const auto s = scan_steps(w.p, w.ws, res.r, res.nut, w.sigma, b.i0, b.i1, onset_samples(w),
                              w.opt.step_chi2, w.opt.max_nonlinear_samples);
    found.insert(found.end(), s.begin(), s.end());
  }
  if (found.empty()) return false;
  w.onsets.insert(w.onsets.end(), found.begin(), found.end());
  std::sort(w.onsets.begin(), w.onsets.end(),
            [](const Onset& x, const Onset& y) { return x.k < y.k; });
  return true;
}

// Wald chi2 of the MPA shift between MPA parameters a and a + 1.
double shift_chi2(const ModelSpec& s, const LinearFit& f, int a) {
  Eigen::Vector2d d;
  Eigen::Matrix2d C;
  mu_difference(s, f, a, a + 1, &d, &C);
  return d.dot(C.ldlt().solve(d));
}

// Merges the least significant boundary below its threshold, refits;
// repeats until every remaining boundary is an event.
void merge_segments(Work& w) {
  for (;;) {
    int worst = -1;
    size_t worst_b = 0;
    double worst_ratio = 1, worst_chi2 = 0;
    for (int a = 0; a + 1 < w.spec.n_mu; ++a) {
      const double c2 = shift_chi2(w.spec, w.fit, a);
      // Boundary a sits at the first block of MPA a + 1.
      size_t b = 0;
      while (w.spec.blocks[b].mu != a + 1) ++b;
      const Onset& o = w.onsets[b - 1];
      const double thr = o.from_scan ? w.opt.step_chi2 : w.opt.event_chi2;
      if (c2 / thr < worst_ratio) worst_ratio = c2 / thr, worst = a, worst_chi2 = c2, worst_b = b;
    }
    if (worst < 0) return;
    w.merge_chi2[worst_b - 1] = worst_chi2;
    for (auto& b : w.spec.blocks)
      if (b.mu > worst) --b.mu;
    --w.spec.n_mu;
    global_fit(w);
  }
}

// Places candidate onsets between the onsets already placed and adds them.
void place_all(Work& w, const std::vector<Onset>& cands) {
  for (const Onset& c : cands) {
    Onset o = c;
    size_t prev = 0, next = w.p.n;
    for (const auto& e : w.onsets) {
      if (e.k <= w.ws[o.w_first].i0) prev = std::max(prev, e.k);
      if (e.k > w.ws[o.w_first].i0) next = std::min(next, e.k);
    }
    for (const auto& e : cands)
      if (e.w_first > o.w_first) next = std::min(next, w.ws[e.w_first].i0);
    if (place_onset(w.p, w.ws, w.sigma, prev, next, w.opt.max_nonlinear_samples, &o))
      w.onsets.push_back(o);
  }
  std::sort(w.onsets.begin(), w.onsets.end(),
            [](const Onset& x, const Onset& y) { return x.k < y.k; });
  // Two placements of one disturbance: keep the first.  Placements closer
  // than half a window are one disturbance too (no fit separates them, and
  // the few samples between would make a segment of their own).
  std::vector<Onset> u;
  for (const auto& o : w.onsets)
    if (u.empty() || o.k >= u.back().k + std::max<size_t>(1, w.ws[o.w_first].n() / 2))
      u.push_back(o);
  w.onsets = u;
}

// Nutations refined with the noise estimate, twice; the fitted parameters
// are kept on the onsets so that a rebuilt model starts from them.
void refine(Work& w) {
  global_fit(w);
  for (int pass = 0; pass < 2; ++pass) {
    refine_nutations(w);
    global_fit(w);
    update_noise(w);
    global_fit(w);
  }
  for (size_t k = 0; k < w.onsets.size(); ++k) {
    const NutationTerm& n = w.spec.nut[w.term_of_onset(k)];
    w.onsets[k].has_nut = n.enabled;
    w.onsets[k].tau = n.tau;
    w.onsets[k].lambda = n.lambda;
    w.onsets[k].kappa = n.kappa;
  }
  if (w.initial_nut) {
    w.initial_tau = w.spec.nut[0].tau;
    w.initial_kappa = w.spec.nut[0].kappa;
    w.initial_lambda = w.spec.nut[0].lambda;
  }
}

// A nutation present from the start that the windows did not show (at a
// low sampling rate a window holds a few samples, and a large nutation
// later in the file raises their noise estimate): fitted on the first
// block's residuals and kept when the fit accepts it.
bool add_initial_nutation(Work& w, const Residuals& res) {
  if (w.initial_nut) return false;
  const Block& blk = w.spec.blocks.front();
  NutationTerm n;
  n.onset = w.d.t.front();
  n.i_start = 0;
  n.i_end = blk.i1;
  n.tau = 0.25 * (w.d.t[blk.i1 - 1] - n.onset);
  n.lambda = 0;
  const NutationFit f = fit_with_restarts(w, blk, n, w.spec.nut.size(), res.nut);
  if (!accepted(f)) return false;
  w.initial_nut = true;
  w.initial_tau = f.tau;
  w.initial_lambda = f.lambda;
  w.initial_kappa = f.kappa;
  return true;
}

bool add_residual_onsets(Work& w, const Residuals& res) {
  const size_t before = w.onsets.size();
  place_all(w, residual_onsets(w.ws, res.r, w.sigma, w.opt.window_z, onset_samples(w)));
  return w.onsets.size() > before;
}

// Events under a larger nutation (nutation_kink.hpp): each fitted
// nutation's phase against the data, in chunks of four of its periods;
// a bend starts a candidate onset there, which is placed like any other
// and kept as an event only if its MPA shift passes (merge_segments).
bool add_nutation_kinks(Work& w, const Residuals& res) {
  std::vector<Eigen::Vector2d> y(res.r), f2(w.p.n, Eigen::Vector2d::Zero());
  for (size_t i = 0; i < w.p.n; ++i) y[i] += res.nut[i];
  std::vector<Onset> cands;
  for (size_t j = 0; j < w.spec.nut.size(); ++j) {
    const NutationTerm& n = w.spec.nut[j];
    if (!n.enabled || !(n.lambda > 0)) continue;
    // An onset found in this round (residual onsets, steps) already splits
    // the term when the model is rebuilt; a bend near it would be the same
    // event placed twice.
    bool split = false;
    for (const auto& o : w.onsets) split = split || (o.k > n.i_start && o.k < n.i_end);
    if (split) continue;
    const int k = w.fit.nut_index(w.spec, static_cast<int>(j));
    const Eigen::Vector2d a = w.fit.theta.segment<2>(k), b = w.fit.theta.segment<2>(k + 2);
    const size_t i1 = std::min(n.i_end, w.p.n);
    for (size_t i = n.i_start; i < i1; ++i) f2[i] = nutation_value(n, i, w.d.t[i], b, -a);
    const NutationKink kink = find_nutation_kink(w.d.t, y, res.nut, f2, n.i_start, i1, n.onset,
                                                 n.tau, 4 * 2 * M_PI / n.lambda, w.opt.step_chi2);
    DBG("nutation %zu: phase bend at %.1f s, chi2 %.3g over %d chunks%s\n", j, kink.t, kink.stat,
        kink.chunks, kink.found ? " (onset)" : "");
    if (!kink.found) continue;
    Onset o;
    while (o.w_first + 1 < w.ws.size() && w.ws[o.w_first].t1 < kink.t) ++o.w_first;
    cands.push_back(o);
  }
  const size_t before = w.onsets.size();
  place_all(w, cands);
  return w.onsets.size() > before;
}

// How far either side of a boundary the event-time scan looks: the step
// scan's placement can be off by several spin periods (its windows skip
// the ones near other onsets and those with a large fitted nutation).
constexpr double kEventScanPeriods = 60;

// Moves the boundary between blocks bi - 1 and bi to sample k.
void move_boundary(ModelSpec& s, size_t bi, size_t k, const std::vector<double>& t) {
  const size_t k0 = s.blocks[bi].i0;
  s.blocks[bi - 1].i1 = k;
  s.blocks[bi].i0 = k;
  for (auto& n : s.nut) {
    if (n.i_start == k0 && k0 > 0) n.i_start = k, n.onset = t[k];
    if (n.i_end == k0) n.i_end = k;
  }
}

// Every onset's time from the likelihood scan over its split with the
// fitted models on both sides (event_time.hpp); the blocks follow the
// posterior median's split and the model is refitted, twice at most.
void time_onsets(Work& w) {
  for (int pass = 0; pass < 2; ++pass) {
    const double scale = w.p.sigma_given ? std::max(1.0, w.out.noise.chi2_per_dof) : 1.0;
    bool moved = false;
    for (size_t bi = 1; bi < w.spec.blocks.size(); ++bi) {
      const Block &A = w.spec.blocks[bi - 1], &B = w.spec.blocks[bi];
      const size_t k0 = B.i0, lo_min = A.i0 + (A.i1 - A.i0) / 4 + 1,
                   hi_max = B.i1 - (B.i1 - B.i0) / 4 - 1;
      const double reach = kEventScanPeriods * w.p.spin_period;
      size_t lo = k0, hi = k0;
      while (lo > lo_min && w.d.t[k0] - w.d.t[lo - 1] < reach) --lo;
      while (hi + 1 < hi_max && w.d.t[hi + 1] - w.d.t[k0] < reach) ++hi;
      const EventTime et = scan_event_time(w.p, w.spec, w.fit, w.nm, bi, lo, hi, scale);
      if (!et.ok) continue;
      Onset& o = w.onsets[bi - 1];
      o.t = et.t;
      o.sigma_t = et.sigma;
      o.lo = et.lo;
      o.hi = et.hi;
      o.lo3 = et.lo3;
      o.hi3 = et.hi3;
      if (et.k != k0) {
        o.k = et.k;
        move_boundary(w.spec, bi, et.k, w.d.t);
        moved = true;
      }
    }
    if (!moved) return;
    // The noise estimate came from the fit before the move, whose misplaced
    // boundary put the samples between the old and the new split on the
    // wrong side: one sample of a large nutation on the wrong side (at
    // 0.1 Hz, 0.5 deg against 20 arcsec of noise) raised it by a fifth.
    global_fit(w);
    update_noise(w);
    global_fit(w);
    // The misfit at the noise now used (update_noise's is at the old one).
    w.out.noise.chi2_per_dof = chi2_per_dof(w.fit);
  }
}

}  // namespace

double predicted_nutation_rate(const Eigen::Matrix3d& inertia, double spin) {
  if (!inertia.allFinite()) return NAN;
  const Eigen::Vector3d m =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(0.5 * (inertia + inertia.transpose()),
                                                     Eigen::EigenvaluesOnly)
          .eigenvalues();  // ascending: A <= B <= C
  if (!(m(0) > 0)) return NAN;
  return spin * std::sqrt((m(2) - m(0)) * (m(2) - m(1)) / (m(0) * m(1)));
}

Estimate estimate_attitude(const AttData& d, const EstimateOptions& opt) {
  Work w(d, opt, prepare(d));
  w.p.lambda_model = predicted_nutation_rate(opt.inertia, w.p.spin);
  DBG("prepare: n %zu dt %.4g spin %.6g rad/s ref (%.6f %.6f %.6f) gaps %zu\n", w.p.n,
      w.p.median_dt, w.p.spin, w.p.tf.ref.x(), w.p.tf.ref.y(), w.p.tf.ref.z(),
      w.p.gap_after.size());
  look(w);
  DBG("windows %zu sigma0 %.4g %.4g arcsec\n", w.ws.size(), w.sigma(0) * kArcsecPerRad,
      w.sigma(1) * kArcsecPerRad);
  place_all(w, onset_candidates(w.ws, opt.window_z, &w.initial_nut));
  if (w.initial_nut) {
    size_t w_end = 0;
    while (w_end < w.ws.size() && (!w.ws[w_end].usable || w.ws[w_end].nutating)) ++w_end;
    const double len = w.ws.front().t1 - w.ws.front().t0;
    w.initial_tau =
        tau_from_windows(w.ws, 0, w_end, d.t.front(), len, 1e3 * d.t.back() + len, 10 * len);
  }
  build_spec(w);
  refine(w);
  // What the first model leaves unexplained: onsets it missed, then steps
  // too small to show a nutation.
  // One residual pass for the four: none of them changes the model or its
  // fit (they add onsets, or an initial nutation, for the rebuild below).
  bool more = false;
  {
    const Residuals res = residuals(w.p, w.spec, w.fit);
    more = add_initial_nutation(w, res);
    more = add_residual_onsets(w, res) || more;
    more = add_steps(w, res) || more;
    more = add_nutation_kinks(w, res) || more;
  }
  if (more) {
    build_spec(w);
    refine(w);
  }
  merge_segments(w);
  update_noise(w);
  global_fit(w);
  time_onsets(w);
  summarize(w);
  return w.out;
}

}  // namespace boomtab::att
