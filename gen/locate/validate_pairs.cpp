// Two-boom Monte-Carlo (validate_pairs.hpp).
#include "locate/validate_pairs.hpp"

#include "locate/monte_carlo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

namespace boomtab {
namespace {

struct PairTrial {
  int cls = 0;
  bool ok = false, identifiable = false, covered = false, flat = false;
  double error = 0, sigma = 0, curve_distance = 0, seconds = 0;
};

const char* kClass[4] = {"adjacent, one obs", "opposite, one obs", "adjacent, sequence",
                         "opposite, sequence"};

// One random two-boom trial t: class t % 4, pair, modes, X, noisy MPAs.
struct Draw {
  int cls = 0;
  bool sequence = false, flat = false;
  PairHypothesis h;
  double xi = 0, xj = 0;
  TwoBoomObservation obs;
  TwoBoomOptions to;
};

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
  auto flat = [&](int b, double x) {
    const BoomParts& bp = sc.booms[b].parts;
    return x < 12.0 || (bp.parts.size() > 3 && x >= bp.part_start(2) && x <= bp.part_start(3));
  };
  d.flat = flat(h.first, d.xi) || flat(h.second, d.xj);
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

}  // namespace

std::vector<PairClassStats> validate_pairs(const Spacecraft& sc, const PairValidationOptions& opt) {
  const MassProps p_nom = solve(sc, intact_state(sc, opt.fuel));
  std::vector<PairTrial> trials(std::max(opt.trials, 0));
  parallel_for(opt.trials, opt.threads, [&](int t) {
    PairTrial& tr = trials[t];
    Draw d;
    try {
      if (!draw_trial(sc, p_nom, opt, t, d)) return;
      tr.cls = d.cls;
      tr.flat = d.flat;
      const PairHypothesis& h = d.h;
      const TwoBoomObservation& obs = d.obs;
      const TwoBoomOptions& to = d.to;
      const double xi = d.xi, xj = d.xj;
      const auto t0 = std::chrono::steady_clock::now();
      const PairResult r = locate_pair(sc, obs, to, h);
      tr.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double f_true = PairLikelihood(sc, obs, to, h).neg2ll(xi, xj);
      tr.identifiable = r.identifiable;
      tr.covered = f_true <= r.neg2ll_min + to.dchi2;
      tr.error = std::max(std::fabs(r.x_m(0) - xi), std::fabs(r.x_m(1) - xj));
      tr.sigma = r.sigma_m.maxCoeff();
      tr.curve_distance = INFINITY;
      for (const auto& c : r.curve)
        tr.curve_distance = std::min(tr.curve_distance, std::hypot(c.xi - xi, c.xj - xj));
      tr.ok = true;
    } catch (const std::exception&) {
    }
  });

  std::vector<PairClassStats> out(4);
  for (int c = 0; c < 4; ++c) {
    PairClassStats& s = out[c];
    s.name = kClass[c];
    std::vector<double> err, sig, dist, sec;
    for (const auto& t : trials) {
      if (t.cls != c) continue;
      if (!t.ok) {
        s.failed++;
        continue;
      }
      s.n++;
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
    s.median_error_m = median(err);
    s.median_sigma_m = median(sig);
    s.median_curve_distance_m = median(dist);
    s.median_seconds = median(sec);
  }
  return out;
}

std::vector<PairSearchStats> validate_pair_search(const Spacecraft& sc,
                                                  const PairValidationOptions& opt) {
  const MassProps p_nom = solve(sc, intact_state(sc, opt.fuel));
  struct R {
    int cls = -1;
    bool right = false;
    double p_true = 0;
  };
  std::vector<R> res(std::max(opt.search_trials, 0));
  parallel_for(opt.search_trials, opt.threads, [&](int t) {
    Draw d;
    try {
      if (!draw_trial(sc, p_nom, opt, t, d)) return;
      d.to.threads = 1;
      const int nb = static_cast<int>(sc.booms.size());
      const auto rs = locate_pairs(sc, d.obs, d.to, pair_hypotheses(nb, d.sequence));
      std::vector<double> p(nb * nb, 0.0);  // summed over modes; unordered for one observation
      auto key = [&](int i, int j) {
        return d.sequence ? i * nb + j : std::min(i, j) * nb + std::max(i, j);
      };
      for (const auto& r : rs) p[key(r.h.first, r.h.second)] += r.probability;
      const int best = static_cast<int>(std::max_element(p.begin(), p.end()) - p.begin());
      res[t].cls = d.cls;
      res[t].right = best == key(d.h.first, d.h.second);
      res[t].p_true = p[key(d.h.first, d.h.second)];
    } catch (const std::exception&) {
    }
  });
  std::vector<PairSearchStats> out(4);
  for (int c = 0; c < 4; ++c) {
    out[c].name = kClass[c];
    std::vector<double> pt;
    for (const auto& r : res)
      if (r.cls == c) {
        out[c].n++;
        out[c].right += r.right;
        pt.push_back(r.p_true);
      }
    out[c].median_p_true = median(pt);
  }
  return out;
}

void print_pair_validation(const std::vector<PairClassStats>& s, const PairValidationOptions& opt) {
  std::printf(
      "\ntwo booms at once: %d trials (pair and modes given; X uniform on each boom; fuel ~ "
      "N(%.2f, %.3f))\n",
      opt.trials, opt.fuel, opt.fuel_sigma);
  std::printf("%-20s %5s %7s %8s %9s %9s %10s %11s %7s %8s\n", "class", "n", "ident%", "cover%",
              "cov_id%", "med_err_m", "med_sig_m", "curve_d_m", "flat%", "med_s");
  for (const auto& c : s)
    std::printf("%-20s %5d %7.1f %8.2f %9.2f %9.4g %10.4g %11.4g %7.1f %8.3f\n", c.name.c_str(),
                c.n, 100.0 * c.identifiable / std::max(c.n, 1),
                100.0 * c.covered / std::max(c.n, 1),
                100.0 * c.covered_identifiable / std::max(c.identifiable, 1), c.median_error_m,
                c.median_sigma_m, c.median_curve_distance_m,
                100.0 * c.flat_unidentified / std::max(c.n - c.identifiable, 1), c.median_seconds);
  std::printf(
      "(cover: truth inside the 99.73 %% likelihood-ratio set, 2 dof; curve_d: truth to the "
      "nearest sample of\n"
      " the consistent curve, for the non-identifiable ones; flat: share of the non-identifiable "
      "with a break where\n"
      " dPhi/dX is flat, X < 12 m or on the thin wire; failed trials are not counted)\n");
}

void print_pair_search(const std::vector<PairSearchStats>& s, const PairValidationOptions& opt) {
  std::printf(
      "\nwhich pair: %d trials, every pair and mode searched (24 hypotheses for one observation, "
      "48 for a "
      "sequence)\n%-20s %5s %12s %14s\n",
      opt.search_trials, "class", "n", "pair_right%", "median_P_true");
  for (const auto& c : s)
    std::printf("%-20s %5d %12.1f %14.4f\n", c.name.c_str(), c.n,
                100.0 * c.right / std::max(c.n, 1), c.median_p_true);
}

}  // namespace boomtab
