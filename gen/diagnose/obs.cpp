#include "diagnose/obs.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace boomtab::diag {

namespace {

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string item;
  std::stringstream ss(line);
  while (std::getline(ss, item, ',')) out.push_back(trim(item));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

// A row-level rule violation; collected, then reported or skipped.
struct RowError {
  std::string msg;
};

double number(const std::string& field, const std::string& col) {
  if (field.empty()) throw RowError{"column " + col + ": empty field"};
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(field, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != field.size())
    throw RowError{"column " + col + ": \"" + field + "\" is not a number"};
  if (!std::isfinite(v))
    throw RowError{"column " + col + ": value must be finite (got " + field + ")"};
  return v;
}

bool parse_plain_number(const std::string& s, double* v) {
  size_t used = 0;
  try {
    *v = std::stod(s, &used);
  } catch (const std::exception&) {
    return false;
  }
  return used == s.size() && std::isfinite(*v);
}

}  // namespace

ObsSet read_obs_text(const std::string& text, const std::string& source, size_t n_booms,
                     const ReadOptions& opt) {
  ObsSet set;
  set.source = source;
  std::istringstream in(text);
  std::string raw;
  int lineno = 0;
  std::map<std::string, size_t> col;  // header name -> field index
  bool have_header = false;
  size_t n_fields = 0;
  std::vector<std::string> errors;
  std::map<std::string, int> id_line;
  int last_timed = -1;  // index of the last kept row with a time tag
  auto where = [&](int ln) { return source + ":" + std::to_string(ln) + ": "; };

  while (std::getline(in, raw)) {
    ++lineno;
    const std::string line = trim(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> fields = split(line);
    if (!have_header) {
      have_header = true;
      n_fields = fields.size();
      std::set<std::string> booms_seen;
      for (size_t i = 0; i < fields.size(); ++i) {
        const std::string& h = fields[i];
        if (h.empty())
          throw InputError(where(lineno) + "header: column " + std::to_string(i + 1) +
                           " has no name");
        if (col.count(h))
          throw InputError(where(lineno) + "header: duplicate column \"" + h + "\"");
        col[h] = i;
        bool known = h == "id" || h == "fuel_fraction" || h == "undeployed" ||
                     h == "spin_rate_rpm" || h == "time" || h.rfind("x-", 0) == 0;
        if (opt.require_mpa)
          known = known || h == "mpa_x" || h == "mpa_y" || h == "mpa_z" || h == "sigma_deg";
        if (h.size() > 1 && h[0] == 'f' &&
            h.find_first_not_of("0123456789", 1) == std::string::npos) {
          const long k = std::stol(h.substr(1));
          if (k < 1 || k > (long)n_booms)
            throw InputError(where(lineno) + "header: column \"" + h +
                             "\" but the spacecraft has " + std::to_string(n_booms) +
                             " booms (boom count mismatch)");
          known = true;
        }
        if (!known)
          throw InputError(
              where(lineno) + "header: unknown column \"" + h + "\"" +
              (opt.require_mpa ? "" : " (a state file has no mpa_* or sigma_deg columns)"));
      }
      std::vector<std::string> required{"id", "fuel_fraction"};
      for (size_t k = 1; k <= n_booms; ++k) required.push_back("f" + std::to_string(k));
      if (opt.require_mpa)
        for (const char* c : {"mpa_x", "mpa_y", "mpa_z", "sigma_deg"}) required.push_back(c);
      for (const auto& r : required)
        if (!col.count(r)) {
          const bool boom = r[0] == 'f' && r != "fuel_fraction";
          throw InputError(where(lineno) + "header: required column \"" + r + "\" is missing" +
                           (boom ? " (boom count mismatch: the spacecraft has " +
                                       std::to_string(n_booms) + " booms)"
                                 : ""));
        }
      set.has_time = col.count("time");
      set.has_spin = col.count("spin_rate_rpm");
      set.has_undeployed = col.count("undeployed");
      continue;
    }
    try {
      if (fields.size() != n_fields)
        throw RowError{std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(n_fields)};
      ObsRow r;
      r.line = lineno;
      r.id = fields[col["id"]];
      if (r.id.empty()) throw RowError{"column id: empty field"};
      r.state.fuel = number(fields[col["fuel_fraction"]], "fuel_fraction");
      if (!(r.state.fuel >= 0 && r.state.fuel <= 1))
        throw RowError{"column fuel_fraction: must be in [0, 1]"};
      for (size_t k = 1; k <= n_booms; ++k) {
        const std::string c = "f" + std::to_string(k);
        const double f = number(fields[col[c]], c);
        if (!(f >= 0 && f <= 1))
          throw RowError{"column " + c + ": boom fraction must be in [0, 1]"};
        r.state.f.push_back(f);
      }
      if (col.count("undeployed")) {
        std::istringstream us(fields[col["undeployed"]]);
        std::string tok;
        std::set<int> seen;
        while (us >> tok) {
          double v = 0;
          if (!parse_plain_number(tok, &v) || v != std::floor(v) || v < 1 || v > (double)n_booms)
            throw RowError{"column undeployed: \"" + tok + "\" is not a boom index 1.." +
                           std::to_string(n_booms)};
          if (!seen.insert((int)v).second)
            throw RowError{"column undeployed: boom " + tok + " listed twice"};
          r.state.undeployed.push_back((int)v - 1);
        }
      }
      if (opt.require_mpa) {
        Vector3d m(number(fields[col["mpa_x"]], "mpa_x"), number(fields[col["mpa_y"]], "mpa_y"),
                   number(fields[col["mpa_z"]], "mpa_z"));
        const double n = m.norm();
        if (!(std::fabs(n - 1) <= 1e-6)) {
          char b[96];
          std::snprintf(b, sizeof b, "mpa is not a unit vector (|mpa| = %.9g, tolerance 1e-6)", n);
          throw RowError{b};
        }
        r.mpa = m / n;
        r.sigma_deg = number(fields[col["sigma_deg"]], "sigma_deg");
        if (!(r.sigma_deg > 0)) throw RowError{"column sigma_deg: must be > 0"};
      }
      if (col.count("spin_rate_rpm") && !fields[col["spin_rate_rpm"]].empty()) {
        r.spin_rate_rpm = number(fields[col["spin_rate_rpm"]], "spin_rate_rpm");
        if (!(r.spin_rate_rpm >= 0)) throw RowError{"column spin_rate_rpm: must be >= 0"};
        r.has_spin = true;
      }
      if (col.count("time")) {
        r.time = fields[col["time"]];
        if (!r.time.empty() && last_timed >= 0) {
          // Numbers compare as numbers, ISO 8601 text compares as text.
          const ObsRow& prev = set.rows[last_timed];
          double a = 0, b = 0;
          const bool num = parse_plain_number(prev.time, &a) && parse_plain_number(r.time, &b);
          if (num ? b < a : r.time < prev.time)
            throw RowError{"column time: \"" + r.time + "\" is earlier than \"" + prev.time +
                           "\" on line " + std::to_string(prev.line) + " (time must be monotone)"};
        }
      }
      auto it = id_line.find(r.id);
      if (it != id_line.end())
        throw RowError{"duplicate id \"" + r.id + "\" (first on line " +
                       std::to_string(it->second) + ")"};
      id_line[r.id] = lineno;
      set.rows.push_back(r);
      if (!r.time.empty()) last_timed = (int)set.rows.size() - 1;
    } catch (const RowError& e) {
      const std::string msg = where(lineno) + e.msg;
      if (opt.skip_bad_rows)
        set.dropped.push_back(msg);
      else
        errors.push_back(msg);
    }
  }
  if (!have_header) throw InputError(source + ": no header line (formats README sec. 4)");
  if (!errors.empty()) {
    std::string m =
        std::to_string(errors.size()) + " bad row(s) (use --skip-bad-rows to drop them):";
    for (size_t i = 0; i < errors.size() && i < 20; ++i) m += "\n  " + errors[i];
    if (errors.size() > 20) m += "\n  ...";
    throw InputError(m);
  }
  if (set.rows.empty()) throw InputError(source + ": no valid observation rows");
  return set;
}

ObsSet read_obs_file(const std::string& path, size_t n_booms, const ReadOptions& opt) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open");
  std::stringstream ss;
  ss << f.rdbuf();
  return read_obs_text(ss.str(), path, n_booms, opt);
}

std::string write_obs_text(const std::vector<ObsRow>& rows, size_t n_booms,
                           const std::vector<std::string>& comment, bool with_mpa) {
  std::ostringstream os;
  for (const auto& c : comment) os << "# " << c << "\n";
  bool spin = false, time = false;
  for (const auto& r : rows) {
    spin = spin || r.has_spin;
    time = time || !r.time.empty();
  }
  os << "id,fuel_fraction";
  for (size_t k = 1; k <= n_booms; ++k) os << ",f" << k;
  os << ",undeployed";
  if (with_mpa) os << ",mpa_x,mpa_y,mpa_z,sigma_deg";
  if (spin) os << ",spin_rate_rpm";
  if (time) os << ",time";
  os << "\n";
  char b[64];
  auto num = [&](double v) {
    std::snprintf(b, sizeof b, "%.17g", v);
    return std::string(b);
  };
  for (const auto& r : rows) {
    os << r.id << "," << num(r.state.fuel);
    for (size_t k = 0; k < n_booms; ++k)
      os << "," << num(k < r.state.f.size() ? r.state.f[k] : 1.0);
    os << ",";
    for (size_t i = 0; i < r.state.undeployed.size(); ++i)
      os << (i ? " " : "") << r.state.undeployed[i] + 1;
    if (with_mpa)
      os << "," << num(r.mpa.x()) << "," << num(r.mpa.y()) << "," << num(r.mpa.z()) << ","
         << num(r.sigma_deg);
    if (spin) os << "," << (r.has_spin ? num(r.spin_rate_rpm) : "");
    if (time) os << "," << r.time;
    os << "\n";
  }
  return os.str();
}

}  // namespace boomtab::diag
