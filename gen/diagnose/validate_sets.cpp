#include "diagnose/validate_sets.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "diagnose/oov.hpp"
#include "diagnose/synth.hpp"
#include "io/files.hpp"

namespace boomtab::diag {

namespace {

// Amplitude cap, in effect scales, before rows are made more sensitive.
constexpr double kMaxAmp = 50;
constexpr double kSpanDays = 1000;  // the timeline of every generated set

bool is_broken(const ObsState& s) {
  for (double f : s.f)
    if (f < 1) return true;
  return false;
}

// Time tags on a mission timeline: 4 to 10 manoeuvres split the span into
// phases, the fuel falls from phase to phase (each phase holds one fill
// fraction of the set's band) and stays put within one, so time and fuel
// are tied as in flight but not the same axis. Spin rates of 2.5-3.5 rpm.
// Rows are put in time order.
void timeline(std::vector<ObsRow>& rows, double fuel_lo, double fuel_hi, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  const int phases = std::uniform_int_distribution<int>(4, 10)(rng);
  std::vector<double> level(phases);
  for (double& f : level) f = fuel_lo + (fuel_hi - fuel_lo) * U(rng);
  std::sort(level.rbegin(), level.rend());
  for (ObsRow& r : rows) {
    const int k = std::uniform_int_distribution<int>(0, phases - 1)(rng);
    r.state.fuel = level[k];
    r.t = std::round(kSpanDays * (k + U(rng)) / phases * 100) / 100;
    r.has_spin = true;
    r.spin_rate_rpm = 2.5 + U(rng);
  }
  std::stable_sort(rows.begin(), rows.end(),
                   [](const ObsRow& a, const ObsRow& b) { return a.t < b.t; });
  char b[32];
  for (size_t i = 0; i < rows.size(); ++i) {
    rows[i].id = "r" + std::to_string(i + 1);
    std::snprintf(b, sizeof b, "%.2f", rows[i].t);
    rows[i].time = b;
    rows[i].t = std::strtod(b, nullptr);  // exactly what the reader will see
  }
}

// A direction in parameter space (unit norm in units of the scales; shape
// parameters, scale 0, drawn in [0.3, 0.7]).
std::vector<double> direction(const std::vector<double>& scales, bool zero_sum,
                              std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, 1);
  std::uniform_real_distribution<double> U(0.3, 0.7);
  std::vector<double> v(scales.size());
  double mean = 0, nn = 0;
  for (size_t k = 0; k < v.size(); ++k) v[k] = scales[k] > 0 ? N(rng) : 0;
  for (double x : v) mean += x / v.size();
  if (zero_sum)
    for (double& x : v) x -= mean;
  for (double x : v) nn += x * x;
  for (size_t k = 0; k < v.size(); ++k) v[k] = scales[k] > 0 ? v[k] / std::sqrt(nn) : U(rng);
  return v;
}

// An intact row gets a broken boom (same fuel, time and spin).
bool break_a_row(const Spacecraft& sc, std::vector<ObsRow>& rows, std::mt19937_64& rng) {
  std::vector<size_t> intact;
  for (size_t i = 0; i < rows.size(); ++i)
    if (!is_broken(rows[i].state)) intact.push_back(i);
  if (intact.empty()) return false;
  ObsRow& r = rows[intact[std::uniform_int_distribution<size_t>(0, intact.size() - 1)(rng)]];
  StateDraw d;
  d.p_broken = 1;
  d.fuel_lo = d.fuel_hi = r.state.fuel;
  r.state = random_state(sc, d, rng);
  return true;
}

// Scales the amplitude a of make(a) to a gap chi2 of about `target` on the
// rows; a truth too weak on these rows (a boom effect on intact rows) gets
// a row broken and is tried again.
Truth calibrate_amplitude(const Spacecraft& sc, const std::function<Truth(double)>& make,
                          double target, std::vector<ObsRow>& rows, std::mt19937_64& rng) {
  for (int tries = 0; tries < 40; ++tries) {
    double a = 1;
    for (int it = 0; it < 5 && a <= kMaxAmp; ++it) {
      const double g = gap_chi2(sc, make(a), rows);
      if (!(g > 0)) {
        a = INFINITY;
        break;
      }
      a *= std::sqrt(target / g);
    }
    if (a <= kMaxAmp) return make(a);
    if (!break_a_row(sc, rows, rng)) break;
  }
  return make(kMaxAmp);
}

// A state with one boom cut inside one of its hardware parts.
ObsState hardware_cut_state(const Spacecraft& sc, const ObsState& base, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  ObsState s = base;
  s.f.assign(sc.booms.size(), 1.0);
  s.undeployed.clear();
  const int b = std::uniform_int_distribution<int>(0, int(sc.booms.size()) - 1)(rng);
  const BoomParts& bp = sc.booms[b].parts;
  std::vector<size_t> hw;
  for (size_t i = 0; i < bp.parts.size(); ++i)
    if (bp.parts[i].kind != PartKind::Rod) hw.push_back(i);
  if (hw.empty()) return s;
  const size_t p = hw[std::uniform_int_distribution<size_t>(0, hw.size() - 1)(rng)];
  s.f[b] = (bp.part_start(p) + bp.parts[p].length_m * (0.05 + 0.9 * U(rng))) / bp.length();
  return s;
}

bool sensitive(const Spacecraft& sc, const std::string& name, const ObsState& s) {
  for (size_t b = 0; b < s.f.size(); ++b) {
    if (!(s.f[b] < 1)) continue;
    if (name == "lumped_hardware") {
      const BoomParts& bp = sc.booms[b].parts;
      const std::string reg = bp.region_name(s.f[b] * bp.length());
      if (reg == "preamplifier" || reg == "sphere") return true;
    } else if (std::find(s.undeployed.begin(), s.undeployed.end(), int(b)) == s.undeployed.end()) {
      return true;
    }
  }
  return false;
}

// The lever of a parameter-free effect shrunk by c in (0, 1]:
// undeployed_on_spool: the missing length of every shortened boom;
// lumped_hardware: the distance of each hardware cut from its part's edge.
void shrink_lever(const Spacecraft& sc, const std::string& name, const std::vector<ObsRow>& base,
                  double c, std::vector<ObsRow>& rows) {
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t b = 0; b < rows[i].state.f.size(); ++b) {
      const double f = base[i].state.f[b];
      if (f >= 1) continue;
      const BoomParts& bp = sc.booms[b].parts;
      if (name == "undeployed_on_spool") {
        rows[i].state.f[b] = 1 - c * (1 - f);
        continue;
      }
      const double x = f * bp.length();
      for (size_t p = 0; p < bp.parts.size(); ++p) {
        const double s0 = bp.part_start(p), s1 = bp.part_start(p + 1);
        if (bp.parts[p].kind == PartKind::Rod || x < s0 || x >= s1) continue;
        const double edge = (x - s0 < s1 - x) ? s0 : s1;
        rows[i].state.f[b] = (edge + c * (x - edge)) / bp.length();
      }
    }
}

// Parameter-free effects have no amplitude: the rows are the knob. Rows are
// made sensitive until the gap exceeds the target, then the lever shrinks.
Truth calibrate_free(const Spacecraft& sc, const std::string& name, double target,
                     std::vector<ObsRow>& rows, std::mt19937_64& rng) {
  Truth t;
  t.vocab = {{name, {}}};
  for (int tries = 0; tries < 60 && gap_chi2(sc, t, rows) < target; ++tries) {
    size_t i = std::uniform_int_distribution<size_t>(0, rows.size() - 1)(rng);
    for (int k = 0; k < 20 && sensitive(sc, name, rows[i].state); ++k)
      i = std::uniform_int_distribution<size_t>(0, rows.size() - 1)(rng);
    if (name == "lumped_hardware") {
      rows[i].state = hardware_cut_state(sc, rows[i].state, rng);
    } else {
      StateDraw d;
      d.p_broken = 1;
      d.p_known_undeployed = 0;
      d.fuel_lo = d.fuel_hi = rows[i].state.fuel;
      rows[i].state = random_state(sc, d, rng);
    }
  }
  if (gap_chi2(sc, t, rows) > target) {
    const std::vector<ObsRow> base = rows;
    double lo = -8, hi = 0;  // log10 c
    for (int it = 0; it < 30; ++it) {
      const double mid = 0.5 * (lo + hi);
      shrink_lever(sc, name, base, std::pow(10, mid), rows);
      (gap_chi2(sc, t, rows) > target ? hi : lo) = mid;
    }
    shrink_lever(sc, name, base, std::pow(10, 0.5 * (lo + hi)), rows);
  }
  return t;
}

Truth calibrate_vocab(const Spacecraft& sc, const std::string& name, double target,
                      std::vector<ObsRow>& rows, std::mt19937_64& rng) {
  if (name == "none") return {};
  const std::vector<double> scales = effect_param_scales(name, sc);
  if (scales.empty()) return calibrate_free(sc, name, target, rows, rng);
  const std::vector<double> v = direction(scales, name == "fuel_asymmetry", rng);
  return calibrate_amplitude(
      sc,
      [&](double a) {
        Truth t;
        Effect e{name, {}};
        for (size_t k = 0; k < v.size(); ++k) e.params.push_back(a * v[k] * scales[k]);
        t.vocab = {e};
        return t;
      },
      target, rows, rng);
}

Truth calibrate_oov(const Spacecraft& sc, const std::string& name, double target,
                    std::vector<ObsRow>& rows, std::mt19937_64& rng) {
  const OovEffect& e = oov_effect(name);
  const std::vector<double> scales = oov_param_scales(e, sc);
  const std::vector<double> v = direction(scales, e.zero_sum, rng);
  const double t0 = rows.front().t, t1 = rows.back().t;
  return calibrate_amplitude(
      sc,
      [&](double a) {
        Truth t;
        t.oov = name;
        t.t0 = t0;
        t.t1 = t1;
        for (size_t k = 0; k < v.size(); ++k)
          t.oov_params.push_back(scales[k] > 0 ? a * v[k] * scales[k] : v[k]);
        return t;
      },
      target, rows, rng);
}

}  // namespace

std::string Truth::describe(const Spacecraft& sc) const {
  std::string s;
  for (const Effect& e : vocab) s += (s.empty() ? "" : "+") + diag::describe(e, sc);
  if (!oov.empty()) {
    std::ostringstream os;
    os.precision(4);
    const auto names = oov_param_names(oov_effect(oov), sc);
    os << "oov:" << oov << "(";
    for (size_t k = 0; k < names.size() && k < oov_params.size(); ++k)
      os << (k ? ", " : "") << names[k] << "=" << oov_params[k];
    os << ")";
    s += (s.empty() ? "" : "+") + os.str();
  }
  return s.empty() ? "none" : s;
}

Vector3d truth_mpa(const Spacecraft& sc, const Truth& t, const ObsRow& row) {
  if (!t.oov.empty()) return oov_effect(t.oov).predict(sc, row, t.oov_params, t.t0, t.t1);
  return predict_mpa(apply_effects(sc, t.vocab), row.state);
}

double gap_chi2(const Spacecraft& sc, const Truth& t, const std::vector<ObsRow>& rows,
                double sigma_deg) {
  const Applied nom = apply_effects(sc, {});
  const Applied voc = apply_effects(sc, t.vocab);
  const double s = sigma_deg * M_PI / 180;
  double c = 0;
  for (const auto& r : rows) {
    const Vector3d m = t.oov.empty() ? predict_mpa(voc, r.state) : truth_mpa(sc, t, r);
    c += tangent_residual(predict_mpa(nom, r.state), m).squaredNorm() / (s * s);
  }
  return c;
}

void synth_truth(const Spacecraft& sc, const Truth& t, std::vector<ObsRow>& rows, double noise_deg,
                 std::mt19937_64& rng) {
  std::normal_distribution<double> N(0, noise_deg * M_PI / 180);
  const Applied voc = apply_effects(sc, t.vocab);
  for (ObsRow& r : rows) {
    const Vector3d m = t.oov.empty() ? predict_mpa(voc, r.state) : truth_mpa(sc, t, r);
    const double a1 = N(rng), a2 = N(rng);
    r.mpa = tangent_offset(m, a1, a2);
    if (r.mpa.z() < 0) r.mpa = -r.mpa;
    r.sigma_deg = noise_deg;
  }
}

MadeSet make_set(const Spacecraft& sc, const SetSpec& spec) {
  MadeSet m;
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> U(0, 1);
  const int n = std::uniform_int_distribution<int>(20, 60)(rng);
  m.narrow = U(rng) < 0.5;
  m.broken_heavy = U(rng) < 0.5;
  StateDraw d;
  if (m.narrow) {
    const double c = 0.125 + 0.8 * U(rng);
    d.fuel_lo = c - 0.025;
    d.fuel_hi = c + 0.025;
  }
  d.p_broken = m.broken_heavy ? 0.7 : 0.15;
  d.p_tip_cut = 0.3;
  m.rows = random_rows(sc, n, d, rng);
  timeline(m.rows, d.fuel_lo, d.fuel_hi, rng);
  if (spec.kind == "oov") {
    m.truth = calibrate_oov(sc, spec.names[0], spec.targets[0], m.rows, rng);
  } else {
    // Parameter-free effects adjust the rows, so they go first.
    std::vector<size_t> order(spec.names.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return effect_param_names(spec.names[a], sc).size() <
             effect_param_names(spec.names[b], sc).size();
    });
    m.truth.vocab.resize(spec.names.size());
    for (size_t i : order)
      m.truth.vocab[i] =
          calibrate_vocab(sc, spec.names[i], spec.targets[i], m.rows, rng).vocab.at(0);
  }
  if (m.truth.oov.empty())
    for (const auto& e : m.truth.vocab)
      m.gap_each.push_back(gap_chi2(sc, Truth{{e}, "", {}, 0, 0}, m.rows));
  m.gap = gap_chi2(sc, m.truth, m.rows);
  synth_truth(sc, m.truth, m.rows, kSigmaDeg, rng);
  return m;
}

std::vector<ObsRow> further_rows(const Spacecraft& sc, const Truth& t, const PlanStep& rec,
                                 const std::vector<ObsRow>& existing, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  const double lo = std::floor(rec.fuel * 10) / 10;
  double t_last = 0;
  for (const auto& r : existing) t_last = std::max(t_last, r.t);
  std::vector<ObsRow> rows(rec.rows);
  for (int k = 0; k < rec.rows; ++k) {
    ObsRow& r = rows[k];
    r.id = "next" + std::to_string(existing.size() + k + 1);
    r.state = rec.probe;
    r.state.fuel = std::clamp(lo + 0.1 * U(rng), 0.0, 1.0);
    r.t = t_last + 1 + k;
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", r.t);
    r.time = b;
    r.has_spin = true;
    r.spin_rate_rpm = 2.5 + U(rng);
  }
  synth_truth(sc, t, rows, kSigmaDeg, rng);
  return rows;
}

std::string truth_json_text(const Spacecraft& sc, const Truth& t, double gap) {
  nlohmann::json eff = nlohmann::json::array();
  for (const Effect& e : t.vocab) {
    nlohmann::json p = nlohmann::json::object();
    const auto names = effect_param_names(e.name, sc);
    for (size_t k = 0; k < names.size(); ++k) p[names[k]] = e.params[k];
    eff.push_back({{"name", e.name}, {"params", p}});
  }
  nlohmann::json j{{"effects", eff}, {"noise_deg", kSigmaDeg}, {"gap_chi2", gap}};
  if (!t.oov.empty()) {
    nlohmann::json p = nlohmann::json::object();
    const auto names = oov_param_names(oov_effect(t.oov), sc);
    for (size_t k = 0; k < names.size(); ++k) p[names[k]] = t.oov_params[k];
    j["oov"] = {{"name", t.oov}, {"params", p}, {"t0", t.t0}, {"t1", t.t1}};
  }
  return j.dump(2) + "\n";
}

Truth read_truth(const Spacecraft& sc, const std::string& path) {
  std::string text;
  try {
    text = io::read_file(path, 1u << 20, "truth file");
  } catch (const io::FileError& e) {
    throw InputError(std::string(e.what()) + " (every set needs its truth to be scored)");
  }
  Truth t;
  try {
    const nlohmann::json j = nlohmann::json::parse(text);
    for (const auto& e : j.at("effects")) {
      Effect x{e.at("name").get<std::string>(), {}};
      if (x.name == "none") continue;
      for (const auto& pn : effect_param_names(x.name, sc))
        x.params.push_back(e.at("params").at(pn).get<double>());
      t.vocab.push_back(x);
    }
    if (j.contains("oov")) {
      const auto& o = j.at("oov");
      t.oov = o.at("name").get<std::string>();
      for (const auto& pn : oov_param_names(oov_effect(t.oov), sc))
        t.oov_params.push_back(o.at("params").at(pn).get<double>());
      t.t0 = o.at("t0").get<double>();
      t.t1 = o.at("t1").get<double>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not a truth file (" + e.what() + ")");
  }
  return t;
}

}  // namespace boomtab::diag
