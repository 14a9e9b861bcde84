#include "diagnose/obs.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "io/files.hpp"

namespace boomtab::diag {

namespace {

// A field of a CSV line and the 1-based column (character) where it starts.
struct Field {
  std::string text;
  int col = 1;
};

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r';
}

std::vector<Field> split(const std::string& line) {
  std::vector<Field> out;
  size_t start = 0;
  for (;;) {
    const size_t comma = line.find(',', start);
    const size_t end = comma == std::string::npos ? line.size() : comma;
    size_t a = start, b = end;
    while (a < b && is_space(line[a])) ++a;
    while (b > a && is_space(line[b - 1])) --b;
    out.push_back({line.substr(a, b - a), int(a) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && is_space(s[a])) ++a;
  while (b > a && is_space(s[b - 1])) --b;
  return s.substr(a, b - a);
}

bool valid_utf8(const std::string& s) {
  for (size_t i = 0; i < s.size();) {
    const unsigned char c = s[i];
    const int n = c < 0x80 ? 0 : (c >> 5) == 6 ? 1 : (c >> 4) == 14 ? 2 : (c >> 3) == 30 ? 3 : -1;
    if (n < 0 || i + n >= s.size()) return false;  // a lead byte without its continuation
    for (int k = 1; k <= n; ++k)
      if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return false;
    i += n + 1;
  }
  return true;
}

// A row-level rule violation at a column of the line; collected, then
// reported or skipped.
struct RowError {
  std::string msg;
  int col = 0;  // 0: the row as a whole
};

enum class Num { Ok, NotNumber, Overflow };

// strtod over the whole text. Subnormal numbers (1e-310) are numbers, and
// so is an underflow to zero; only an overflow to infinity is out of range.
Num parse_double(const std::string& s, double* v) {
  if (s.empty() || is_space(s[0])) return Num::NotNumber;
  errno = 0;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return Num::NotNumber;
  if (errno == ERANGE && std::isinf(*v)) return Num::Overflow;
  return Num::Ok;
}

double number(const Field& f, const std::string& name) {
  const std::string where = "column " + name + ": ";
  if (f.text.empty()) throw RowError{where + "empty field", f.col};
  double v = 0;
  const Num r = parse_double(f.text, &v);
  if (r == Num::NotNumber) throw RowError{where + "\"" + f.text + "\" is not a number", f.col};
  if (r == Num::Overflow)
    throw RowError{where + "\"" + f.text + "\" is out of the range of a double", f.col};
  if (!std::isfinite(v)) throw RowError{where + "value must be finite (got " + f.text + ")", f.col};
  return v;
}

// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
long days_from_civil(long y, unsigned m, unsigned d) {
  y -= m <= 2;
  const long era = (y >= 0 ? y : y - 399) / 400;
  const unsigned yoe = unsigned(y - era * 400);
  const unsigned doy = (153 * (m > 2 ? m - 3 : m + 9) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + long(doe) - 719468;
}

// Reads `n` digits at s[i]; false if they are not all digits.
bool digits(const std::string& s, size_t i, int n, int* out) {
  if (i + n > s.size()) return false;
  int v = 0;
  for (int k = 0; k < n; ++k) {
    const char c = s[i + k];
    if (c < '0' || c > '9') return false;
    v = 10 * v + (c - '0');
  }
  *out = v;
  return true;
}

// YYYY-MM-DD[(T| )hh:mm[:ss[.fff]]][Z|(+|-)hh:mm]
bool parse_iso(const std::string& s, double* t) {
  int y, mo, d, h = 0, mi = 0, sec = 0;
  if (!digits(s, 0, 4, &y) || s.size() < 10 || s[4] != '-' || !digits(s, 5, 2, &mo) ||
      s[7] != '-' || !digits(s, 8, 2, &d))
    return false;
  static const int mdays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  if (mo < 1 || mo > 12 || d < 1 || d > mdays[mo - 1]) return false;
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (mo == 2 && d == 29 && !leap) return false;
  size_t i = 10;
  double frac = 0;
  if (i < s.size() && (s[i] == 'T' || s[i] == ' ')) {
    if (!digits(s, i + 1, 2, &h) || i + 3 >= s.size() || s[i + 3] != ':' ||
        !digits(s, i + 4, 2, &mi))
      return false;
    i += 6;
    if (i < s.size() && s[i] == ':') {
      if (!digits(s, i + 1, 2, &sec)) return false;
      i += 3;
      if (i < s.size() && s[i] == '.') {
        size_t j = i + 1;
        double scale = 0.1;
        while (j < s.size() && s[j] >= '0' && s[j] <= '9')
          frac += (s[j++] - '0') * scale, scale /= 10;
        if (j == i + 1) return false;
        i = j;
      }
    }
    if (h > 23 || mi > 59 || sec > 60) return false;
  }
  long offset = 0;
  if (i < s.size() && s[i] == 'Z') {
    ++i;
  } else if (i < s.size() && (s[i] == '+' || s[i] == '-')) {
    int oh, om;
    if (!digits(s, i + 1, 2, &oh) || i + 3 >= s.size() || s[i + 3] != ':' ||
        !digits(s, i + 4, 2, &om) || oh > 23 || om > 59)
      return false;
    offset = (s[i] == '+' ? 1 : -1) * (oh * 3600L + om * 60L);
    i += 6;
  }
  if (i != s.size()) return false;
  *t = double(days_from_civil(y, mo, d)) * 86400.0 + h * 3600.0 + mi * 60.0 + sec + frac -
       double(offset);
  return true;
}

// The columns of a file, by field index.
struct Header {
  std::map<std::string, size_t> col;
  size_t n_fields = 0;
  size_t at(const std::string& name) const { return col.at(name); }
  bool has(const std::string& name) const { return col.count(name) != 0; }
};

bool known_column(const std::string& h, bool require_mpa) {
  if (h == "id" || h == "fuel_fraction" || h == "undeployed" || h == "spin_rate_rpm" ||
      h == "time" || h.rfind("x-", 0) == 0)
    return true;
  return require_mpa && (h == "mpa_x" || h == "mpa_y" || h == "mpa_z" || h == "sigma_deg");
}

// "f<k>": a boom column; throws when k is not a boom of the spacecraft.
bool boom_column(const std::string& h, size_t n_booms, const std::string& where) {
  if (h.size() < 2 || h[0] != 'f' || h.find_first_not_of("0123456789", 1) != std::string::npos)
    return false;
  const std::string digits_part = h.substr(1);
  const bool fits = digits_part.size() <= 9;  // no overflow in the conversion below
  const long k = fits ? std::strtol(digits_part.c_str(), nullptr, 10) : 0;
  if (!fits || k < 1 || k > long(n_booms))
    throw InputError(where + "header: column \"" + h + "\" but the spacecraft has " +
                     std::to_string(n_booms) + " booms (boom count mismatch)");
  return true;
}

Header parse_header(const std::vector<Field>& fields, const std::string& where, size_t n_booms,
                    const ReadOptions& opt) {
  Header hd;
  hd.n_fields = fields.size();
  for (size_t i = 0; i < fields.size(); ++i) {
    const std::string& h = fields[i].text;
    if (h.empty())
      throw InputError(where + "header: column " + std::to_string(i + 1) + " has no name");
    if (!valid_utf8(h)) throw InputError(where + "header: a column name is not valid UTF-8");
    if (hd.has(h)) throw InputError(where + "header: duplicate column \"" + h + "\"");
    hd.col[h] = i;
    if (!known_column(h, opt.require_mpa) && !boom_column(h, n_booms, where))
      throw InputError(
          where + "header: unknown column \"" + h + "\"" +
          (opt.require_mpa ? "" : " (a state file has no mpa_* or sigma_deg columns)"));
  }
  std::vector<std::string> required{"id", "fuel_fraction"};
  for (size_t k = 1; k <= n_booms; ++k) required.push_back("f" + std::to_string(k));
  if (opt.require_mpa)
    for (const char* c : {"mpa_x", "mpa_y", "mpa_z", "sigma_deg"}) required.push_back(c);
  for (const auto& r : required)
    if (!hd.has(r)) {
      const bool boom = r[0] == 'f' && r != "fuel_fraction";
      throw InputError(
          where + "header: required column \"" + r + "\" is missing" +
          (boom ? " (boom count mismatch: the spacecraft has " + std::to_string(n_booms) + " booms)"
                : ""));
    }
  return hd;
}

void parse_state(const std::vector<Field>& f, const Header& hd, size_t n_booms, ObsRow& r) {
  r.state.fuel = number(f[hd.at("fuel_fraction")], "fuel_fraction");
  if (!(r.state.fuel >= 0 && r.state.fuel <= 1))
    throw RowError{"column fuel_fraction: must be in [0, 1]", f[hd.at("fuel_fraction")].col};
  for (size_t k = 1; k <= n_booms; ++k) {
    const std::string c = "f" + std::to_string(k);
    const double v = number(f[hd.at(c)], c);
    if (!(v >= 0 && v <= 1))
      throw RowError{"column " + c + ": boom fraction must be in [0, 1]", f[hd.at(c)].col};
    r.state.f.push_back(v);
  }
  if (!hd.has("undeployed")) return;
  const Field& u = f[hd.at("undeployed")];
  std::istringstream us(u.text);
  std::string tok;
  std::set<int> seen;
  while (us >> tok) {
    double v = 0;
    if (parse_double(tok, &v) != Num::Ok || v != std::floor(v) || v < 1 || v > double(n_booms))
      throw RowError{
          "column undeployed: \"" + tok + "\" is not a boom index 1.." + std::to_string(n_booms),
          u.col};
    if (!seen.insert(int(v)).second)
      throw RowError{"column undeployed: boom " + tok + " listed twice", u.col};
    r.state.undeployed.push_back(int(v) - 1);
  }
}

void parse_mpa(const std::vector<Field>& f, const Header& hd, ObsRow& r) {
  Vector3d m(number(f[hd.at("mpa_x")], "mpa_x"), number(f[hd.at("mpa_y")], "mpa_y"),
             number(f[hd.at("mpa_z")], "mpa_z"));
  const double n = m.norm();
  if (!(std::fabs(n - 1) <= 1e-6)) {
    char b[96];
    std::snprintf(b, sizeof b, "mpa is not a unit vector (|mpa| = %.9g, tolerance 1e-6)", n);
    throw RowError{b, f[hd.at("mpa_x")].col};
  }
  r.mpa = m / n;
  r.sigma_deg = number(f[hd.at("sigma_deg")], "sigma_deg");
  if (!(r.sigma_deg > 0))
    throw RowError{"column sigma_deg: must be > 0", f[hd.at("sigma_deg")].col};
}

// State across rows: ids seen, the last time tag, the kind of time tags.
struct Running {
  std::map<std::string, int> id_line;
  int last_timed = -1;  // index of the last kept row with a time tag
  int time_kind = 0;    // 0 none yet, 1 numbers, 2 ISO 8601
};

void parse_time(const Field& f, ObsSet& set, Running& run, ObsRow& r) {
  r.time = f.text;
  if (r.time.empty()) return;
  bool iso = false;
  if (!parse_time_tag(r.time, &r.t, &iso))
    throw RowError{"column time: \"" + r.time + "\" is neither a number nor ISO 8601", f.col};
  const int kind = iso ? 2 : 1;
  if (run.time_kind != 0 && kind != run.time_kind)
    throw RowError{"column time: \"" + r.time + "\" mixes " + (iso ? "ISO 8601" : "numbers") +
                       " with the " + (iso ? "numbers" : "ISO 8601 tags") + " of earlier rows",
                   f.col};
  if (run.last_timed >= 0) {
    const ObsRow& prev = set.rows[run.last_timed];
    if (r.t < prev.t)
      throw RowError{"column time: \"" + r.time + "\" is earlier than \"" + prev.time +
                         "\" on line " + std::to_string(prev.line) + " (time must be monotone)",
                     f.col};
  }
  run.time_kind = kind;
}

ObsRow parse_row(const std::vector<Field>& f, const Header& hd, int lineno, size_t n_booms,
                 const ReadOptions& opt, ObsSet& set, Running& run) {
  if (f.size() != hd.n_fields)
    throw RowError{std::to_string(f.size()) + " fields, the header has " +
                   std::to_string(hd.n_fields)};
  ObsRow r;
  r.line = lineno;
  const Field& id = f[hd.at("id")];
  r.id = id.text;
  if (r.id.empty()) throw RowError{"column id: empty field", id.col};
  if (!valid_utf8(r.id)) throw RowError{"column id: not valid UTF-8", id.col};
  parse_state(f, hd, n_booms, r);
  if (opt.require_mpa) parse_mpa(f, hd, r);
  if (hd.has("spin_rate_rpm") && !f[hd.at("spin_rate_rpm")].text.empty()) {
    r.spin_rate_rpm = number(f[hd.at("spin_rate_rpm")], "spin_rate_rpm");
    if (!(r.spin_rate_rpm >= 0))
      throw RowError{"column spin_rate_rpm: must be >= 0", f[hd.at("spin_rate_rpm")].col};
    r.has_spin = true;
  }
  if (hd.has("time")) parse_time(f[hd.at("time")], set, run, r);
  const auto it = run.id_line.find(r.id);
  if (it != run.id_line.end())
    throw RowError{
        "duplicate id \"" + r.id + "\" (first on line " + std::to_string(it->second) + ")", id.col};
  return r;
}

// "# spacecraft_hash: 0x..." declares the spacecraft; other comments are skipped.
void read_comment(const std::string& line, const std::string& where, int lineno,
                  const ReadOptions& opt, ObsSet& set) {
  const std::string body = trim(line.substr(1));
  const std::string key = "spacecraft_hash:";
  if (body.rfind(key, 0) != 0) return;
  const std::string v = trim(body.substr(key.size()));
  const bool hex = v.size() > 2 && v.size() <= 18 && v[0] == '0' && (v[1] == 'x' || v[1] == 'X') &&
                   v.find_first_not_of("0123456789abcdefABCDEF", 2) == std::string::npos;
  if (!hex)
    throw InputError(where + "spacecraft_hash: \"" + v +
                     "\" is not 0x followed by 1 to 16 hexadecimal digits");
  if (set.declares_hash)
    throw InputError(where + "spacecraft_hash declared a second time (first on line " +
                     std::to_string(set.hash_line) + ")");
  set.declares_hash = true;
  set.declared_hash = std::strtoull(v.c_str() + 2, nullptr, 16);
  set.hash_line = lineno;
  if (opt.check_hash && set.declared_hash != opt.expect_hash)
    throw InputError(where + "spacecraft_hash " + hex_hash(set.declared_hash) +
                     ": these observations belong to another spacecraft than the one used (" +
                     (opt.expect_name.empty() ? std::string("hash ") : opt.expect_name + ", ") +
                     hex_hash(opt.expect_hash) + ")");
}

std::string bad_rows_message(const std::vector<std::string>& errors) {
  std::string m = std::to_string(errors.size()) + " bad row(s) (use --skip-bad-rows to drop them):";
  for (size_t i = 0; i < errors.size() && i < 20; ++i) m += "\n  " + errors[i];
  if (errors.size() > 20) m += "\n  ...";
  return m;
}

}  // namespace

bool parse_time_tag(const std::string& s, double* t, bool* iso) {
  if (parse_double(s, t) == Num::Ok && std::isfinite(*t)) {
    *iso = false;
    return true;
  }
  *iso = true;
  return parse_iso(s, t);
}

std::string hex_hash(uint64_t hash) {
  char b[24];
  std::snprintf(b, sizeof b, "0x%016llx", static_cast<unsigned long long>(hash));
  return b;
}

std::string hash_comment(uint64_t hash) {
  return "spacecraft_hash: " + hex_hash(hash);
}

ObsSet read_obs_text(const std::string& text_in, const std::string& source, size_t n_booms,
                     const ReadOptions& opt) {
  // A UTF-8 byte-order mark (written by some spreadsheet exports) is not data.
  const bool bom = text_in.rfind("\xEF\xBB\xBF", 0) == 0;
  std::istringstream in(bom ? text_in.substr(3) : text_in);
  ObsSet set;
  set.source = source;
  Header hd;
  bool have_header = false;
  std::vector<std::string> errors;
  Running run;
  std::string raw;
  for (int lineno = 1; std::getline(in, raw); ++lineno) {
    const std::string where = source + ":" + std::to_string(lineno) + ": ";
    const std::string line = trim(raw);
    if (line.empty()) continue;
    if (line[0] == '#') {
      read_comment(line, where, lineno, opt, set);
      continue;
    }
    const std::vector<Field> fields = split(raw);
    if (!have_header) {
      hd = parse_header(fields, where, n_booms, opt);
      have_header = true;
      set.has_time = hd.has("time");
      set.has_spin = hd.has("spin_rate_rpm");
      set.has_undeployed = hd.has("undeployed");
      continue;
    }
    try {
      ObsRow r = parse_row(fields, hd, lineno, n_booms, opt, set, run);
      run.id_line[r.id] = lineno;
      set.rows.push_back(std::move(r));
      if (!set.rows.back().time.empty()) run.last_timed = int(set.rows.size()) - 1;
    } catch (const RowError& e) {
      const std::string msg = source + ":" + std::to_string(lineno) + ":" +
                              (e.col > 0 ? std::to_string(e.col) + ":" : "") + " " + e.msg;
      (opt.skip_bad_rows ? set.dropped : errors).push_back(msg);
    }
  }
  set.time_iso = run.time_kind == 2;
  if (!have_header) throw InputError(source + ": no header line (formats README sec. 4)");
  if (!errors.empty()) throw InputError(bad_rows_message(errors));
  if (set.rows.empty()) throw InputError(source + ": no valid observation rows");
  return set;
}

ObsSet read_obs_file(const std::string& path, size_t n_booms, const ReadOptions& opt) {
  std::string text;
  try {
    text = io::read_file(path, kMaxObsBytes, "observation file");
  } catch (const io::FileError& e) {
    throw InputError(e.what());
  }
  return read_obs_text(text, path, n_booms, opt);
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
