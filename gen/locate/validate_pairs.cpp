// Two-boom Monte-Carlo (validate_pairs.hpp).
#include "locate/validate_pairs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

#include "locate/monte_carlo.hpp"
#include "locate/pair_library.hpp"

namespace boomtab {
namespace {

const char* kClass[4] = {"adjacent, one obs", "opposite, one obs", "adjacent, sequence",
                         "opposite, sequence"};

enum class Outcome { Skipped, Failed, Done };

struct PairTrial {
  int cls = 0;
  Outcome outcome = Outcome::Skipped;
  bool identifiable = false, covered = false, flat = false;
  double error = 0, sigma = 0, curve_distance = 0, seconds = 0;
  // against the full model (library path, reference draws only)
  Outcome ref = Outcome::Skipped;
  bool ref_same_call = false, ref_both_identifiable = false;
  double ref_dx_sigma = 0;
};

// One random two-boom trial t: class t % 4, pair, modes, X, noisy MPAs.
struct Draw {
  int cls = 0;
  bool sequence = false;
  PairHypothesis h;
  double xi = 0, xj = 0;
  TwoBoomObservation obs;
  TwoBoomOptions to;
};

Eigen::Vector2d tilt(const MassProps& p) {
  return {p.mpa.x() / p.mpa.z(), p.mpa.y() / p.mpa.z()};
}

// Tilt shift of boom b broken at x in mode m, at fuel f.
Eigen::Vector2d one_boom_shift(const Spacecraft& sc, double f, int b, BoomMode m, double x) {
  State st = intact_state(sc, f);
  const Eigen::Vector2d t0 = tilt(solve(sc, st));
  const double L = sc.booms[b].parts.length();
  st.booms[b] = {std::clamp(x / L, 0.0, 1.0), m};
  return tilt(solve(sc, st)) - t0;
}

// True where one boom alone, broken at x, would not be located within the
// identifiability reach: its Cramer-Rao 3-sigma half-width from the model
// (MPA noise of the two observations and the fuel uncertainty) exceeds it.
// That is where dPHI/dX is flat (on an MMS-like boom: the inner main wire,
// the thin wire).
bool flat_at(const Spacecraft& sc, const PairValidationOptions& opt, double reach, int b,
             BoomMode m, double x) {
  const double L = sc.booms[b].parts.length(), h = 1e-3;
  const double x0 = std::max(0.0, x - h), x1 = std::min(L, x + h);
  const Eigen::Vector2d dd =
      (one_boom_shift(sc, opt.fuel, b, m, x1) - one_boom_shift(sc, opt.fuel, b, m, x0)) / (x1 - x0);
  const double f0 = std::max(0.0, opt.fuel - 0.01), f1 = std::min(1.0, opt.fuel + 0.01);
  const Eigen::Vector2d g =
      (one_boom_shift(sc, f1, b, m, x) - one_boom_shift(sc, f0, b, m, x)) / (f1 - f0);
  const double s2 = 2 * opt.sigma_rad * opt.sigma_rad + opt.model_sigma_rad * opt.model_sigma_rad;
  const double vf = opt.fuel_sigma * opt.fuel_sigma, gd = g.dot(dd);
  const double info = dd.squaredNorm() / s2 - vf * gd * gd / (s2 * (s2 + vf * g.squaredNorm()));
  return !(info > 0) || 3.0 / std::sqrt(info) > reach;
}

// False if the spacecraft has no pair of the class (e.g. no opposite boom).
bool draw_trial(const Spacecraft& sc, const MassProps& p_nom, const PairValidationOptions& opt,
                int t, Draw& d) {
  const int nb = static_cast<int>(sc.booms.size());
  d.cls = t % 4;
  const bool opposite = d.cls % 2 == 1;
  d.sequence = d.cls >= 2;
  std::mt19937_64 rng(opt.seed * 1000003ull + static_cast<unsigned long long>(t));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> nf(0.0, opt.fuel_sigma);
  PairHypothesis& h = d.h;
  h.first = static_cast<int>(u(rng) * nb) % nb;
  std::vector<int> partners;
  for (int k = 0; k < nb; ++k)
    if (k != h.first && (p_nom.boom_dirs[k].dot(p_nom.boom_dirs[h.first]) < -0.5) == opposite)
      partners.push_back(k);
  if (partners.empty()) return false;
  h.second = partners[static_cast<size_t>(u(rng) * partners.size()) % partners.size()];
  h.mode_first = u(rng) < 0.5 ? BoomMode::Severed : BoomMode::Undeployed;
  h.mode_second = u(rng) < 0.5 ? BoomMode::Severed : BoomMode::Undeployed;
  d.xi = u(rng) * sc.booms[h.first].parts.length();
  d.xj = u(rng) * sc.booms[h.second].parts.length();
  const double ftrue = std::clamp(opt.fuel + nf(rng), 0.0, 1.0);
  auto noisy = [&](const Vector3d& m) { return noisy_mpa(m, rng, opt.sigma_rad); };
  State st = intact_state(sc, ftrue);
  d.obs.before = noisy(solve(sc, st).mpa);
  st.booms[h.first] = {d.xi / sc.booms[h.first].parts.length(), h.mode_first};
  if (d.sequence) d.obs.after.push_back(noisy(solve(sc, st).mpa));
  st.booms[h.second] = {d.xj / sc.booms[h.second].parts.length(), h.mode_second};
  d.obs.after.push_back(noisy(solve(sc, st).mpa));
  d.to.sigma_rad = opt.sigma_rad;
  d.to.model_sigma_rad = opt.model_sigma_rad;
  d.to.fuel = opt.fuel;
  d.to.fuel_sigma = opt.fuel_sigma;
  return true;
}

// Where a draw is estimated: the full model without tables; on tables with
// pair sections the library (one observation) or the generator's search on
// the library's tilts (a sequence).
const char* source_of(const Loaded* L, bool sequence) {
  return !L ? "full model" : sequence ? "library tilts" : "library";
}

// The result in the draw's boom order (bt_locate_pair holds its booms
// ascending).
void align(PairResult& r, const PairHypothesis& h) {
  if (r.h.first == h.first) return;
  std::swap(r.h.first, r.h.second);
  std::swap(r.h.mode_first, r.h.mode_second);
  std::swap(r.x_m(0), r.x_m(1));
  std::swap(r.sigma_m(0), r.sigma_m(1));
  for (auto& c : r.curve) std::swap(c.xi, c.xj);
}

// The estimate of the draw's hypothesis on its path, and -2 ln L of the
// truth on the same likelihood.
PairResult estimate(const Spacecraft& sc, const Loaded* L, const Draw& d, double& f_true) {
  PairResult r;
  if (!L) {
    r = locate_pair(sc, d.obs, d.to, d.h);
    f_true = PairLikelihood(sc, d.obs, d.to, d.h).neg2ll(d.xi, d.xj);
    return r;
  }
  if (d.sequence)
    r = locate_pair(*L, d.obs, d.to, d.h);
  else
    r = library_pairs(*L, d.obs.before, d.obs.after[0], pair_locate_options(d.to), {d.h})
            .pairs.front();
  align(r, d.h);
  f_true = PairLikelihood(*L, d.obs, d.to, d.h).neg2ll(d.xi, d.xj);
  return r;
}

// The full model's estimate of the same draw as the reference of the
// library's r (a failure of the reference is counted apart).
void reference(const Spacecraft& sc, const Draw& d, const PairResult& r, PairTrial& tr) {
  tr.ref = Outcome::Failed;
  const PairResult g = locate_pair(sc, d.obs, d.to, d.h);
  tr.ref_same_call = g.identifiable == r.identifiable;
  tr.ref_both_identifiable = g.identifiable && r.identifiable;
  if (tr.ref_both_identifiable)
    for (int a = 0; a < 2; ++a)
      tr.ref_dx_sigma = std::max(tr.ref_dx_sigma, std::fabs(r.x_m(a) - g.x_m(a)) / g.sigma_m(a));
  tr.ref = Outcome::Done;
}

// Runs one drawn trial t (throws if the estimate fails).
void run_trial(const Spacecraft& sc, const PairValidationOptions& opt, const Loaded* L, int t,
               const Draw& d, PairTrial& tr) {
  const auto t0 = std::chrono::steady_clock::now();
  double f_true = INFINITY;
  const PairResult r = estimate(sc, L, d, f_true);
  tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  tr.identifiable = r.identifiable;
  tr.covered = f_true <= r.neg2ll_min + d.to.dchi2;
  tr.error = std::max(std::fabs(r.x_m(0) - d.xi), std::fabs(r.x_m(1) - d.xj));
  tr.sigma = r.sigma_m.maxCoeff();
  tr.curve_distance = INFINITY;
  for (const auto& c : r.curve)
    tr.curve_distance = std::min(tr.curve_distance, std::hypot(c.xi - d.xi, c.xj - d.xj));
  if (!r.identifiable) {
    const double reach = d.to.identifiable_extent * std::min(sc.booms[d.h.first].parts.length(),
                                                             sc.booms[d.h.second].parts.length());
    tr.flat = flat_at(sc, opt, reach, d.h.first, d.h.mode_first, d.xi) ||
              flat_at(sc, opt, reach, d.h.second, d.h.mode_second, d.xj);
  }
  if (L && t < opt.reference_trials) {
    try {
      reference(sc, d, r, tr);
    } catch (const std::exception&) {  // counted: ref_failed
      tr.ref = Outcome::Failed;
    }
  }
}

PairClassStats class_stats(const std::vector<PairTrial>& trials, int c) {
  PairClassStats s;
  s.name = kClass[c];
  std::vector<double> err, sig, dist, sec;
  int skipped = 0;
  for (const auto& t : trials) {
    if (t.cls != c) continue;
    if (t.outcome == Outcome::Skipped) {
      skipped++;
      continue;
    }
    s.n++;
    if (t.ref != Outcome::Skipped) {
      s.ref_n++;
      s.ref_failed += t.ref == Outcome::Failed;
      if (t.ref == Outcome::Done) {
        s.ref_same_call += t.ref_same_call;
        s.ref_both_identifiable += t.ref_both_identifiable;
        s.ref_same_point += t.ref_both_identifiable && t.ref_dx_sigma <= 1.0;
        s.ref_max_dx_sigma = std::max(s.ref_max_dx_sigma, t.ref_dx_sigma);
      }
    }
    if (t.outcome == Outcome::Failed) {
      s.failed++;
      continue;
    }
    s.covered += t.covered;
    sec.push_back(t.seconds);
    if (t.identifiable) {
      s.identifiable++;
      s.covered_identifiable += t.covered;
      err.push_back(t.error);
      sig.push_back(t.sigma);
    } else {
      dist.push_back(t.curve_distance);
      s.flat_unidentified += t.flat;
    }
  }
  s.possible = s.n > 0 || skipped == 0;
  s.median_error_m = median(err);
  s.median_sigma_m = median(sig);
  s.median_curve_distance_m = median(dist);
  s.median_seconds = median(sec);
  return s;
}

}  // namespace

std::vector<PairClassStats> validate_pairs(const Spacecraft& sc, const PairValidationOptions& opt,
                                           const Loaded* tables, io::Progress* progress) {
  const Loaded* L = tables && tables_carry_pairs(*tables) ? tables : nullptr;
  const MassProps p_nom = solve(sc, intact_state(sc, opt.fuel));
  std::vector<PairTrial> trials(std::max(opt.trials, 0));
  parallel_for(opt.trials, opt.threads, [&](int t) {
    PairTrial& tr = trials[t];
    Draw d;
    tr.cls = t % 4;
    try {
      if (draw_trial(sc, p_nom, opt, t, d)) {
        tr.outcome = Outcome::Failed;  // until it has run
        run_trial(sc, opt, L, t, d, tr);
        tr.outcome = Outcome::Done;
      }
    } catch (const std::exception&) {  // counted as a failure in its class
      tr.outcome = Outcome::Failed;
    }
    if (progress) progress->step();
  });
  std::vector<PairClassStats> out;
  for (int c = 0; c < 4; ++c) {
    out.push_back(class_stats(trials, c));
    out.back().source = source_of(L, c >= 2);
  }
  return out;
}

namespace {

// Every pair and mode of the draw searched on its path (the library's
// posterior among the pairs for one observation), by probability.
std::vector<PairResult> search_draw(const Spacecraft& sc, const Loaded* L, Draw& d) {
  d.to.threads = 1;
  const int nb = static_cast<int>(sc.booms.size());
  const auto hyps = pair_hypotheses(nb, d.sequence);
  if (!L) return locate_pairs(sc, d.obs, d.to, hyps);
  if (d.sequence) return locate_pairs(*L, d.obs, d.to, hyps);
  return library_pairs(*L, d.obs.before, d.obs.after[0], pair_locate_options(d.to), hyps).pairs;
}

struct SearchTrial {
  Outcome outcome = Outcome::Skipped;
  bool right = false;
  double p_true = 0;
  Outcome ref = Outcome::Skipped;
  bool ref_same_best = false;
  double ref_max_dp = 0;
};

// Summed over modes (unordered for one observation): the most probable
// pair and its key.
int best_pair(const std::vector<PairResult>& rs, const Draw& d, int nb, std::vector<double>& p) {
  p.assign(nb * nb, 0.0);
  for (const auto& r : rs) {
    const int i = r.h.first, j = r.h.second;
    p[d.sequence ? i * nb + j : std::min(i, j) * nb + std::max(i, j)] += r.probability;
  }
  return static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
}

// The full model's search of the same draw against the library's rs.
void search_reference(const Spacecraft& sc, Draw& d, const std::vector<PairResult>& rs,
                      SearchTrial& tr) {
  tr.ref = Outcome::Failed;
  const int nb = static_cast<int>(sc.booms.size());
  const auto gs = locate_pairs(sc, d.obs, d.to, pair_hypotheses(nb, d.sequence));
  std::vector<double> pl, pg;
  tr.ref_same_best = best_pair(rs, d, nb, pl) == best_pair(gs, d, nb, pg);
  for (const auto& g : gs)
    for (const auto& r : rs)
      if (r.h.first == g.h.first && r.h.second == g.h.second && r.h.mode_first == g.h.mode_first &&
          r.h.mode_second == g.h.mode_second)
        tr.ref_max_dp = std::max(tr.ref_max_dp, std::fabs(r.probability - g.probability));
  tr.ref = Outcome::Done;
}

PairSearchStats search_stats(const std::vector<SearchTrial>& res, int c) {
  PairSearchStats s;
  s.name = kClass[c];
  std::vector<double> pt;
  int skipped = 0;
  for (size_t t = c; t < res.size(); t += 4) {
    const SearchTrial& r = res[t];
    if (r.outcome == Outcome::Skipped) {
      skipped++;
      continue;
    }
    s.n++;
    s.failed += r.outcome == Outcome::Failed;
    s.right += r.outcome == Outcome::Done && r.right;
    if (r.outcome == Outcome::Done) pt.push_back(r.p_true);
    if (r.ref == Outcome::Skipped) continue;
    s.ref_n++;
    s.ref_failed += r.ref == Outcome::Failed;
    s.ref_same_best += r.ref == Outcome::Done && r.ref_same_best;
    s.ref_max_dp = std::max(s.ref_max_dp, r.ref_max_dp);
  }
  s.possible = s.n > 0 || skipped == 0;
  s.median_p_true = median(pt);
  return s;
}

}  // namespace

std::vector<PairSearchStats> validate_pair_search(const Spacecraft& sc,
                                                  const PairValidationOptions& opt,
                                                  const Loaded* tables, io::Progress* progress) {
  const Loaded* L = tables && tables_carry_pairs(*tables) ? tables : nullptr;
  const MassProps p_nom = solve(sc, intact_state(sc, opt.fuel));
  const int nb = static_cast<int>(sc.booms.size());
  std::vector<SearchTrial> res(std::max(opt.search_trials, 0));
  parallel_for(opt.search_trials, opt.threads, [&](int t) {
    Draw d;
    try {
      if (draw_trial(sc, p_nom, opt, t, d)) {
        res[t].outcome = Outcome::Failed;
        const auto rs = search_draw(sc, L, d);
        std::vector<double> p;
        auto key = [&](int i, int j) {
          return d.sequence ? i * nb + j : std::min(i, j) * nb + std::max(i, j);
        };
        res[t].right = best_pair(rs, d, nb, p) == key(d.h.first, d.h.second);
        res[t].p_true = p[key(d.h.first, d.h.second)];
        res[t].outcome = Outcome::Done;
        if (L && t < opt.reference_search_trials) search_reference(sc, d, rs, res[t]);
      }
    } catch (const std::exception&) {  // counted as a failure (of the trial or its reference)
      if (res[t].outcome == Outcome::Done)
        res[t].ref = Outcome::Failed;
      else
        res[t].outcome = Outcome::Failed;
    }
    if (progress) progress->step();
  });
  std::vector<PairSearchStats> out;
  for (int c = 0; c < 4; ++c) {
    out.push_back(search_stats(res, c));
    out.back().source = source_of(L, c >= 2);
  }
  return out;
}

namespace {

// Where each class ran, and on the library path its agreement with the
// full model on the reference draws.
std::string pair_reference_text(const std::vector<PairClassStats>& s,
                                const PairValidationOptions& opt) {
  std::string o;
  char b[512];
  for (const auto& c : s) {
    if (!c.possible) continue;
    std::snprintf(b, sizeof b, "%-20s estimated on: %s", c.name.c_str(), c.source.c_str());
    o += b;
    if (c.ref_n > 0) {
      std::snprintf(b, sizeof b,
                    "; against the full model on %d of the first %d draws: %d failed, same "
                    "identifiability call %d/%d, same ML point within its sigma %d/%d (max "
                    "|dX|/sigma %.3g)",
                    c.ref_n, opt.reference_trials, c.ref_failed, c.ref_same_call,
                    c.ref_n - c.ref_failed, c.ref_same_point, c.ref_both_identifiable,
                    c.ref_max_dx_sigma);
      o += b;
    }
    o += "\n";
  }
  return o;
}

}  // namespace

std::string pair_validation_text(const std::vector<PairClassStats>& s,
                                 const PairValidationOptions& opt) {
  std::string o;
  char b[512];
  std::snprintf(b, sizeof b,
                "\ntwo booms at once: %d trials (pair and modes given; X uniform on each boom; "
                "fuel ~ N(%.2f, %.3f))\n%-20s %5s %6s %7s %8s %9s %9s %10s %11s %7s %8s\n",
                opt.trials, opt.fuel, opt.fuel_sigma, "class", "n", "failed", "ident%", "cover%",
                "cov_id%", "med_err_m", "med_sig_m", "curve_d_m", "flat%", "med_s");
  o += b;
  for (const auto& c : s) {
    if (!c.possible) {
      std::snprintf(b, sizeof b, "%-20s   n/a (the spacecraft has no such pair)\n", c.name.c_str());
    } else {
      const int n = std::max(c.n, 1);
      std::snprintf(
          b, sizeof b, "%-20s %5d %6d %7.1f %8.2f %9.2f %9.4g %10.4g %11.4g %7.1f %8.3f\n",
          c.name.c_str(), c.n, c.failed, 100.0 * c.identifiable / n, 100.0 * c.covered / n,
          100.0 * c.covered_identifiable / std::max(c.identifiable, 1), c.median_error_m,
          c.median_sigma_m, c.median_curve_distance_m,
          100.0 * c.flat_unidentified / std::max(c.n - c.failed - c.identifiable, 1),
          c.median_seconds);
    }
    o += b;
  }
  o += pair_reference_text(s, opt);
  o += "(cover: truth inside the 99.73 % likelihood-ratio set, 2 dof, failed trials counted as "
       "not covered;\n curve_d: truth to the nearest sample of the consistent curve, for the "
       "non-identifiable ones;\n flat: share of the non-identifiable with a break where one boom "
       "alone would not be located within\n the identifiability reach, i.e. where dPhi/dX is "
       "flat)\n";
  return o;
}

nlohmann::json pair_validation_json(const std::vector<PairClassStats>& s) {
  auto fin = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : s)
    j.push_back({{"class", c.name},
                 {"possible", c.possible},
                 {"n", c.n},
                 {"failed", c.failed},
                 {"identifiable", c.identifiable},
                 {"covered", c.covered},
                 {"covered_identifiable", c.covered_identifiable},
                 {"flat_unidentified", c.flat_unidentified},
                 {"median_error_m", fin(c.median_error_m)},
                 {"median_sigma_m", fin(c.median_sigma_m)},
                 {"median_curve_distance_m", fin(c.median_curve_distance_m)},
                 {"median_seconds", fin(c.median_seconds)},
                 {"source", c.source},
                 {"reference",
                  {{"n", c.ref_n},
                   {"failed", c.ref_failed},
                   {"same_call", c.ref_same_call},
                   {"both_identifiable", c.ref_both_identifiable},
                   {"same_point", c.ref_same_point},
                   {"max_dx_over_sigma", c.ref_max_dx_sigma}}}});
  return j;
}

nlohmann::json pair_search_json(const std::vector<PairSearchStats>& s) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& c : s)
    j.push_back({{"class", c.name},
                 {"possible", c.possible},
                 {"n", c.n},
                 {"failed", c.failed},
                 {"right", c.right},
                 {"median_p_true", std::isfinite(c.median_p_true) ? nlohmann::json(c.median_p_true)
                                                                  : nlohmann::json(nullptr)},
                 {"source", c.source},
                 {"reference",
                  {{"n", c.ref_n},
                   {"failed", c.ref_failed},
                   {"same_best_pair", c.ref_same_best},
                   {"max_dp", c.ref_max_dp}}}});
  return j;
}

std::string pair_search_text(const std::vector<PairSearchStats>& s,
                             const PairValidationOptions& opt, int n_booms) {
  const int pairs = n_booms * (n_booms - 1) / 2;
  std::string o;
  char b[512];
  std::snprintf(b, sizeof b,
                "\nwhich pair: %d trials, every pair and mode searched (%d hypotheses for one "
                "observation, %d for a sequence)\n%-20s %5s %6s %12s %14s\n",
                opt.search_trials, 4 * pairs, 8 * pairs, "class", "n", "failed", "pair_right%",
                "median_P_true");
  o += b;
  for (const auto& c : s) {
    if (!c.possible)
      std::snprintf(b, sizeof b, "%-20s   n/a\n", c.name.c_str());
    else
      std::snprintf(b, sizeof b, "%-20s %5d %6d %12.1f %14.4f  (%s)\n", c.name.c_str(), c.n,
                    c.failed, 100.0 * c.right / std::max(c.n, 1), c.median_p_true,
                    c.source.c_str());
    o += b;
    if (c.possible && c.ref_n > 0) {
      std::snprintf(b, sizeof b,
                    "%-20s   against the full model on %d draws: %d failed, same best pair %d, "
                    "max |P_lib - P_full| %.3g over every hypothesis\n",
                    "", c.ref_n, c.ref_failed, c.ref_same_best, c.ref_max_dp);
      o += b;
    }
  }
  return o;
}

}  // namespace boomtab
