// An independent telemetry simulator for checking `boomtab attitude` on
// files made elsewhere (issue 13: "made elsewhere, with a different
// integrator").  Test-only; it shares no code with gen/attitude's
// simulator, damper or writer.  From the project it takes only the model
// (gen/model: the inertia tensor and MPA of each boom state), which is the
// truth, not the simulator.
//
// Physics: a rigid body carrying a viscous SPHERICAL nutation damper (an
// isotropic inner body of inertia J, coupled by the viscous torque
// c (w_s - w)), body-frame components:
//     body    I_b dw/dt + w x (I_b w) = c (w_s - w)
//     sphere  J (dw_s/dt + w x w_s)   = -c (w_s - w)
// with I_b = I_model - J 1 (the model's tensor is the locked one, the
// sphere included; J isotropic, so I_b has the model's principal axes).
// H = I_b w + J w_s is conserved in inertial space, the energy
// 1/2 w.I_b w + 1/2 J |w_s|^2 decays at c |w_s - w|^2, and the body settles
// spinning about the MPA.  Attitude: the unit quaternion q (body -> inertial,
// v_inertial = q v_body q*), dq/dt = 1/2 q (0, w).  Numerics: GSL odeiv2,
// Runge-Kutta Cash-Karp 4(5) (`rkck`), not the project's rk8pd.
//
// Event: at t_e the inertia jumps from the model's before state to its
// after state; q, w and w_s are continuous (a severed piece carries its own
// momentum away).  Kick: an angular-momentum impulse |H| tan(A)
// perpendicular to the spin axis, on the body.
//
// Sensors and writer: star-tracker quaternion q ⊗ exp(r / 2), r ~ N(0, σ)
// per body axis; optional gyro (w + white noise + a constant bias); a
// boomtab.att/1 CSV written here from the formats README (section 7):
// columns in an unusual order, '#' comments, ISO 8601 or seconds, sign
// flips, gaps, an optional sigma_arcsec column.
#pragma once
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "model/solver.hpp"
#include "model/spacecraft.hpp"

namespace xsim {

struct Options {
  double fuel = 0.5;
  boomtab::State before, after;  // boom states (after: used when has_event)
  bool has_event = false;
  double t_event = 0;
  bool has_kick = false;
  double t_kick = 0, kick_deg = 0, kick_dir_deg = 0;
  double duration_s = 3000, rate_hz = 1, spin_rpm = 3;
  double sigma_arcsec = 10;
  // Damper: J = j_frac * (largest principal moment), c in N m s.
  double j_frac = 0.02, c_nms = -1;  // c < 0: c = c_per_j * J
  double c_per_j = 0.4;              // 1/s (tau about 320 s, mms-like, 3 rpm)
  bool gyro = false;
  double gyro_noise_rad_s = 2e-5, gyro_bias_rad_s = 3e-5;
  bool iso_time = false;
  double epoch_s = 1772323200;  // 2026-03-01T00:00:00Z
  double sign_flip_prob = 0;
  bool sigma_column = false;
  std::vector<std::pair<double, double>> gaps;  // (start, length) s: no rows written
  double abs_tol = 1e-12, rel_tol = 1e-12;
  uint64_t seed = 1;
};

struct PhaseTruth {
  double start_s = 0;
  Eigen::Matrix3d inertia;  // the model's (locked) tensor, OCS, about the CM
  Eigen::Vector3d mpa;      // the model's MPA (unit, OCS)
};

struct Sample {  // the true state at a sample time (gaps included)
  double t = 0;
  Eigen::Quaterniond q;
  Eigen::Vector3d w, ws;
  int phase = 0;
};

struct Result {
  std::vector<PhaseTruth> phases;
  double J = 0, c = 0;
  std::vector<Sample> truth;  // every sample time, noise-free
  std::string text;           // the boomtab.att/1 file
  long rows = 0;
  double t_first = 0;  // time of the first row written (s, before the epoch)
};

inline PhaseTruth phase_of(const boomtab::Spacecraft& sc, const boomtab::State& st, double t0) {
  const boomtab::MassProps mp = boomtab::solve(sc, st);
  PhaseTruth p;
  p.start_s = t0;
  p.inertia = mp.inertia;
  p.mpa = mp.mpa.normalized();
  return p;
}

// Inertial angular momentum and energy of a state (body inertia I_b).
inline Eigen::Vector3d momentum_inertial(const Eigen::Matrix3d& Ib, double J, const Sample& s) {
  return s.q * (Ib * s.w + J * s.ws);
}
inline double energy(const Eigen::Matrix3d& Ib, double J, const Sample& s) {
  return 0.5 * s.w.dot(Ib * s.w) + 0.5 * J * s.ws.squaredNorm();
}
inline Eigen::Matrix3d body_inertia(const PhaseTruth& p, double J) {
  return p.inertia - J * Eigen::Matrix3d::Identity();
}

namespace detail {

struct Params {
  Eigen::Matrix3d I, Iinv;
  double J, c;
};

// y: q (w, x, y, z), w (3), w_s (3).
inline int rhs(double, const double y[], double dy[], void* vp) {
  const Params& p = *static_cast<const Params*>(vp);
  const Eigen::Quaterniond q(y[0], y[1], y[2], y[3]);
  const Eigen::Vector3d w(y[4], y[5], y[6]), ws(y[7], y[8], y[9]);
  const Eigen::Quaterniond dq = q * Eigen::Quaterniond(0, w.x(), w.y(), w.z());
  dy[0] = 0.5 * dq.w(), dy[1] = 0.5 * dq.x(), dy[2] = 0.5 * dq.y(), dy[3] = 0.5 * dq.z();
  const Eigen::Vector3d tq = p.c * (ws - w);
  const Eigen::Vector3d dw = p.Iinv * (tq - w.cross(p.I * w));
  const Eigen::Vector3d dws = -tq / p.J - w.cross(ws);
  for (int k = 0; k < 3; ++k) dy[4 + k] = dw(k), dy[7 + k] = dws(k);
  return GSL_SUCCESS;
}

class Integrator {
 public:
  Integrator(const Params& p, double abs_tol, double rel_tol) : p_(p) {
    sys_ = {rhs, nullptr, 10, &p_};
    d_ = gsl_odeiv2_driver_alloc_y_new(&sys_, gsl_odeiv2_step_rkck, 1e-3, abs_tol, rel_tol);
    if (!d_) throw std::runtime_error("xsim: gsl_odeiv2_driver_alloc_y_new failed");
  }
  ~Integrator() { gsl_odeiv2_driver_free(d_); }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;
  void set(const Params& p) {
    p_ = p;
    gsl_odeiv2_driver_reset(d_);
  }
  void advance(double* t, double t1, double y[10]) {
    if (t1 <= *t) return;
    const int rc = gsl_odeiv2_driver_apply(d_, t, t1, y);
    if (rc != GSL_SUCCESS)
      throw std::runtime_error(std::string("xsim: rkck integration failed: ") + gsl_strerror(rc));
  }

 private:
  Params p_;
  gsl_odeiv2_system sys_{};
  gsl_odeiv2_driver* d_ = nullptr;
};

inline void pack(const Sample& s, double y[10]) {
  y[0] = s.q.w(), y[1] = s.q.x(), y[2] = s.q.y(), y[3] = s.q.z();
  for (int k = 0; k < 3; ++k) y[4 + k] = s.w(k), y[7 + k] = s.ws(k);
}
inline void unpack(const double y[10], Sample* s) {
  s->q = Eigen::Quaterniond(y[0], y[1], y[2], y[3]);
  s->w = Eigen::Vector3d(y[4], y[5], y[6]);
  s->ws = Eigen::Vector3d(y[7], y[8], y[9]);
}

// Days since 1970-01-01 of a civil date, and back (proleptic Gregorian).
inline void civil_from_days(long z, int* y, int* m, int* d) {
  z += 719468;
  const long era = (z >= 0 ? z : z - 146096) / 146097;
  const long doe = z - era * 146097;
  const long yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const long doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const long mp = (5 * doy + 2) / 153;
  *d = static_cast<int>(doy - (153 * mp + 2) / 5 + 1);
  *m = static_cast<int>(mp < 10 ? mp + 3 : mp - 9);
  *y = static_cast<int>(yoe + era * 400 + (*m <= 2));
}

// ISO 8601 UTC with milliseconds; t in seconds since 1970.
inline std::string iso8601(double t) {
  const long long ms = std::llround(t * 1000);
  const long long s = ms / 1000;
  const long days = static_cast<long>(s / 86400);
  const long sod = static_cast<long>(s % 86400);
  int y, m, d;
  civil_from_days(days, &y, &m, &d);
  char buf[40];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02ld:%02ld:%02ld.%03lldZ", y, m, d, sod / 3600,
                (sod / 60) % 60, sod % 60, ms % 1000);
  return buf;
}

}  // namespace detail

inline Result simulate(const boomtab::Spacecraft& sc, const Options& o) {
  if (!(o.duration_s > 0 && o.rate_hz > 0 && o.spin_rpm > 0 && o.j_frac > 0 && o.j_frac < 0.5))
    throw std::invalid_argument("xsim: bad options");
  Result r;
  r.phases.push_back(phase_of(sc, o.before, 0));
  if (o.has_event) r.phases.push_back(phase_of(sc, o.after, o.t_event));
  const PhaseTruth& p0 = r.phases[0];
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(p0.inertia);
  r.J = o.j_frac * es.eigenvalues().maxCoeff();
  r.c = o.c_nms > 0 ? o.c_nms : o.c_per_j * r.J;

  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);

  // Start settled: spinning about the MPA, sphere locked, random attitude.
  const double W = o.spin_rpm * 2 * M_PI / 60;
  Sample x;
  x.w = W * p0.mpa;
  x.ws = x.w;
  const Eigen::Vector3d ax = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  x.q = Eigen::Quaterniond(Eigen::AngleAxisd(2 * M_PI * u(rng), ax));
  x.phase = 0;

  auto params = [&](int ph) {
    detail::Params p;
    p.I = body_inertia(r.phases[ph], r.J);
    p.Iinv = p.I.inverse();
    p.J = r.J;
    p.c = r.c;
    return p;
  };
  detail::Integrator integ(params(0), o.abs_tol, o.rel_tol);
  double y[10];
  detail::pack(x, y);
  double t = 0;
  bool event_done = !o.has_event, kick_done = !o.has_kick;

  const double sig = o.sigma_arcsec / 206264.80624709636;
  const long n = static_cast<long>(std::floor(o.duration_s * o.rate_hz)) + 1;
  std::string& out = r.text;
  out.reserve(static_cast<size_t>(n) * 120);
  out += "# boomtab.att/1 written by tests/gen/xsim.hpp (spherical damper, GSL rkck)\n";
  out += "# sigma " + std::to_string(o.sigma_arcsec) + " arcsec per axis\n";
  // Columns in an order of their own (the contract: by header name).
  out += "q_x,time,q_z";
  if (o.sigma_column) out += ",sigma_arcsec";
  out += ",q_w,q_y";
  if (o.gyro) out += ",w_z,w_x,w_y";
  out += "\n";
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  if (o.gyro) bias = o.gyro_bias_rad_s * Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
  double sign = 1;
  bool first = true;
  for (long k = 0; k < n; ++k) {
    const double tk = static_cast<double>(k) / o.rate_hz;
    // Disturbances at their exact times, between samples.
    for (;;) {
      const double te = event_done ? INFINITY : o.t_event;
      const double tkk = kick_done ? INFINITY : o.t_kick;
      const double next = std::min(te, tkk);
      if (!(next <= tk)) break;
      integ.advance(&t, next, y);
      detail::unpack(y, &x);
      if (next == te) {
        event_done = true;
        x.phase = 1;
        integ.set(params(1));
      } else {
        kick_done = true;
        const PhaseTruth& ph = r.phases[x.phase];
        const Eigen::Matrix3d Ib = body_inertia(ph, r.J);
        const Eigen::Vector3d h = Ib * x.w + r.J * x.ws;
        // Perpendicular to the spin axis (the MPA, where the body spins).
        Eigen::Vector3d e1 = ph.mpa.unitOrthogonal(), e2 = ph.mpa.cross(e1);
        const double a = o.kick_dir_deg * M_PI / 180;
        const Eigen::Vector3d dh =
            h.norm() * std::tan(o.kick_deg * M_PI / 180) * (std::cos(a) * e1 + std::sin(a) * e2);
        x.w += Ib.inverse() * dh;
        integ.set(params(x.phase));
      }
      detail::pack(x, y);
    }
    integ.advance(&t, tk, y);
    detail::unpack(y, &x);
    x.t = tk;
    x.q.normalize();
    r.truth.push_back(x);

    bool in_gap = false;
    for (const auto& gp : o.gaps)
      if (tk >= gp.first && tk < gp.first + gp.second) in_gap = true;
    // Draw the noise for every sample (the draws do not depend on the gaps).
    const Eigen::Vector3d rv(sig * g(rng), sig * g(rng), sig * g(rng));
    const Eigen::Vector3d wn(g(rng), g(rng), g(rng));
    const double flip = u(rng);
    if (in_gap) continue;
    const double ang = rv.norm();
    const Eigen::Quaterniond dq = ang > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(ang, rv / ang))
                                          : Eigen::Quaterniond::Identity();
    Eigen::Quaterniond qm = (x.q * dq).normalized();
    if (qm.w() < 0) qm.coeffs() *= -1;
    if (flip < o.sign_flip_prob) sign = -sign;
    qm.coeffs() *= sign;
    char buf[256];
    const std::string ts = o.iso_time ? detail::iso8601(o.epoch_s + tk) : [&] {
      char b[40];
      std::snprintf(b, sizeof b, "%.3f", tk);
      return std::string(b);
    }();
    if (first) r.t_first = tk, first = false;
    std::snprintf(buf, sizeof buf, "%.15f,%s,%.15f", qm.x(), ts.c_str(), qm.z());
    out += buf;
    if (o.sigma_column) {
      std::snprintf(buf, sizeof buf, ",%.3f", o.sigma_arcsec);
      out += buf;
    }
    std::snprintf(buf, sizeof buf, ",%.15f,%.15f", qm.w(), qm.y());
    out += buf;
    if (o.gyro) {
      const Eigen::Vector3d wm = x.w + bias + o.gyro_noise_rad_s * wn;
      std::snprintf(buf, sizeof buf, ",%.12e,%.12e,%.12e", wm.z(), wm.x(), wm.y());
      out += buf;
    }
    out += "\n";
    ++r.rows;
  }
  return r;
}

}  // namespace xsim
