// What `boomtab attitude` reports, from the final fit: segments with their
// MPA and sigma, events, disturbances without an MPA change, nutations,
// noise, gyro, and the per-window series the plots draw.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "attitude/estimate_work.hpp"
#include "locate/monte_carlo.hpp"

namespace boomtab::att {

namespace {

// Semi-major axis of the ellipse a cos(phi) + b sin(phi).
double semi_major(const Eigen::Vector4d& ab) {
  Eigen::Matrix2d M;
  M.col(0) = ab.head<2>();
  M.col(1) = ab.tail<2>();
  const Eigen::Matrix2d S = M * M.transpose();
  return std::sqrt(
      std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues()(1)));
}

// Covariance scale: the file's sigma_arcsec is raised when the residuals say
// the data are noisier (chi2 per dof above 1); estimated noise is used as is.
double cov_scale(const Work& w) {
  return w.p.sigma_given ? std::max(1.0, w.out.noise.chi2_per_dof) : 1.0;
}

// Settled spin rate over the steady samples of the second half of [i0, i1).
void spin_rate(const Work& w, const std::vector<char>& steady, size_t i0, size_t i1, Segment* s) {
  std::vector<size_t> idx;
  for (size_t i = i0; i < i1; ++i)
    if (steady[i]) idx.push_back(i);
  if (idx.size() < 4) {
    for (size_t i = i0; i < i1; ++i) idx.push_back(i);
  }
  std::vector<double> r;
  const size_t from = idx.size() / 2;
  for (size_t k = from; k + 1 < idx.size(); ++k) {
    const size_t i = idx[k];
    if (w.d.has_gyro && !std::isnan(w.d.w[i].x())) {
      r.push_back(w.d.w[i].norm());
      continue;
    }
    if (idx[k + 1] != i + 1) continue;
    const double dt = w.d.t[i + 1] - w.d.t[i];
    if (dt > kGapFactor * w.p.median_dt) continue;
    const Quaterniond q = w.d.q[i].conjugate() * w.d.q[i + 1];
    Eigen::Vector3d v = q.vec();
    double c = q.w();
    if (c < 0) v = -v, c = -c;
    double angle = 2 * std::atan2(v.norm(), c);
    if (v.dot(s->mpa) < 0) angle = 2 * kPi - angle;
    r.push_back(angle / dt);
  }
  if (r.empty()) return;
  const double med = median(r);
  std::vector<double> dev;
  for (double x : r) dev.push_back(std::abs(x - med));
  const double rpm = 60 / (2 * kPi);
  s->spin_rate_rpm = med * rpm;
  s->spin_rate_sigma_rpm = 1.2533 * 1.4826 * median(dev) / std::sqrt(r.size()) * rpm;
}

void segments(Work& w, const Residuals& res, std::vector<char>& steady) {
  const double A = w.opt.alignment_sigma_deg, sc = cov_scale(w);
  const double floor = w.sigma.maxCoeff();
  steady.assign(w.p.n, 0);
  for (size_t i = 0; i < w.p.n; ++i) steady[i] = res.nut[i].norm() < floor;
  // The MPA covariance with every other fitted parameter unknown, the
  // nonlinear ones of the nutations included (the linear fit's own
  // covariance holds them fixed, which understates it where a segment
  // nutates for most of its length).
  const Eigen::MatrixXd C = bound_covariance(fisher_information(w.p, w.spec, w.fit, w.nm));
  Eigen::MatrixXd C_ref;
  if (std::isfinite(w.opt.crb_noise_arcsec)) {
    NoiseModel truth;
    truth.sigma_axis = Eigen::Vector2d::Constant(w.opt.crb_noise_arcsec / kArcsecPerRad);
    C_ref = bound_covariance(fisher_information(w.p, w.spec, w.fit, truth));
  }
  for (int m = 0; m < w.spec.n_mu; ++m) {
    Segment s;
    bool first = true;
    for (const auto& b : w.spec.blocks) {
      if (b.mu != m) continue;
      if (first) s.t_start = w.d.t[b.i0];
      first = false;
      s.t_end = w.d.t[b.i1 - 1];
      s.n_samples += static_cast<long>(b.i1 - b.i0);
      for (size_t i = b.i0; i < b.i1; ++i) s.n_steady += steady[i];
    }
    const int k = w.fit.mu_index(m);
    s.mu = w.fit.theta.segment<2>(k);
    s.cov = sc * C.block<2, 2>(k, k);
    if (C_ref.size())
      for (int a = 0; a < 2; ++a) s.crb_deg[a] = std::sqrt(C_ref(k + a, k + a)) * kDegPerRad;
    const TangentFrame& fr = mu_frame(w.spec, m);
    s.ref = fr.ref;
    s.e1 = fr.e1;
    s.e2 = fr.e2;
    s.mpa = fr.direction(s.mu);
    for (int a = 0; a < 2; ++a) {
      s.sigma_random_deg[a] = std::sqrt(s.cov(a, a)) * kDegPerRad;
      s.sigma_deg[a] = std::hypot(s.sigma_random_deg[a], A);
    }
    s.correlation = s.cov(0, 1) / std::sqrt(s.cov(0, 0) * s.cov(1, 1));
    size_t i0 = w.p.n, i1 = 0;
    for (const auto& b : w.spec.blocks)
      if (b.mu == m) i0 = std::min(i0, b.i0), i1 = std::max(i1, b.i1);
    spin_rate(w, steady, i0, i1, &s);
    if (w.d.has_fuel) {
      double sum = 0;
      long n = 0;
      for (size_t i = i0; i < i1; ++i)
        if (!std::isnan(w.d.fuel[i])) sum += w.d.fuel[i], ++n;
      if (n > 0) s.fuel = sum / n;
    }
    w.out.segments.push_back(s);
  }
}

int segment_of_sample(const Work& w, size_t i) {
  for (const auto& b : w.spec.blocks)
    if (i >= b.i0 && i < b.i1) return b.mu;
  return w.spec.n_mu - 1;
}

void nutations(Work& w) {
  const double sc = cov_scale(w);
  for (size_t j = 0; j < w.spec.nut.size(); ++j) {
    const NutationTerm& n = w.spec.nut[j];
    if (!n.enabled) continue;
    Nutation u;
    const bool initial = w.initial_nut && j == 0;
    const int o = static_cast<int>(j) - (w.initial_nut ? 1 : 0);
    const int seg = segment_of_sample(w, n.i_start);
    const bool starts_segment = !initial && seg > segment_of_sample(w, n.i_start - 1);
    u.kind = initial ? "initial" : starts_segment ? "event" : "pulse";
    u.onset_s = initial ? w.d.t.front() : w.onsets[o].t;
    const int k = w.fit.nut_index(w.spec, static_cast<int>(j));
    const Eigen::Vector4d ab = w.fit.theta.segment<4>(k);
    const Eigen::Matrix4d C = sc * w.fit.cov.block<4, 4>(k, k);
    u.a = ab.head<2>();
    u.b = ab.tail<2>();
    // The amplitude at the estimated onset (the coefficients refer to the
    // first sample after it) and its sigma by numerical propagation.
    const double back = std::exp((w.d.t[n.i_start] - n.onset) / n.tau);
    u.amplitude_deg = semi_major(ab) * kDegPerRad;
    Eigen::Vector4d g;
    for (int c = 0; c < 4; ++c) {
      Eigen::Vector4d h = ab;
      const double e = 1e-6 * std::max(ab.norm(), 1e-12);
      h(c) += e;
      g(c) = (semi_major(h) - semi_major(ab)) / e;
    }
    u.amplitude_sigma_deg = std::sqrt(std::max(0.0, g.dot(C * g))) * kDegPerRad;
    (void)back;
    u.tau_s = n.tau;
    u.tau_sigma_s = w.nfit.size() > j ? w.nfit[j].sigma_tau : NAN;
    u.frequency_rad_s = n.lambda;
    u.frequency_sigma_rad_s = w.nfit.size() > j ? w.nfit[j].sigma_lambda : NAN;
    u.kappa_rad = n.kappa;
    if (w.nfit.size() > j) {
      u.aliases = w.nfit[j].aliases;
      u.alias_dchi2 = w.nfit[j].alias_dchi2;
      u.chosen_by = w.nfit[j].alias_by_model ? "model" : "fit";
    }
    u.above_nyquist = n.lambda > kPi / w.p.median_dt;
    w.out.nutations.push_back(u);
    w.out.segments[seg].nutations.push_back(static_cast<int>(w.out.nutations.size()) - 1);
  }
}

int nutation_index_of_onset(const Work& w, size_t o) {
  const double t = w.onsets[o].t;
  for (size_t k = 0; k < w.out.nutations.size(); ++k)
    if (w.out.nutations[k].kind != "initial" && w.out.nutations[k].onset_s == t)
      return static_cast<int>(k);
  return -1;
}

void events(Work& w) {
  const double sc = cov_scale(w);
  for (size_t o = 0; o < w.onsets.size(); ++o) {
    const Onset& on = w.onsets[o];
    const int before = segment_of_sample(w, on.k - 1), after = segment_of_sample(w, on.k);
    if (after == before) {
      Disturbance d;
      d.time_s = on.t;
      d.time_sigma_s = on.sigma_t;
      d.chi2 = w.merge_chi2[o];
      d.nutation = nutation_index_of_onset(w, o);
      w.out.disturbances.push_back(d);
      continue;
    }
    Event e;
    e.time_s = on.t;
    e.time_sigma_s = on.sigma_t;
    e.time_lo_s = on.lo;
    e.time_hi_s = on.hi;
    e.time_lo3_s = std::isnan(on.lo3) ? on.lo : on.lo3;
    e.time_hi3_s = std::isnan(on.hi3) ? on.hi : on.hi3;
    e.from_scan = on.from_scan;
    e.nutation = nutation_index_of_onset(w, o);
    const Segment& a = w.out.segments[before];
    const Segment& b = w.out.segments[after];
    Eigen::Vector2d dmu;
    Eigen::Matrix2d C;
    mu_difference(w.spec, w.fit, before, after, &dmu, &C);
    C *= sc;
    e.chi2 = dmu.dot(C.ldlt().solve(dmu));
    e.shift_deg = angle_rad(a.mpa, b.mpa) * kDegPerRad;
    const Eigen::Vector2d u = dmu.normalized();
    e.shift_sigma_deg = std::sqrt(u.dot(C * u)) * kDegPerRad;
    w.out.events.push_back(e);
  }
}

void window_series(Work& w, const Residuals& res) {
  for (const auto& x : w.ws) {
    Estimate::WindowPoint pt;
    pt.t = 0.5 * (x.t0 + x.t1);
    pt.usable = x.usable;
    pt.axis = x.mu;
    if (x.usable && x.n() > 0) {
      double data = 0, model = 0;
      for (size_t i = x.i0; i < x.i1; ++i) {
        data += (res.r[i] + res.nut[i]).squaredNorm();
        model += res.nut[i].squaredNorm();
      }
      const double n = x.n(), s2 = w.sigma.squaredNorm();
      const double excess = data / n - s2;
      pt.floor_deg = std::sqrt(s2 * std::sqrt(2.0 / n)) * kDegPerRad;
      pt.nutation_deg = excess > 0 ? std::sqrt(excess) * kDegPerRad : NAN;
      pt.fitted_deg = std::sqrt(model / n) * kDegPerRad;
    }
    w.out.windows.push_back(pt);
  }
}

void track(Work& w, const Residuals& res) {
  const size_t stride = std::max<size_t>(1, (w.p.n + 19999) / 20000);
  for (size_t i = 0; i < w.p.n; i += stride) {
    Estimate::TrackPoint t;
    t.t = w.d.t[i];
    const int m = segment_of_sample(w, i);
    t.dir = mu_frame(w.spec, m).direction(w.out.segments[m].mu + res.nut[i] + res.r[i]);
    w.out.track.push_back(t);
  }
}

void gyro(Work& w, const std::vector<char>& steady) {
  if (!w.d.has_gyro) return;
  GyroSummary& g = w.out.gyro;
  g.present = true;
  // Deviations from the steady spin of each segment, summarised by medians
  // and the median absolute deviation about each segment's own median: a
  // sample next to an event (placed to within a sample or two; the rates
  // jump when a wire stays on board) must not pass for gyro noise.
  const size_t nseg = w.out.segments.size();
  std::vector<std::vector<Eigen::Vector3d>> dev(nseg);
  for (size_t i = 0; i < w.p.n; ++i) {
    if (std::isnan(w.d.w[i].x())) continue;
    ++g.samples;
    if (!steady[i]) continue;
    const int m = segment_of_sample(w, i);
    const Segment& s = w.out.segments[m];
    dev[m].push_back(w.d.w[i] - s.spin_rate_rpm * 2 * kPi / 60 * s.mpa);
  }
  double var = 0, nvar = 0;
  std::vector<double> bx, by, bz;
  for (const auto& d : dev) {
    if (d.size() < 5) continue;
    for (int a = 0; a < 3; ++a) {
      std::vector<double> v;
      for (const auto& x : d) v.push_back(x(a));
      const double med = median(v);
      (a == 0   ? bx
       : a == 1 ? by
                : bz)
          .insert((a == 0   ? bx
                   : a == 1 ? by
                            : bz)
                      .end(),
                  v.begin(), v.end());
      for (double& x : v) x = std::abs(x - med);
      const double sd = 1.4826 * median(v);
      var += sd * sd * static_cast<double>(d.size());
      nvar += static_cast<double>(d.size());
    }
  }
  if (nvar == 0) return;
  g.bias = Eigen::Vector3d(median(bx), median(by), median(bz));
  g.noise_rad_s = std::sqrt(var / nvar);
}

}  // namespace

void summarize(Work& w) {
  Estimate& o = w.out;
  o.source = w.d.source;
  o.iso_time = w.d.iso_time;
  o.epoch = w.d.epoch;
  o.n_samples = static_cast<long>(w.p.n);
  o.n_dropped = static_cast<long>(w.d.dropped.size());
  o.sign_flips = w.d.sign_flips;
  o.normalised = w.d.normalised;
  o.median_dt_s = w.p.median_dt;
  o.span_s = w.d.t.back() - w.d.t.front();
  for (size_t i : w.p.gap_after) o.gaps.push_back({w.d.t[i], w.d.t[i + 1] - w.d.t[i]});
  o.spin_rate_rpm = w.p.spin * 60 / (2 * kPi);
  o.ref = w.p.tf.ref;
  o.e1 = w.p.tf.e1;
  o.e2 = w.p.tf.e2;
  o.alignment_sigma_deg = w.opt.alignment_sigma_deg;
  o.noise.estimated = !w.p.sigma_given;
  o.noise.sigma_arcsec[0] = w.sigma(0) * kArcsecPerRad;
  o.noise.sigma_arcsec[1] = w.sigma(1) * kArcsecPerRad;
  if (w.d.has_sigma) {
    std::vector<double> s;
    for (double x : w.d.sigma_arcsec)
      if (!std::isnan(x)) s.push_back(x);
    o.noise.given_arcsec = median(s);
  }
  const Residuals res = residuals(w.p, w.spec, w.fit);
  std::vector<char> steady;
  segments(w, res, steady);
  nutations(w);
  events(w);
  window_series(w, res);
  track(w, res);
  gyro(w, steady);
  if (o.noise.estimated)
    o.notes.push_back(w.d.has_sigma ? "sigma_arcsec is missing on some rows: noise estimated "
                                      "from the residuals, per axis"
                                    : "no sigma_arcsec column: noise estimated from the "
                                      "residuals, per axis");
  else if (o.noise.chi2_per_dof > 1)
    o.notes.push_back("the residuals are noisier than sigma_arcsec says (chi2/dof " +
                      std::to_string(o.noise.chi2_per_dof) + "): sigmas scaled up");
}

}  // namespace boomtab::att
