// The goals of validate-diagnosis, from the per-set results. A set that
// could not be made or diagnosed is in the population of every goal its
// kind belongs to, and fails it.
#include <algorithm>
#include <cmath>

#include "diagnose/oov.hpp"
#include "diagnose/stats.hpp"
#include "diagnose/validate.hpp"

namespace boomtab::diag {

namespace {

bool in(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

double floor_rms(const SetResult& r) {
  return r.d.noise_floor_deg * std::sqrt(2.0);
}

}  // namespace

bool GoalScore::met() const {
  if (b == 0) return !at_most ? false : true;
  return at_most ? a <= need * b : a >= need * b;
}

bool ValidationResult::all_met() const {
  for (const auto& g : goals)
    if (!g.met()) return false;
  return diag60_s[1] < 1.0;
}

bool found_effect(const SetResult& r, const std::string& t) {
  if (!r.ok) return false;
  for (const auto& m : r.d.verdict.members)
    if (m.name == t || in(m.confused_with, t)) return true;
  return false;
}

bool found_single(const SetResult& r) {
  return r.ok && !r.truth.vocab.empty() && found_effect(r, r.truth.vocab[0].name);
}

bool exact_single(const SetResult& r) {
  return r.ok && !r.truth.vocab.empty() && r.d.verdict.effect == r.truth.vocab[0].name;
}

bool flagged(const SetResult& r) {
  return r.ok && !r.d.verdict.explained;
}

int params_within(const SetResult& r) {
  if (!exact_single(r) || r.truth.vocab[0].params.empty()) return -1;
  const Member& m = r.d.verdict.members[0];
  int checked = 0;
  for (size_t k = 0; k < m.fitted.params.size() && k < m.sigma.size(); ++k) {
    if (!std::isfinite(m.sigma[k])) continue;  // not constrained: nothing to check
    ++checked;
    if (!(std::fabs(m.fitted.params[k] - r.truth.vocab[0].params[k]) <= 3 * m.sigma[k])) return 0;
  }
  return checked ? 1 : -1;
}

bool heldout_inconsistent(const SetResult& r) {
  if (!r.ok) return false;
  double c = 0, dof = 0;
  for (const auto& row : r.d.rows) {
    c += row.heldout_chi2;
    dof += row.dof;
  }
  return dof > 0 && chi2_sf(c, dof) < r.d.adequacy.alpha / 3;
}

bool time_dependent_truth(const SetResult& r) {
  return !r.truth.oov.empty() && oov_effect(r.truth.oov).needs_time;
}

std::vector<GoalScore> score_goals(const ValidationResult& res) {
  GoalScore found{"found, gap chi2 >= 30 (single)", 0, 0, 0.98},
      exact{"exact where the data can tell (single, >= 30)", 0, 0, 0.85},
      none{"none sets: none, nothing added", 0, 0, 0.95},
      two{"two-effect sets: both found", 0, 0, 0.75},
      floor{"held-out RMS after <= 1.2 x floor (found)", 0, 0, 0.90},
      par{"parameters within 3 sigma (exact)", 0, 0, 0.95},
      spur{"spurious second effect (single)", 0, 0, 0.05, true},
      oov{"out of vocabulary, gap >= 300: not explained", 0, 0, 0.90},
      cons{"held-out inconsistent with noise: not explained", 0, 0, 1.0},
      wrong{"in-vocabulary single and none sets flagged", 0, 0, 0.05, true},
      next{"recommended rows separate confused sets (>= 30)", 0, 0, 0.80},
      when{"time-dependent gap >= 300 never blamed silently", 0, 0, 1.0};
  for (const SetResult& r : res.sets) {
    if (r.kind == "single" && r.gap >= 30) {
      ++found.b;
      found.a += found_single(r);
      if (!r.ok || r.d.verdict.confused_with.empty()) {
        ++exact.b;
        exact.a += exact_single(r);
      }
    }
    if (r.kind == "single") {
      ++spur.b;
      spur.a += !r.ok || r.d.verdict.members.size() > 1;
      if (!r.ok || found_single(r)) {
        ++floor.b;
        floor.a += r.ok && r.d.verdict.heldout_after_deg <= 1.2 * floor_rms(r);
      }
      const int p = params_within(r);
      if (!r.ok || p >= 0) {
        ++par.b;
        par.a += p == 1;
      }
    }
    if (r.kind == "none") {
      ++none.b;
      none.a += r.ok && r.d.verdict.members.empty();
    }
    if (r.kind == "two") {
      ++two.b;
      two.a += found_effect(r, r.truth.vocab[0].name) && found_effect(r, r.truth.vocab[1].name);
    }
    if (r.kind == "single" || r.kind == "none") {
      ++wrong.b;
      wrong.a += !r.ok || flagged(r);
    }
    if (r.kind == "oov" && r.gap >= 300) {
      ++oov.b;
      oov.a += flagged(r);
    }
    if (!r.ok || heldout_inconsistent(r)) {
      ++cons.b;
      cons.a += flagged(r);
    }
    if (r.next_tried && r.gap >= 30) {
      ++next.b;
      next.a += r.next_separated;
    }
    if (time_dependent_truth(r) && r.gap >= 300 && (!r.ok || !r.d.verdict.members.empty())) {
      ++when.b;
      when.a += r.ok && (!r.d.verdict.explained || !r.d.verdict.time_note.empty());
    }
  }
  return {found, exact, none, two, floor, par, spur, oov, cons, wrong, next, when};
}

}  // namespace boomtab::diag
