// `boomtab locate` computed (locate.hpp).
#include "locate/locate.hpp"

#include <algorithm>
#include <cmath>

#include "locate/pair_library.hpp"
#include "tables/build_table.hpp"

namespace boomtab {
namespace {

[[noreturn]] void fail(const std::string& what) {
  throw InputError("locate: " + what);
}

// The fuel the answer is for: required with several tables (they hold
// several fuel states, and a silent pick would be a guess), the table's own
// with one; never outside the tables.
void choose_fuel(const Loaded& L, const LocateRequest& q, LocateResult& r) {
  if (std::isnan(q.fuel)) {
    if (L.t.size() > 1)
      fail("--fuel is required: the " + std::to_string(L.t.size()) +
           " tables hold several fuel states (give the nominal fill fraction)");
    r.fuel = L.t[0].fuel_fraction;
    r.fuel_source = "the one table's";
  } else {
    if (!(q.fuel >= 0 && q.fuel <= 1)) fail("--fuel: must be in [0, 1]");
    if (L.t.size() == 1 && q.fuel != L.t[0].fuel_fraction)
      fail("--fuel: " + L.files[0] + " is the one table, at fuel " +
           std::to_string(L.t[0].fuel_fraction) + "; give tables that bracket the fuel");
    require_fuel_inside(L, q.fuel, "--fuel", "locate");
    r.fuel = q.fuel;
    r.fuel_source = "--fuel";
  }
  if (!(q.fuel_sigma >= 0) || !std::isfinite(q.fuel_sigma)) fail("--fuel-sigma: must be >= 0");
  r.fuel_sigma = L.t.size() > 1 ? q.fuel_sigma : 0.0;
  if (L.t.size() == 1 && q.fuel_sigma > 0)
    r.warnings.push_back("--fuel-sigma ignored: one table gives no fuel slope to propagate");
}

void check_request(const LocateRequest& q) {
  if (q.after.empty() || q.after.size() > 2)
    fail("--after: give it once (one event) or twice (a sequence of two)");
  if (!(q.sigma_rad > 0) || !std::isfinite(q.sigma_rad))
    fail("--sigma-deg: the MPA 1-sigma must be > 0 and finite");
  if (!(q.prior_two_boom > 0 && q.prior_two_boom < 1)) fail("--prior-two-boom: must be in (0, 1)");
  if (!(q.prior_no_break > 0 && q.prior_no_break < 1)) fail("--prior-no-break: must be in (0, 1)");
}

// The generator's two-boom search: the request's observations, and its
// noise and fuel as the result was prepared with.
TwoBoomObservation observation(const LocateRequest& q) {
  TwoBoomObservation obs;
  obs.before = q.before;
  obs.after = q.after;
  return obs;
}
TwoBoomOptions two_boom_options(const LocateRequest& q, const LocateResult& r) {
  TwoBoomOptions to;
  to.sigma_rad = q.sigma_rad;
  to.model_sigma_rad = r.model_sigma_rad;
  to.fuel = r.fuel;
  to.fuel_sigma = r.fuel_sigma;
  return to;
}

// The library's locate options for one observation: the request's noise
// and prior, the fuel and model sigma the result was prepared with.
bt_locate_options locate_options(const LocateRequest& q, const LocateResult& r) {
  return pair_locate_options(two_boom_options(q, r), q.prior_no_break);
}

void single_boom(const Loaded& L, const LocateRequest& q, LocateResult& r) {
  const bt_locate_options o = locate_options(q, r);
  r.status = bt_locate(L.ptr.data(), static_cast<uint32_t>(L.ptr.size()), q.before.data(),
                       q.after[0].data(), &o, &r.single);
  if (r.status != BT_OK && r.status != BT_E_NO_FIT)
    fail(std::string(bt_strerror(r.status)) + " (bt_locate status " + std::to_string(r.status) +
         ")");
  const double s2 = 2 * q.sigma_rad * q.sigma_rad + r.model_sigma_rad * r.model_sigma_rad;
  for (uint32_t i = 0; i < r.single.n_candidates; i++) {
    const bt_locate_candidate& c = r.single.candidate[i];
    double d[2], g[2];
    predicted_shift(L, r.fuel, static_cast<int>(c.boom), c.mode, c.x_m, d, g);
    r.checks.push_back(check_shift(r.single.shift, d, g, s2, r.fuel_sigma * r.fuel_sigma));
  }
  // The answer's own claim: the most probable single-boom hypothesis, unless
  // "no break" is more probable.
  if (r.single.n_candidates > 0 &&
      r.single.candidate[0].probability > r.single.no_break_probability)
    r.consistent = r.checks[0].consistent;
}

// ln of the single-boom mixture (no break + every candidate, with their
// priors), in bt_locate's constant: comparable with PairResult::log_evidence
// for one observation.
double log_single_evidence(const bt_locate_result& r, double prior_no_break) {
  std::vector<double> t{std::log(prior_no_break) - 0.5 * r.chi2_no_break};
  for (uint32_t i = 0; i < r.n_candidates; i++)
    t.push_back(std::log((1 - prior_no_break) / r.n_candidates) + r.candidate[i].log_evidence);
  return log_sum_exp(t);
}

// One observation on tables with pair sections: bt_locate_pair for every
// hypothesis and bt_pair_posterior, as the generator's estimate below.
void two_booms_library(const Loaded& L, const LocateRequest& q, LocateResult& r) {
  const int nb = static_cast<int>(L.t[0].boom_count);
  try {
    LibraryPairs lp =
        library_pairs(L, q.before, q.after[0], locate_options(q, r),
                      pair_hypotheses(nb, false, q.pair_i, q.pair_j), &r.single, q.prior_two_boom);
    r.pairs = std::move(lp.pairs);
    r.two_boom_probability = lp.two_boom_probability;
  } catch (const InputError& e) {
    fail(e.what());
  }
  r.two_boom_run = true;
  r.two_boom_source = "library (pair sections of the tables)";
}

// A sequence on tables with pair sections: the generator's search on the
// library's tilts (bt_pair_tilt, the single-break curves).
void two_booms_tables(const Loaded& L, const LocateRequest& q, LocateResult& r) {
  const int nb = static_cast<int>(L.t[0].boom_count);
  r.pairs = locate_pairs(L, observation(q), two_boom_options(q, r),
                         pair_hypotheses(nb, true, q.pair_i, q.pair_j));
  r.two_boom_run = true;
  r.two_boom_source = "library tilts (bt_pair_tilt; the generator's search for a sequence)";
}

void two_booms(const Spacecraft& sc, const LocateRequest& q, LocateResult& r) {
  const int nb = static_cast<int>(sc.booms.size());
  r.pairs = locate_pairs(sc, observation(q), two_boom_options(q, r),
                         pair_hypotheses(nb, r.sequence, q.pair_i, q.pair_j));
  r.two_boom_run = true;
  r.two_boom_source = "full model";
  if (r.sequence) return;
  std::vector<double> le;  // two booms against no break / one boom, with the prior
  for (const auto& p : r.pairs) le.push_back(p.log_evidence);
  const double l2 =
      std::log(q.prior_two_boom) + log_sum_exp(le) - std::log(static_cast<double>(le.size()));
  const double l1 =
      std::log(1 - q.prior_two_boom) + log_single_evidence(r.single, q.prior_no_break);
  r.two_boom_probability = 1 / (1 + std::exp(l1 - l2));
}

}  // namespace

LocateResult run_locate(const Loaded& L, const Spacecraft* sc, const LocateRequest& q) {
  check_request(q);
  LocateResult r;
  r.req = q;
  r.tool_version = kGeneratorVersion;
  r.library_version = BT_VERSION_STRING;
  r.spacecraft_name = L.t[0].spacecraft_name;
  r.spacecraft_hash = L.t[0].spacecraft_hash;
  r.table_files = L.files;
  for (const auto& t : L.t) r.table_fuels.push_back(t.fuel_fraction);
  if (sc)
    require_spacecraft(
        L, *sc, q.spacecraft_file.empty() ? "the shipped default" : q.spacecraft_file, "locate");
  choose_fuel(L, q, r);
  r.model_sigma_rad = q.model_sigma_rad >= 0 ? q.model_sigma_rad : budget_sigma(L);
  r.sequence = q.after.size() == 2;
  single_boom(L, q, r);
  const bool asked = q.two_boom || q.pair_i >= 0 || r.sequence;
  const bool unexplained = r.status == BT_E_NO_FIT || !r.consistent;
  if (asked || unexplained) {
    r.two_boom_reason = r.sequence ? "a sequence of two observations"
                        : asked    ? "asked for"
                        : r.status == BT_E_NO_FIT
                            ? "no single-boom hypothesis fits the shift"
                            : "the most probable boom does not explain the shift";
    // Tables with pair sections: the library (a sequence: the generator's
    // search on the library's tilts); tables without them: the full model.
    const bool carry = tables_carry_pairs(L);
    if (carry && !r.sequence)
      two_booms_library(L, q, r);
    else if (carry)
      two_booms_tables(L, q, r);
    else if (sc)
      two_booms(*sc, q, r);
    else if (asked)
      fail(
          "tables without pair grids: the two-boom estimate needs the full model: pass "
          "--spacecraft with the file the tables were made from");
    else
      r.warnings.push_back(r.two_boom_reason +
                           "; the two-boom estimate needs --spacecraft (the tables' own file) "
                           "for tables without pair grids");
  }
  return r;
}

}  // namespace boomtab
