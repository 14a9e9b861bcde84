#include "attitude/validate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <map>

#include "attitude/validate_trial.hpp"
#include "io/files.hpp"
#include "io/progress.hpp"
#include "locate/monte_carlo.hpp"

namespace boomtab::att {

namespace {

struct Tally {
  long n = 0, k = 0;
  void add(bool ok) { ++n, k += ok; }
  double pct() const { return n ? 100.0 * k / n : NAN; }
};

const char* kind_name(TrialKind k) {
  return k == TrialKind::Break ? "break" : k == TrialKind::Quiet ? "quiet" : "kick";
}

void write_csv(const std::string& path, const std::vector<TrialSpec>& specs,
               const std::vector<TrialResult>& res) {
  std::ostringstream f;
  f << "kind,sc,boom,region,x_m,mode,fuel,rate_hz,sigma_arcsec,gyro,tau_s,spin_rpm,kick_deg,gaps,"
       "ok,events,time_error_s,time_in68,time_in997,time_z68,time_width68_s,spin_period_s,z_total,"
       "z_random,crb_ratio,"
       "located,boom_right,"
       "covered,beyond_tip,x_ml,shift_deg,shift_z,samples,seconds,error\n";
  for (size_t i = 0; i < specs.size(); ++i) {
    const TrialSpec& t = specs[i];
    const TrialResult& r = res[i];
    double zt = 0, zr = 0, cr = 0;
    for (const auto& s : r.seg)
      for (int a = 0; a < 2; ++a) {
        zt = std::max(zt, std::abs(s.z_total[a]));
        zr = std::max(zr, std::abs(s.z_random[a]));
        if (std::isfinite(s.crb_ratio[a])) cr = std::max(cr, s.crb_ratio[a]);
      }
    f << kind_name(t.kind) << "," << t.sc << "," << t.boom + 1 << "," << r.region << "," << t.x
      << "," << (t.mode == BoomMode::Severed ? "severed" : "undeployed") << "," << t.sim.fuel << ","
      << t.sim.rate_hz << "," << t.sim.sigma_arcsec << "," << t.sim.gyro << "," << t.sim.tau_s
      << "," << t.sim.spin_rpm << "," << t.sim.kick_deg << "," << t.sim.gaps.size() << "," << r.ok
      << "," << r.events << "," << r.time_error_s << "," << r.time_in68 << "," << r.time_in997
      << "," << r.time_z68 << "," << r.time_width68_s << "," << r.spin_period_s << "," << zt << ","
      << zr << "," << cr << "," << r.located << "," << r.boom_right << "," << r.covered << ","
      << r.beyond_tip << "," << r.x_ml << "," << r.shift_deg << "," << r.shift_z << "," << r.samples
      << "," << r.seconds << ",\"" << r.error << "\"\n";
  }
  io::write_file_atomic(path, f.str());
}

struct Summary {
  Tally z3_total, z3_random, crb_ok, time_ok, quiet_false, kick_false, boom_named, covered, ran;
  Tally time_ok_det, covered_det;  // breaks whose shift is detectable (kDetectableZ)
  Tally time_in68, time_in997;     // found breaks: the reported intervals hold the true time
  std::vector<double> crb;
  std::map<std::string, Tally> r_found, r_time, r_boom, r_cover;
  std::vector<std::string> errors;
  long samples = 0;
  double trial_seconds = 0;
};

Summary summarise(const std::vector<TrialSpec>& specs, const std::vector<TrialResult>& res) {
  Summary s;
  for (size_t i = 0; i < specs.size(); ++i) {
    const TrialSpec& t = specs[i];
    const TrialResult& r = res[i];
    s.ran.add(r.ok);
    s.samples += r.samples;
    s.trial_seconds += r.seconds;
    if (!r.ok)
      s.errors.push_back(std::string(kind_name(t.kind)) + " " + std::to_string(i) + ": " + r.error);
    // A failed trial fails every goal it enters.
    const int nseg = t.kind == TrialKind::Break ? 2 : 1;
    for (int k = 0; k < nseg; ++k)
      for (int a = 0; a < 2; ++a) {
        const bool have = r.ok && k < static_cast<int>(r.seg.size());
        s.z3_total.add(have && std::abs(r.seg[k].z_total[a]) <= 3);
        s.z3_random.add(have && std::abs(r.seg[k].z_random[a]) <= 3);
        if (have && std::isfinite(r.seg[k].crb_ratio[a])) {
          s.crb.push_back(r.seg[k].crb_ratio[a]);
          s.crb_ok.add(r.seg[k].crb_ratio[a] <= 1.2);
        }
      }
    if (t.kind == TrialKind::Quiet) s.quiet_false.add(!r.ok || r.events > 0);
    if (t.kind == TrialKind::Kick) s.kick_false.add(!r.ok || r.events > 0);
    if (t.kind != TrialKind::Break) continue;
    const bool found = r.ok && r.events == 1;
    const bool tok = found && r.time_error_s <= r.spin_period_s;
    s.time_ok.add(tok);
    if (found) s.time_in68.add(r.time_in68), s.time_in997.add(r.time_in997);
    s.covered.add(r.ok && r.covered);
    if (!(r.shift_z < kDetectableZ)) {  // a trial without the number counts here too
      s.time_ok_det.add(tok);
      s.covered_det.add(r.ok && r.covered);
    }
    if (!r.beyond_tip) s.boom_named.add(r.ok && r.boom_right);
    const std::string reg = (t.sc ? "B " : "A ") + r.region;
    s.r_found[reg].add(found);
    s.r_time[reg].add(tok);
    s.r_boom[reg].add(r.ok && r.boom_right);
    s.r_cover[reg].add(r.ok && r.covered);
  }
  return s;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5))];
}

bool report(const ValidateOptions& o, const std::vector<Spacecraft>& sc, const Summary& s,
            double wall) {
  std::printf("\n%-26s %5s %8s %8s %8s %8s\n", "spacecraft, region", "n", "found%", "time%",
              "boom%", "cover%");
  for (const auto& [reg, t] : s.r_found)
    std::printf("%-26s %5ld %8.2f %8.2f %8.2f %8.2f\n", reg.c_str(), t.n, t.pct(),
                s.r_time.at(reg).pct(), s.r_boom.at(reg).pct(), s.r_cover.at(reg).pct());
  std::printf("(A: %s, B: %s)\n\n", sc[0].name.c_str(), sc[1].name.c_str());
  auto line = [](const char* what, const Tally& t, const char* goal, bool met) {
    std::printf("%-62s %7.2f %% of %5ld  (goal %s) %s\n", what, t.pct(), t.n, goal,
                met ? "met" : "MISSED");
    return met;
  };
  bool all = true;
  const double z = s.z3_total.pct();
  all &= line("MPA errors within 3 sigma (per axis, reported sigma)", s.z3_total, "99.73 +- 0.5",
              std::abs(z - 99.73) <= 0.5);
  line("  random part within 3 sigma_random (misaligned truth)", s.z3_random, "-", true);
  std::printf("%-62s median %.3f, 99th pct %.3f, max %.3f\n", "sigma_random / Cramer-Rao bound",
              quantile(s.crb, 0.5), quantile(s.crb, 0.99), quantile(s.crb, 1.0));
  all &= line("  sigma within 1.2 x Cramer-Rao", s.crb_ok, "100", s.crb_ok.k == s.crb_ok.n);
  all &=
      line("event time within one spin period (breaks)", s.time_ok, ">= 99", s.time_ok.pct() >= 99);
  std::printf(
      "  breaks with the true MPA shift >= %.0f sigma of the shift (detectable): %ld of %ld\n",
      kDetectableZ, s.time_ok_det.n, s.time_ok.n);
  line("  event time within one spin period, detectable breaks", s.time_ok_det, "-", true);
  // Binomial spread of a 68.27 % rate over n trials: 2 standard deviations.
  const double sd68 = 100 * std::sqrt(0.6827 * 0.3173 / std::max<long>(1, s.time_in68.n));
  char g68[64];
  std::snprintf(g68, sizeof g68, "68.27 +- %.1f", 2 * sd68);
  all &= line("event time inside its 68.27 % interval (found breaks)", s.time_in68, g68,
              std::abs(s.time_in68.pct() - 68.27) <= 2 * sd68);
  all &= line("event time inside its 99.73 % interval (found breaks)", s.time_in997, ">= 99",
              s.time_in997.pct() >= 99);
  all &= line("false events, files without an event", s.quiet_false, "<= 0.5",
              s.quiet_false.pct() <= 0.5);
  all &= line("false events, files with a pulse, no inertia change", s.kick_false, "<= 1",
              s.kick_false.pct() <= 1);
  all &= line("boom named, break removes more than the tip hardware", s.boom_named, ">= 99.9",
              s.boom_named.pct() >= 99.9);
  all &= line("truth inside the 99.73 % set (breaks)", s.covered, "99.73 +- 0.5",
              std::abs(s.covered.pct() - 99.73) <= 0.5);
  line("  truth inside the 99.73 % set, detectable breaks", s.covered_det, "-", true);
  all &= line("trials that ran to the end", s.ran, "100", s.ran.k == s.ran.n);
  for (size_t i = 0; i < s.errors.size() && i < 10; ++i) std::printf("  %s\n", s.errors[i].c_str());
  std::printf(
      "\n%ld samples in %.1f s of trials (%.3g samples/s per thread); wall %.1f s on %d "
      "threads\n",
      s.samples, s.trial_seconds, s.samples / std::max(s.trial_seconds, 1e-9), wall, o.threads);
  return all;
}

// The short run checks each trial, not rates.
bool short_checks(const std::vector<TrialSpec>& specs, const std::vector<TrialResult>& res) {
  bool ok = true;
  for (size_t i = 0; i < specs.size(); ++i) {
    const TrialSpec& t = specs[i];
    const TrialResult& r = res[i];
    auto bad = [&](const std::string& why) {
      std::printf("validate-attitude --short: FAIL %s trial %zu: %s\n", kind_name(t.kind), i,
                  why.c_str());
      ok = false;
    };
    if (!r.ok) {
      bad(r.error);
      continue;
    }
    for (const auto& s : r.seg)
      for (int a = 0; a < 2; ++a) {
        if (!(std::abs(s.z_total[a]) < 4.5))
          bad("MPA error " + std::to_string(s.z_total[a]) + " sigma");
        if (std::isfinite(s.crb_ratio[a]) && !(s.crb_ratio[a] < 1.3))
          bad("sigma / Cramer-Rao " + std::to_string(s.crb_ratio[a]));
      }
    if (t.kind != TrialKind::Break) {
      if (r.events != 0) bad(std::to_string(r.events) + " false event(s)");
      continue;
    }
    if (r.events != 1) bad(std::to_string(r.events) + " events, 1 expected");
    if (!(r.time_error_s <= r.spin_period_s))
      bad("event time off by " + std::to_string(r.time_error_s) + " s");
    if (!r.beyond_tip && !r.boom_right) bad("boom not named");
    if (!r.covered) bad("truth outside the 99.73 % set");
  }
  std::printf("validate-attitude --short: %zu trials, %s\n", specs.size(),
              ok ? "all checks passed" : "FAILED");
  return ok;
}

// Writes one drawn trial's files (validate-attitude --dump-trial).
bool dump(const ValidateOptions& o, const std::vector<Spacecraft>& sc) {
  const size_t colon = o.dump_trial.find(':');
  const std::string kind = o.dump_trial.substr(0, colon);
  const TrialKind k = kind == "break"   ? TrialKind::Break
                      : kind == "quiet" ? TrialKind::Quiet
                      : kind == "kick"  ? TrialKind::Kick
                                        : throw InputError(
                                              "--dump-trial: KIND:INDEX with KIND "
                                               "break, quiet or kick");
  const int index = std::stoi(o.dump_trial.substr(colon + 1));
  const TrialSpec t = draw_trial(o, sc, k, index);
  const SimResult r = simulate(sc[t.sc], t.sim);
  const std::string stem = o.dump_dir + "/" + kind + "-" + std::to_string(index);
  io::write_file_atomic(stem + ".csv", sim_att_text(r, t.sim));
  nlohmann::json j = sim_truth_json(sc[t.sc], r, t.sim);
  j["validation"] = {{"boom", t.boom + 1},
                     {"x_m", t.x},
                     {"fuel_nominal", t.fuel_nominal},
                     {"fuel_sigma", t.fuel_sigma}};
  io::write_file_atomic(stem + ".json", j.dump(2) + "\n");
  std::printf("validate-attitude: wrote %s.csv and %s.json\n", stem.c_str(), stem.c_str());
  return true;
}

}  // namespace

bool validate_attitude(const ValidateOptions& o) {
  if (o.other_spacecraft.empty() && o.other_every > 0 && !o.short_run)
    throw InputError("validate-attitude: --other-every " + std::to_string(o.other_every) +
                     " needs a second spacecraft (--other-spacecraft)");
  std::vector<Spacecraft> sc{default_spacecraft(), o.other_spacecraft.empty()
                                                       ? default_spacecraft()
                                                       : load_spacecraft(o.other_spacecraft)};
  if (!o.dump_trial.empty()) return dump(o, sc);
  std::vector<TrialSpec> specs;
  ValidateOptions oo = o;
  if (o.short_run) oo.breaks = 6, oo.quiet = 2, oo.kicks = 2, oo.other_every = 0;
  // The short run spreads its few breaks over the booms and parts.
  for (int i = 0; i < oo.breaks; ++i)
    specs.push_back(draw_trial(oo, sc, TrialKind::Break, o.short_run ? 5 * i : i));
  for (int i = 0; i < oo.quiet; ++i) specs.push_back(draw_trial(oo, sc, TrialKind::Quiet, i));
  for (int i = 0; i < oo.kicks; ++i) specs.push_back(draw_trial(oo, sc, TrialKind::Kick, i));
  if (o.short_run)
    for (auto& t : specs)
      t.fuel_nominal = 0.3, t.sim.fuel = 0.3, t.fuel_sigma = 0,
      t.sim.before = intact_state(sc[t.sc], 0.3), t.sim.after.fuel = 0.3;
  int other = 0;
  for (const auto& t : specs) other += t.sc;
  std::printf(
      "validate-attitude: %d break files, %d without an event, %d with a thruster pulse; "
      "%d on %s, the rest on %s; seed %llu\n",
      oo.breaks, oo.quiet, oo.kicks, other, sc[1].name.c_str(), sc[0].name.c_str(),
      static_cast<unsigned long long>(o.seed));
  TableCache tables(sc);
  std::vector<TrialResult> res(specs.size());
  const auto t0 = std::chrono::steady_clock::now();
  {
    io::Progress prog("validate-attitude", static_cast<long>(specs.size()));
    parallel_for(static_cast<int>(specs.size()), o.threads, [&](int i) {
      res[i] = run_trial(specs[i], tables);
      prog.step();
    });
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!o.trials_csv.empty()) write_csv(o.trials_csv, specs, res);
  if (o.short_run) return short_checks(specs, res);
  return report(o, sc, summarise(specs, res), wall);
}

}  // namespace boomtab::att
