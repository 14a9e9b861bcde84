#include "attitude/att_file.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <string_view>

#include "attitude/iso_time.hpp"
#include "io/files.hpp"
#include "model/spacecraft.hpp"

namespace boomtab::att {

namespace {

constexpr std::uint64_t kMaxFileBytes = 4ull << 30;  // 4 GiB: ~40 million rows

struct RowError {
  std::string msg;
};

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// Splits on ',' into `out` (reused between rows).
void split(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  size_t a = 0;
  for (size_t i = 0; i <= line.size(); ++i) {
    if (i == line.size() || line[i] == ',') {
      out.push_back(trim(line.substr(a, i - a)));
      a = i + 1;
    }
  }
}

bool to_double(std::string_view f, double* v) {
  if (!f.empty() && f.front() == '+') f.remove_prefix(1);
  if (f.empty()) return false;
  const auto r = std::from_chars(f.data(), f.data() + f.size(), *v);
  return r.ec == std::errc() && r.ptr == f.data() + f.size();
}

// A required finite number.
double number(std::string_view f, const char* col) {
  double v = 0;
  if (f.empty()) throw RowError{std::string("column ") + col + ": empty field"};
  if (!to_double(f, &v))
    throw RowError{std::string("column ") + col + ": \"" + std::string(f) + "\" is not a number"};
  if (!std::isfinite(v))
    throw RowError{std::string("column ") + col + ": value must be finite (got " + std::string(f) +
                   ")"};
  return v;
}

// An optional finite number: NaN when the field is empty.
double optional_number(std::string_view f, const char* col) {
  return f.empty() ? NAN : number(f, col);
}

enum Col { kTime, kQw, kQx, kQy, kQz, kSigma, kWx, kWy, kWz, kFuel, kNCols };
const char* const kColName[kNCols] = {"time",         "q_w", "q_x", "q_y", "q_z",
                                      "sigma_arcsec", "w_x", "w_y", "w_z", "fuel_fraction"};

struct Header {
  int idx[kNCols];
  size_t n_fields = 0;
};

Header parse_header(std::string_view line, const std::string& where) {
  Header h;
  for (int& i : h.idx) i = -1;
  std::vector<std::string_view> f;
  split(line, f);
  h.n_fields = f.size();
  for (size_t i = 0; i < f.size(); ++i) {
    const std::string name(f[i]);
    if (name.empty())
      throw InputError(where + "header: column " + std::to_string(i + 1) + " has no name");
    if (name.rfind("x-", 0) == 0) continue;  // kept and ignored
    int c = -1;
    for (int k = 0; k < kNCols; ++k)
      if (name == kColName[k]) c = k;
    if (c < 0)
      throw InputError(where + "header: unknown column \"" + name +
                       "\" (boomtab.att/1 has time, q_w, q_x, q_y, q_z, sigma_arcsec, w_x, w_y, "
                       "w_z, fuel_fraction; prefix a private column with x-)");
    if (h.idx[c] >= 0) throw InputError(where + "header: duplicate column \"" + name + "\"");
    h.idx[c] = static_cast<int>(i);
  }
  for (int k = kTime; k <= kQz; ++k)
    if (h.idx[k] < 0)
      throw InputError(where + "header: required column \"" + kColName[k] + "\" is missing");
  const int nw = (h.idx[kWx] >= 0) + (h.idx[kWy] >= 0) + (h.idx[kWz] >= 0);
  if (nw != 0 && nw != 3)
    throw InputError(where + "header: the gyro columns come as a set: w_x, w_y and w_z");
  return h;
}

struct Reader {
  Reader(const std::string& s, const AttReadOptions& o) : source(s), opt(o) {}
  const std::string& source;
  const AttReadOptions& opt;
  AttData d;
  Header h{};
  bool have_header = false, time_kind_known = false;
  double last_t_abs = 0;
  int last_line = 0;
  Eigen::Quaterniond last_q = Eigen::Quaterniond::Identity();
  std::vector<std::string_view> f;
  std::vector<std::string> errors;

  std::string where(int line) const { return source + ":" + std::to_string(line) + ": "; }

  double parse_time(std::string_view tf) {
    if (tf.empty()) throw RowError{"column time: empty field"};
    const bool iso = looks_like_iso8601(std::string(tf));
    if (!time_kind_known) {
      d.iso_time = iso;
      time_kind_known = true;
    } else if (iso != d.iso_time) {
      throw RowError{std::string("column time: \"") + std::string(tf) + "\" is " +
                     (iso ? "an ISO 8601 time" : "not an ISO 8601 time") +
                     " but the file's first sample " + (d.iso_time ? "is" : "is not") +
                     " (one kind of time tag per file)"};
    }
    if (!iso) return number(tf, "time");
    double s = 0;
    std::string why;
    if (!parse_iso8601(std::string(tf), &s, &why)) throw RowError{"column time: " + why};
    return s;
  }

  void row(int lineno) {
    if (f.size() != h.n_fields)
      throw RowError{std::to_string(f.size()) + " fields, the header has " +
                     std::to_string(h.n_fields)};
    const double t_abs = parse_time(f[h.idx[kTime]]);
    Eigen::Quaterniond q(number(f[h.idx[kQw]], "q_w"), number(f[h.idx[kQx]], "q_x"),
                         number(f[h.idx[kQy]], "q_y"), number(f[h.idx[kQz]], "q_z"));
    const double nq = q.norm();
    if (!(std::abs(nq - 1) <= 1e-6)) {
      char b[96];
      std::snprintf(b, sizeof b, "quaternion norm %.9g is not within 1e-6 of 1", nq);
      throw RowError{b};
    }
    double sig = NAN, fuel = NAN;
    Eigen::Vector3d w = Eigen::Vector3d::Constant(NAN);
    if (h.idx[kSigma] >= 0) {
      sig = optional_number(f[h.idx[kSigma]], "sigma_arcsec");
      if (!std::isnan(sig) && !(sig > 0)) throw RowError{"column sigma_arcsec: must be > 0"};
    }
    if (h.idx[kWx] >= 0) {
      const int e = f[h.idx[kWx]].empty() + f[h.idx[kWy]].empty() + f[h.idx[kWz]].empty();
      if (e != 0 && e != 3)
        throw RowError{"columns w_x, w_y, w_z: give all three rates or leave all three empty"};
      if (e == 0)
        w = Eigen::Vector3d(number(f[h.idx[kWx]], "w_x"), number(f[h.idx[kWy]], "w_y"),
                            number(f[h.idx[kWz]], "w_z"));
    }
    if (h.idx[kFuel] >= 0) {
      fuel = optional_number(f[h.idx[kFuel]], "fuel_fraction");
      if (!std::isnan(fuel) && !(fuel >= 0 && fuel <= 1))
        throw RowError{"column fuel_fraction: must be in [0, 1]"};
    }
    if (!d.t.empty() && !(t_abs > last_t_abs)) {
      char b[160];
      std::snprintf(b, sizeof b,
                    "column time: %.9g s is not after the previous sample's (line %d, %.9g s): "
                    "time must be strictly increasing",
                    t_abs - d.epoch, last_line, last_t_abs - d.epoch);
      throw RowError{b};
    }
    if (d.t.empty()) d.epoch = t_abs;
    if (std::abs(nq - 1) > 1e-12) ++d.normalised;
    q.coeffs() /= nq;
    if (!d.t.empty() && q.dot(last_q) < 0) ++d.sign_flips;
    d.t.push_back(t_abs - d.epoch);
    d.q.push_back(q);
    d.line.push_back(lineno);
    if (h.idx[kSigma] >= 0) d.sigma_arcsec.push_back(sig);
    if (h.idx[kWx] >= 0) d.w.push_back(w);
    if (h.idx[kFuel] >= 0) d.fuel.push_back(fuel);
    last_t_abs = t_abs;
    last_line = lineno;
    last_q = q;
  }

  void run(const std::string& text) {
    d.source = source;
    size_t pos = 0;
    int lineno = 0;
    while (pos < text.size()) {
      size_t end = text.find('\n', pos);
      if (end == std::string::npos) end = text.size();
      const std::string_view line = trim(std::string_view(text).substr(pos, end - pos));
      pos = end + 1;
      ++lineno;
      if (line.empty() || line.front() == '#') continue;
      if (!have_header) {
        h = parse_header(line, where(lineno));
        d.has_sigma = h.idx[kSigma] >= 0;
        d.has_gyro = h.idx[kWx] >= 0;
        d.has_fuel = h.idx[kFuel] >= 0;
        have_header = true;
        continue;
      }
      split(line, f);
      try {
        row(lineno);
      } catch (const RowError& e) {
        (opt.skip_bad_rows ? d.dropped : errors).push_back(where(lineno) + e.msg);
      }
    }
  }
};

}  // namespace

AttData read_att_text(const std::string& text, const std::string& source,
                      const AttReadOptions& opt) {
  Reader r{source, opt};
  r.run(text);
  if (!r.have_header) throw InputError(source + ": no header line (formats README sec. 7)");
  if (!r.errors.empty()) {
    std::string m = source + ": " + std::to_string(r.errors.size()) +
                    " bad row(s) (use --skip-bad-rows to drop them):";
    for (size_t i = 0; i < r.errors.size() && i < 20; ++i) m += "\n  " + r.errors[i];
    if (r.errors.size() > 20) m += "\n  ... (" + std::to_string(r.errors.size() - 20) + " more)";
    throw InputError(m);
  }
  if (r.d.size() < opt.min_rows)
    throw InputError(source + ": " + std::to_string(r.d.size()) + " valid sample(s); at least " +
                     std::to_string(opt.min_rows) + " are needed");
  // A column whose every field is empty carries nothing.
  auto all_nan = [](const std::vector<double>& v) {
    for (double x : v)
      if (!std::isnan(x)) return false;
    return true;
  };
  if (r.d.has_sigma && all_nan(r.d.sigma_arcsec)) r.d.has_sigma = false;
  if (r.d.has_fuel && all_nan(r.d.fuel)) r.d.has_fuel = false;
  if (r.d.has_gyro) {
    bool any = false;
    for (const auto& w : r.d.w) any = any || !std::isnan(w.x());
    r.d.has_gyro = any;
  }
  return std::move(r.d);
}

AttData read_att_file(const std::string& path, const AttReadOptions& opt) {
  std::string text;
  try {
    text = io::read_file(path, kMaxFileBytes, "attitude telemetry");
  } catch (const io::FileError& e) {
    throw InputError(e.what());
  }
  return read_att_text(text, path, opt);
}

std::string write_att_text(const std::vector<AttRow>& rows, const AttWriteOptions& opt) {
  std::string out;
  out.reserve(rows.size() * (opt.gyro ? 150 : 100) + 256);
  for (const auto& c : opt.comment) out += "# " + c + "\n";
  out += "time,q_w,q_x,q_y,q_z";
  if (opt.sigma) out += ",sigma_arcsec";
  if (opt.gyro) out += ",w_x,w_y,w_z";
  if (opt.fuel) out += ",fuel_fraction";
  out += "\n";
  char b[256];
  auto opt_num = [&](double v, const char* fmt) {
    if (std::isnan(v)) return std::string();
    std::snprintf(b, sizeof b, fmt, v);
    return std::string(b);
  };
  for (const auto& r : rows) {
    if (opt.iso_time)
      out += format_iso8601(opt.epoch + r.t);
    else
      out += opt_num(opt.epoch + r.t, "%.6f");
    std::snprintf(b, sizeof b, ",%.12f,%.12f,%.12f,%.12f", r.q.w(), r.q.x(), r.q.y(), r.q.z());
    out += b;
    if (opt.sigma) out += "," + opt_num(r.sigma_arcsec, "%.6g");
    if (opt.gyro)
      out += "," + opt_num(r.w.x(), "%.10e") + "," + opt_num(r.w.y(), "%.10e") + "," +
             opt_num(r.w.z(), "%.10e");
    if (opt.fuel) out += "," + opt_num(r.fuel, "%.6f");
    out += "\n";
  }
  return out;
}

}  // namespace boomtab::att
