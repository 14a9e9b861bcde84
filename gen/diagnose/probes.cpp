#include "diagnose/probes.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "diagnose/regimes.hpp"

namespace boomtab::diag {

namespace {

// A probe's fuel counts as observed within this margin of the data's range.
constexpr double kFuelMargin = 0.025;
constexpr int kMaxStates = 8;   // the most frequent boom states of the data
constexpr double kInner = 0.1;  // multi-boom probes: cut this far along the innermost part
// The outer Gauss-Legendre nodes of a 0.1-wide fuel band: 0.05 sqrt(3/5) off its centre.
const double kNode = 0.05 * std::sqrt(0.6);

std::vector<ObsState> probe_states(const FitData& d, const Domain& dom) {
  const Spacecraft& sc = *d.sc;
  std::vector<ObsState> shapes;
  ObsState intact;
  intact.f.assign(sc.booms.size(), 1.0);
  shapes.push_back(intact);
  // the data's boom states, most frequent first
  std::map<std::string, std::pair<int, size_t>> seen;
  for (size_t i = 0; i < d.n(); ++i) {
    auto& s = seen[state_class(sc, d.states[i])];
    if (s.first++ == 0) s.second = i;
  }
  std::vector<std::pair<int, size_t>> order;
  for (const auto& [k, v] : seen)
    if (k != "intact") order.push_back(v);
  std::stable_sort(order.begin(), order.end(), [](auto& a, auto& b) { return a.first > b.first; });
  for (size_t j = 0; j < order.size() && int(j) < kMaxStates; ++j)
    shapes.push_back(d.states[order[j].second]);
  // each boom cut half way along each of its parts, unless already there
  for (size_t b = 0; b < sc.booms.size(); ++b) {
    const BoomParts& bp = sc.booms[b].parts;
    if (!(bp.length() > 0)) continue;
    for (size_t p = 0; p < bp.parts.size(); ++p) {
      ObsState s = intact;
      s.f[b] = (bp.part_start(p) + 0.5 * bp.parts[p].length_m) / bp.length();
      if (!seen.count(state_class(sc, s))) shapes.push_back(s);
    }
  }
  // Several booms cut near the root (kInner of the innermost part): each pair, and
  // all of them. Cutting booms together changes the spin-axis inertia with
  // little tilt of its own, so an effect that scales with the inertia
  // (a product of inertia, a CM offset) parts from a constant tilt there.
  const size_t nb = sc.booms.size();
  auto inner = [&](size_t b) {
    const BoomParts& bp = sc.booms[b].parts;
    return bp.length() > 0 && !bp.parts.empty() ? kInner * bp.parts[0].length_m / bp.length()
                                                : -1.0;
  };
  ObsState every = intact;
  bool all_cut = nb > 2;
  for (size_t a = 0; a < nb; ++a) {
    all_cut = all_cut && inner(a) > 0;
    if (inner(a) > 0) every.f[a] = inner(a);
    for (size_t b = a + 1; b < nb; ++b) {
      if (!(inner(a) > 0 && inner(b) > 0)) continue;
      ObsState s = intact;
      s.f[a] = inner(a);
      s.f[b] = inner(b);
      if (!seen.count(state_class(sc, s))) shapes.push_back(s);
    }
  }
  if (all_cut && !seen.count(state_class(sc, every))) shapes.push_back(every);
  (void)dom;
  std::vector<ObsState> out;
  for (const ObsState& shape : shapes)
    for (int k = 0; k < 10; ++k) {
      ObsState s = shape;
      s.fuel = 0.05 + 0.1 * k;
      out.push_back(s);
    }
  return out;
}

}  // namespace

Domain observed_domain(const Spacecraft& sc, const ObsSet& obs) {
  Domain dom;
  dom.fuel_lo = 1;
  dom.fuel_hi = 0;
  std::vector<std::string> states;
  double t0 = INFINITY, t1 = -INFINITY;
  for (const auto& r : obs.rows) {
    dom.fuel_lo = std::min(dom.fuel_lo, r.state.fuel);
    dom.fuel_hi = std::max(dom.fuel_hi, r.state.fuel);
    const std::string c = state_class(sc, r.state);
    if (std::find(states.begin(), states.end(), c) == states.end()) states.push_back(c);
    if (!r.time.empty()) {
      t0 = std::min(t0, r.t);
      t1 = std::max(t1, r.t);
    }
  }
  std::sort(states.begin(), states.end());
  dom.states = states;
  dom.has_time = t1 >= t0;
  if (dom.has_time) {
    dom.time_first = format_time(t0, obs.time_iso);
    dom.time_last = format_time(t1, obs.time_iso);
  }
  return dom;
}

ProbeSet make_probes(const FitData& d, const Domain& dom, const Point& final_point,
                     const std::vector<std::string>& effects, double floor_rad, bool band_nodes) {
  ProbeSet P;
  const Spacecraft& sc = *d.sc;
  const std::vector<ObsState> all = probe_states(d, dom);
  P.data = std::make_unique<FitData>();
  FitData& pd = *P.data;
  pd.sc = d.sc;
  pd.threads = d.threads;
  // The final model's and the nominal model's MPA at every probe.
  const Applied fin = apply_effects(sc, model_effects(sc, final_point.model, final_point.u));
  const Applied nom = apply_effects(sc, {});
  // A probe either model cannot solve is left out, and counted (the
  // diagnosis says how many in its domain warnings).
  std::vector<ObsState> states;
  std::vector<Vector3d> mf, mn;
  for (const ObsState& s : all) {
    try {
      const Vector3d a = predict_mpa(fin, s, eval_solve_options());
      const Vector3d b = predict_mpa(nom, s, eval_solve_options());
      states.push_back(s);
      mf.push_back(a);
      mn.push_back(b);
    } catch (const std::runtime_error&) {
      ++P.unsolved;
    }
  }
  d.solves += long(2 * all.size());
  const size_t centres = states.size();
  std::vector<std::vector<size_t>> nodes(centres);
  for (size_t i = 0; i < centres; ++i) {
    nodes[i] = {i};
    if (!band_nodes) continue;
    std::vector<size_t> more;
    for (double off : {-kNode, kNode}) {
      ObsState s = states[i];
      s.fuel = std::clamp(s.fuel + off, 0.0, 1.0);
      try {
        mf.push_back(predict_mpa(fin, s, eval_solve_options()));
        states.push_back(s);
        more.push_back(states.size() - 1);
      } catch (const std::runtime_error&) {
        ++P.unsolved_nodes;  // the probe keeps its centre alone (reported)
      }
      d.solves += 1;
    }
    if (more.size() == 2) nodes[i] = {more[0], i, more[1]};
  }
  pd.states = states;
  pd.sigma_rad.assign(states.size(), floor_rad);
  pd.obs = mf;
  std::vector<Vector2d> zero(states.size(), Vector2d::Zero());
  std::vector<std::vector<int>> one_fold(1);
  for (size_t i = 0; i < states.size(); ++i) one_fold[0].push_back(int(i));
  P.L = linearize(pd, final_point, effects, one_fold, &zero);
  d.solves += pd.solves.load();
  for (size_t i = 0; i < centres; ++i) {
    Probe p;
    p.state = states[i];
    p.label = state_class(sc, states[i]);
    const bool fuel_in =
        p.state.fuel >= dom.fuel_lo - kFuelMargin && p.state.fuel <= dom.fuel_hi + kFuelMargin;
    p.observed =
        fuel_in && std::find(dom.states.begin(), dom.states.end(), p.label) != dom.states.end();
    p.nodes = nodes[i];
    p.weights = nodes[i].size() == 3 ? std::vector<double>{5.0 / 18, 8.0 / 18, 5.0 / 18}
                                     : std::vector<double>{1.0};
    P.probes.push_back(p);
    P.change_deg.push_back(angle_between(mf[i], mn[i]) * 180 / M_PI);
  }
  return P;
}

}  // namespace boomtab::diag
