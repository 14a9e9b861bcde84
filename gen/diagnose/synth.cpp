#include "diagnose/synth.hpp"

#include <algorithm>
#include <cmath>

namespace boomtab::diag {

ObsState random_state(const Spacecraft& sc, const StateDraw& d, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  ObsState s;
  s.fuel = d.fuel_lo + (d.fuel_hi - d.fuel_lo) * U(rng);
  const size_t nb = sc.booms.size();
  s.f.assign(nb, 1.0);
  if (nb == 0 || U(rng) >= d.p_broken) return s;
  const int nbroken = (nb > 1 && U(rng) < d.p_second) ? 2 : 1;
  std::vector<int> which;
  while ((int)which.size() < nbroken) {
    const int b = std::uniform_int_distribution<int>(0, (int)nb - 1)(rng);
    if (std::find(which.begin(), which.end(), b) == which.end()) which.push_back(b);
  }
  for (int b : which) {
    const BoomParts& bp = sc.booms[b].parts;
    const double L = bp.length();
    double x;
    if (U(rng) < d.p_tip_cut && bp.parts.size() > 1) {
      // Tip hardware: one of the parts after the main wire, uniformly, so the
      // short preamplifier and sphere are hit as often as the thin wire.
      const size_t part = std::uniform_int_distribution<size_t>(1, bp.parts.size() - 1)(rng);
      x = bp.part_start(part) + bp.parts[part].length_m * U(rng);
    } else {
      x = L * (0.03 + 0.95 * U(rng));
    }
    s.f[b] = std::clamp(x / L, 0.0, 1.0 - 1e-9);
    if (U(rng) < d.p_known_undeployed) s.undeployed.push_back(b);
  }
  std::sort(s.undeployed.begin(), s.undeployed.end());
  return s;
}

std::vector<ObsRow> random_rows(const Spacecraft& sc, int n, const StateDraw& d,
                                std::mt19937_64& rng) {
  std::vector<ObsRow> rows(n);
  for (int i = 0; i < n; ++i) {
    rows[i].id = "r" + std::to_string(i + 1);
    rows[i].state = random_state(sc, d, rng);
  }
  return rows;
}

void synth_rows(const Spacecraft& nominal, const std::vector<Effect>& effects,
                std::vector<ObsRow>& rows, double noise_deg, std::mt19937_64& rng) {
  if (!(noise_deg > 0 && std::isfinite(noise_deg)))
    throw InputError("--noise-deg must be finite and > 0 (sigma_deg of the observations)");
  const Applied a = apply_effects(nominal, effects);
  std::normal_distribution<double> N(0, noise_deg * M_PI / 180);
  for (ObsRow& r : rows) {
    const Vector3d m = predict_mpa(a, r.state);
    const double a1 = N(rng), a2 = N(rng);
    r.mpa = tangent_offset(m, a1, a2);
    if (r.mpa.z() < 0) r.mpa = -r.mpa;
    r.sigma_deg = noise_deg;
  }
}

std::vector<Effect> effects_from_args(const Spacecraft& sc, const std::vector<std::string>& names,
                                      const std::vector<std::string>& assignments) {
  std::vector<Effect> out;
  std::vector<std::vector<bool>> set;
  for (const auto& n : names) {
    if (!is_effect(n))
      throw InputError("--effect: unknown effect \"" + n + "\" (see formats README sec. 5)");
    for (const auto& e : out)
      if (e.name == n) throw InputError("--effect: " + n + " given twice");
    out.push_back({n, std::vector<double>(effect_param_names(n, sc).size(), 0.0)});
    set.emplace_back(out.back().params.size(), false);
  }
  for (const auto& as : assignments) {
    const size_t eq = as.find('=');
    if (eq == std::string::npos) throw InputError("--param: \"" + as + "\" is not k=v");
    std::string key = as.substr(0, eq), only;
    const size_t dot = key.find('.');
    if (dot != std::string::npos) {
      only = key.substr(0, dot);
      key = key.substr(dot + 1);
    }
    double v = 0;
    size_t used = 0;
    try {
      v = std::stod(as.substr(eq + 1), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != as.size() - eq - 1 || !std::isfinite(v))
      throw InputError("--param: \"" + as + "\": value is not a finite number");
    int hits = 0;
    for (size_t e = 0; e < out.size(); ++e) {
      if (!only.empty() && out[e].name != only) continue;
      const auto pn = effect_param_names(out[e].name, sc);
      for (size_t k = 0; k < pn.size(); ++k)
        if (pn[k] == key) {
          if (set[e][k]) throw InputError("--param: " + out[e].name + "." + key + " given twice");
          out[e].params[k] = v;
          set[e][k] = true;
          ++hits;
        }
    }
    if (hits == 0)
      throw InputError("--param: no effect given takes parameter \"" + as.substr(0, eq) + "\"");
    if (hits > 1)
      throw InputError("--param: \"" + key + "\" is ambiguous, write effect." + key + "=v");
  }
  for (size_t e = 0; e < out.size(); ++e) {
    const auto pn = effect_param_names(out[e].name, sc);
    for (size_t k = 0; k < pn.size(); ++k)
      if (!set[e][k]) {
        // fuel_asymmetry: the last dk may be left out, it is -sum of the others.
        const bool last_d = out[e].name == "fuel_asymmetry" && k + 1 == pn.size() && k > 0;
        if (!last_d) throw InputError("effect " + out[e].name + " needs --param " + pn[k] + "=v");
        double s = 0;
        for (size_t j = 0; j < k; ++j) s += out[e].params[j];
        out[e].params[k] = -s;
      }
  }
  return out;
}

}  // namespace boomtab::diag
