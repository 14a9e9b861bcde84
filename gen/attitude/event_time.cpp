#include "attitude/event_time.hpp"

#include <algorithm>
#include <cmath>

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

}  // namespace

EventTime scan_event_time(const Prepared& p, const ModelSpec& s, const LinearFit& f,
                          const NoiseModel& nm, size_t b, size_t lo, size_t hi, double chi2_scale) {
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
