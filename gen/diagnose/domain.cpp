#include "diagnose/domain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace boomtab::diag {

namespace {

// A free direction moving a probe's MPA by more than this many noise floors
// per effect scale leaves the correction unconstrained there.
constexpr double kFree = 0.1;

std::string states_text(const Domain& dom) {
  std::string s;
  for (size_t k = 0; k < dom.states.size() && k < 4; ++k) s += (k ? ", " : "") + dom.states[k];
  if (dom.states.size() > 4) s += ", ...";
  return s;
}

std::string warning(const Domain& dom, const Extrapolation& e, double floor_deg) {
  char b[512];
  if (e.unconstrained)
    std::snprintf(b, sizeof b,
                  "the fitted correction rests on fuel %.2f-%.2f and the boom states %s; at %s "
                  "the rows leave it unconstrained (its prediction there is a guess)",
                  dom.fuel_lo, dom.fuel_hi, states_text(dom).c_str(), e.probe.c_str());
  else
    std::snprintf(b, sizeof b,
                  "the fitted correction rests on fuel %.2f-%.2f and the boom states %s; used at "
                  "%s it is uncertain by %.3g deg (1 sigma, %.1f x the noise floor)",
                  dom.fuel_lo, dom.fuel_hi, states_text(dom).c_str(), e.probe.c_str(),
                  e.sigma_pred_deg, e.sigma_pred_deg / floor_deg);
  return b;
}

bool worse(const Extrapolation& a, const Extrapolation& b) {
  if (a.unconstrained != b.unconstrained) return a.unconstrained;
  return a.sigma_pred_deg > b.sigma_pred_deg;
}

}  // namespace

void extrapolate(const Selection& S, const ProbeSet& P, double floor_deg, Domain& dom) {
  if (S.members.empty()) return;
  const Linearization& Lp = P.L;
  const std::vector<int> I = lin_columns(Lp, mask_of(Lp, S.fit.model));
  const Extrapolation* worst_fuel = nullptr;
  const Extrapolation* worst_state = nullptr;
  dom.probes.reserve(P.probes.size());
  for (size_t i = 0; i < P.probes.size(); ++i) {
    const Probe& p = P.probes[i];
    Extrapolation e;
    char b[256];
    std::snprintf(b, sizeof b, "fuel %.2f, %s", p.state.fuel, p.label.c_str());
    e.probe = b;
    e.fuel = p.state.fuel;
    e.observed = p.observed;
    e.change_deg = P.change_deg[i];
    Eigen::MatrixXd J(2, I.size());
    for (size_t j = 0; j < I.size(); ++j) J.col(j) = Lp.X.block<2, 1>(2 * i, I[j]);
    if (!I.empty()) {
      const Eigen::Matrix2d V = J * S.fit.cov * J.transpose();
      e.sigma_pred_deg = std::sqrt(std::max(0.0, V.eigenvalues().real().maxCoeff())) * floor_deg;
      if (S.fit.null.cols() > 0) {
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(J * S.fit.null);
        e.unconstrained = svd.singularValues().size() > 0 && svd.singularValues()[0] > kFree;
      }
    }
    dom.probes.push_back(e);
  }
  for (size_t i = 0; i < dom.probes.size(); ++i) {
    const Extrapolation& e = dom.probes[i];
    if (e.observed || !(e.unconstrained || e.sigma_pred_deg > floor_deg)) continue;
    const bool state_seen =
        std::find(dom.states.begin(), dom.states.end(), P.probes[i].label) != dom.states.end();
    const Extrapolation*& w = state_seen ? worst_fuel : worst_state;
    if (!w || worse(e, *w)) w = &e;
  }
  if (worst_fuel) dom.warnings.push_back(warning(dom, *worst_fuel, floor_deg));
  if (worst_state) dom.warnings.push_back(warning(dom, *worst_state, floor_deg));
}

}  // namespace boomtab::diag
