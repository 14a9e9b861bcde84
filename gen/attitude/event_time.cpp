#include "attitude/event_time.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace boomtab::att {

namespace {

// Residual of sample i under block bi's fitted model, wherever i lies: the
// block's MPA, H with its drift, and every nutation active somewhere in the
// block, extrapolated (a nutation that starts with the block is carried
// back before its onset; the exponent is bounded so that far splits get a
// huge but finite chi^2).
Eigen::Vector2d side_residual(const Prepared& p, const ModelSpec& s, const LinearFit& f, size_t bi,
                              size_t i) {
  const Block& b = s.blocks[bi];
  Eigen::Vector2d y;
  Eigen::Matrix2d G;
  sample_track(p, b, i, &y, &G);
  const double t = p.d->t[i];
  const int g = f.block_index(s, static_cast<int>(bi));
  Eigen::Vector2d m = f.theta.segment<2>(f.mu_index(b.mu)) + G * f.theta.segment<2>(g);
  if (s.drift) m += G * f.theta.segment<2>(g + 2) * (t - b.t_ref);
  for (size_t j = 0; j < s.nut.size(); ++j) {
    const NutationTerm& n = s.nut[j];
    if (!n.enabled || n.i_end <= b.i0 || n.i_start >= b.i1) continue;
    const double dt = t - n.onset;
    if (dt > 30 * n.tau) continue;
    const double e = std::exp(std::min(-dt / n.tau, 30.0));
    const double ph = n.lambda * dt + n.kappa * (1 - std::exp(std::min(-2 * dt / n.tau, 30.0)));
    const int k = f.nut_index(s, static_cast<int>(j));
    m += e * (std::cos(ph) * f.theta.segment<2>(k) + std::sin(ph) * f.theta.segment<2>(k + 2));
  }
  return y - m;
}

// Time at posterior quantile q: the split intervals (t[c - 1], t[c]] of
// splits c = lo..hi carry masses w[c - lo], uniform inside.
double quantile_time(const Prepared& p, const std::vector<double>& cum, size_t lo, double q) {
  const std::vector<double>& t = p.d->t;
  size_t c = static_cast<size_t>(std::lower_bound(cum.begin(), cum.end(), q) - cum.begin());
  c = std::min(c, cum.size() - 1);
  const double below = c > 0 ? cum[c - 1] : 0, mass = cum[c] - below;
  const double frac = mass > 0 ? std::clamp((q - below) / mass, 0.0, 1.0) : 0.5;
  return t[lo + c - 1] + frac * (t[lo + c] - t[lo + c - 1]);
}

// The boundary's event started no nutation the fit could see on its own
// (block b's onset term is off), the MPA moved across it, and nothing
// earlier is still nutating there: the case the tie is for.
bool weak_event(const Prepared& p, const ModelSpec& s, const LinearFit& f, const NoiseModel& nm,
                size_t b) {
  const Block &A = s.blocks[b - 1], &B = s.blocks[b];
  if (A.mu == B.mu) return false;
  for (size_t j = 0; j < s.nut.size(); ++j) {
    const NutationTerm& n = s.nut[j];
    if (n.i_start == B.i0 && n.enabled) return false;
    if (!n.enabled || n.i_end != B.i0 || n.i_start >= B.i0) continue;
    const int k = f.nut_index(s, static_cast<int>(j));
    const size_t i = B.i0 - 1;
    const Eigen::Vector2d v =
        nutation_value(n, i, p.d->t[i], f.theta.segment<2>(k), f.theta.segment<2>(k + 2));
    if (sample_weights(p, nm, i).dot(v.cwiseProduct(v)) > 0.25) return false;
  }
  return true;
}

// Streaming -2 log sum exp(-chi2 / 2) over the nuisance grid, per split.
struct Marginal {
  std::vector<double> m, s;
  explicit Marginal(size_t n) : m(n, -INFINITY), s(n, 0) {}
  void add(size_t c, double chi2) {
    const double x = -0.5 * chi2;
    if (x > m[c]) {
      s[c] = s[c] * std::exp(m[c] - x) + 1;
      m[c] = x;
    } else {
      s[c] += std::exp(x - m[c]);
    }
  }
  double value(size_t c) const { return -2 * (m[c] + std::log(s[c])); }
};

// chi2 of every split c (sample lo + c first after the event) with block
// b's side carrying the nutation the event starts, tied to the MPA shift
// (onset_tie.hpp) with its onset at the split, marginalised with a flat
// prior over the event's kind, a grid of decay times and rates within 1 %
// of the tie's.  The tie's contribution is separable in the onset, so each
// grid point costs one pass of suffix sums.  Samples after the scanned
// stretch enter too: the nutation there depends on the onset.
void tied_chi2(const Prepared& p, const ModelSpec& s, const LinearFit& f, const NoiseModel& nm,
               size_t b, size_t lo, size_t hi, double chi2_scale, const OnsetTie& tie,
               std::vector<double>* chi2) {
  const std::vector<double>& t = p.d->t;
  const Block &A = s.blocks[b - 1], &B = s.blocks[b];
  Eigen::Vector2d d;
  Eigen::Matrix2d Cd;
  mu_difference(s, f, B.mu, A.mu, &d, &Cd);  // old MPA minus new, in the new frame
  const double t0 = t[lo - 1], after = t[B.i1 - 1] - t[hi];
  const double tau_lo = std::max(2 * p.spin_period, (t[hi] - t0) / 300);
  const double tau_hi = std::max(2 * tau_lo, 0.5 * after);
  constexpr int kTaus = 10, kMaxRates = 41;
  // Residuals and weights under block b's model, up to 10 of the longest decay times.
  size_t i_end = hi + 1;
  while (i_end < B.i1 && t[i_end] - t[hi] < 10 * tau_hi) ++i_end;
  const size_t m = i_end - lo;
  std::vector<Eigen::Vector2d> r(m), w(m);
  for (size_t q = 0; q < m; ++q) {
    r[q] = side_residual(p, s, f, b, lo + q);
    w[q] = sample_weights(p, nm, lo + q) / chi2_scale;
  }
  const size_t nc = hi - lo + 1;
  Marginal mg(nc);
  // Suffix sums per axis: w r C, w r S, w C^2, w C S, w S^2.
  std::vector<Eigen::Matrix<double, 5, 2>> sum(m + 1);
  for (int it = 0; it < kTaus; ++it) {
    const double tau = tau_lo * std::pow(tau_hi / tau_lo, it / double(kTaus - 1));
    const double dl = 0.5 / tau, span = 0.01 * tie.lambda;
    const int nl = std::min(kMaxRates, 2 * static_cast<int>(span / dl) + 1);
    size_t q_end = 0;
    while (q_end < m && t[lo + q_end] - t[hi] < 10 * tau) ++q_end;
    for (int il = 0; il < nl; ++il) {
      const double lam = tie.lambda + (nl > 1 ? span * (2.0 * il / (nl - 1) - 1) : 0);
      sum[q_end].setZero();
      for (size_t q = q_end; q-- > 0;) {
        const double x = t[lo + q] - t0, e = std::exp(-x / tau);
        const double C = e * std::cos(lam * x), S = e * std::sin(lam * x);
        Eigen::Matrix<double, 5, 2> v;
        for (int k = 0; k < 2; ++k)
          v.col(k) << w[q](k) * r[q](k) * C, w[q](k) * r[q](k) * S, w[q](k) * C * C,
              w[q](k) * C * S, w[q](k) * S * S;
        sum[q] = sum[q + 1] + v;
      }
      for (size_t c = 0; c < nc; ++c) {
        const double on = 0.5 * (t[lo + c - 1] + t[lo + c]) - t0;
        const double E = std::exp(on / tau), th = lam * on;
        const Eigen::Matrix<double, 5, 2>& z = sum[std::min(c, q_end)];
        for (const Eigen::Matrix2d& K : tie.K) {
          const Eigen::Vector2d u0 = K * d, v0 = tie.shape * u0;
          const Eigen::Vector2d al = std::cos(th) * u0 - std::sin(th) * v0;
          const Eigen::Vector2d be = std::sin(th) * u0 + std::cos(th) * v0;
          double extra = 0;
          for (int k = 0; k < 2; ++k)
            extra += -2 * E * (al(k) * z(0, k) + be(k) * z(1, k)) +
                     E * E *
                         (al(k) * al(k) * z(2, k) + 2 * al(k) * be(k) * z(3, k) +
                          be(k) * be(k) * z(4, k));
          mg.add(c, (*chi2)[c] + extra);
        }
      }
    }
  }
  for (size_t c = 0; c < nc; ++c) (*chi2)[c] = mg.value(c);
}

}  // namespace

EventTime scan_event_time(const Prepared& p, const ModelSpec& s, const LinearFit& f,
                          const NoiseModel& nm, size_t b, size_t lo, size_t hi, double chi2_scale,
                          const OnsetTie* tie) {
  EventTime out;
  if (b == 0 || b >= s.blocks.size() || lo < 1 || hi <= lo) return out;
  const std::vector<double>& t = p.d->t;
  // chi2 of split c = sum over [lo - 1, c) of side A + over [c, hi] of side B;
  // only the differences matter, so the sums run over [lo - 1, hi].
  const size_t m = hi - lo + 2;
  std::vector<double> a(m), bb(m);
  for (size_t r = 0; r < m; ++r) {
    const size_t i = lo - 1 + r;
    const Eigen::Vector2d w = sample_weights(p, nm, i) / chi2_scale;
    const Eigen::Vector2d ra = side_residual(p, s, f, b - 1, i);
    const Eigen::Vector2d rb = side_residual(p, s, f, b, i);
    a[r] = w.dot(ra.cwiseProduct(ra));
    bb[r] = w.dot(rb.cwiseProduct(rb));
  }
  // chi2(c) - const = sum_{r < c - lo + 1} (a - bb)[r].
  const size_t nc = hi - lo + 1;
  std::vector<double> chi2(nc);
  double acc = a[0] - bb[0];
  for (size_t c = 0; c < nc; ++c) {
    chi2[c] = acc;
    acc += a[c + 1] - bb[c + 1];
  }
  out.tied = tie && tie->ok && weak_event(p, s, f, nm, b);
  if (out.tied) tied_chi2(p, s, f, nm, b, lo, hi, chi2_scale, *tie, &chi2);
  const double best = *std::min_element(chi2.begin(), chi2.end());
  std::vector<double> cum(nc);
  double total = 0, mean = 0, second = 0;
  for (size_t c = 0; c < nc; ++c) {
    const double t0 = t[lo + c - 1], t1 = t[lo + c];
    const double w = std::exp(-0.5 * (chi2[c] - best)) * (t1 - t0);
    total += w;
    cum[c] = total;
    const double mid = 0.5 * (t0 + t1);
    mean += w * mid;
    second += w * (mid * mid + (t1 - t0) * (t1 - t0) / 12);
  }
  if (!(total > 0) || !std::isfinite(total)) return out;
  for (double& x : cum) x /= total;
  mean /= total;
  out.sigma = std::sqrt(std::max(0.0, second / total - mean * mean));
  out.t = quantile_time(p, cum, lo, 0.5);
  out.lo = quantile_time(p, cum, lo, 0.5 - 0.6827 / 2);
  out.hi = quantile_time(p, cum, lo, 0.5 + 0.6827 / 2);
  out.lo3 = quantile_time(p, cum, lo, 0.5 - 0.9973 / 2);
  out.hi3 = quantile_time(p, cum, lo, 0.5 + 0.9973 / 2);
  size_t c = static_cast<size_t>(std::lower_bound(cum.begin(), cum.end(), 0.5) - cum.begin());
  out.k = lo + std::min(c, nc - 1);
  out.ok = true;
  return out;
}

}  // namespace boomtab::att
