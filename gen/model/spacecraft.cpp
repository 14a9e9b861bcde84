#include "model/spacecraft.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "io/files.hpp"
#include "io/text.hpp"

namespace boomtab {

using nlohmann::json;

double Spacecraft::fuel_capacity_kg() const {
  double c = 0;
  for (const Tank& t : tanks) c += t.capacity_kg;
  return c;
}

namespace {

// A JSON reader that knows where it is, so that every error names the file,
// the JSON path and the rule broken.
struct Reader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& path, const std::string& rule) const {
    throw InputError(source + ": " + path + ": " + rule);
  }

  void keys(const json& j, const std::string& path, const std::set<std::string>& allowed,
            const std::set<std::string>& required) const {
    if (!j.is_object()) fail(path, "must be an object");
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& k = it.key();
      if (k.rfind("x-", 0) == 0) continue;  // extension keys are kept and ignored
      if (!allowed.count(k))
        fail(path + "." + k, "unknown key (extension keys must begin with \"x-\")");
    }
    for (const std::string& k : required)
      if (!j.contains(k)) fail(path + "." + k, "required key is missing");
  }

  double number(const json& j, const std::string& path) const {
    if (!j.is_number()) fail(path, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "must be finite");
    return v;
  }
  double positive(const json& j, const std::string& path) const {
    const double v = number(j, path);
    if (!(v > 0)) fail(path, "must be > 0");
    return v;
  }
  double non_negative(const json& j, const std::string& path) const {
    const double v = number(j, path);
    if (v < 0) fail(path, "must be >= 0");
    return v;
  }
  Vector3d vec3(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 3) fail(path, "must be an array of 3 numbers");
    Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = number(j[i], path + "[" + std::to_string(i) + "]");
    return v;
  }
  Matrix3d mat3(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 3) fail(path, "must be a 3x3 array of numbers");
    Matrix3d m;
    for (int r = 0; r < 3; ++r) {
      const std::string pr = path + "[" + std::to_string(r) + "]";
      if (!j[r].is_array() || j[r].size() != 3) fail(pr, "must be an array of 3 numbers");
      for (int c = 0; c < 3; ++c) m(r, c) = number(j[r][c], pr + "[" + std::to_string(c) + "]");
    }
    return m;
  }
};

void check_inertia(const Reader& rd, const Matrix3d& J, const std::string& path) {
  const double scale = J.cwiseAbs().maxCoeff();
  if ((J - J.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(scale, 1.0))
    rd.fail(path, "must be symmetric");
  Eigen::SelfAdjointEigenSolver<Matrix3d> es(J);
  const Vector3d ev = es.eigenvalues();
  if (!(ev.minCoeff() > 0))
    rd.fail(path, "must be positive definite (smallest eigenvalue " +
                      std::to_string(ev.minCoeff()) + ")");
  // Triangle inequalities on the principal moments: each at most the sum of
  // the other two (a physical mass distribution cannot violate them).
  for (int i = 0; i < 3; ++i)
    if (ev[i] > ev[(i + 1) % 3] + ev[(i + 2) % 3] + 1e-12 * scale)
      rd.fail(path, "principal moments violate the triangle inequality");
}

Part read_part(const Reader& rd, const json& j, const std::string& path) {
  if (!j.is_object()) rd.fail(path, "must be an object");
  if (!j.contains("kind")) rd.fail(path + ".kind", "required key is missing");
  if (!j["kind"].is_string()) rd.fail(path + ".kind", "must be a string");
  const std::string kind = j["kind"].get<std::string>();
  Part p;
  if (kind == "rod") {
    rd.keys(j, path, {"kind", "length_m", "linear_density_kg_per_m"},
            {"length_m", "linear_density_kg_per_m"});
    p.kind = PartKind::Rod;
    p.length_m = rd.positive(j["length_m"], path + ".length_m");
    p.linear_density =
        rd.non_negative(j["linear_density_kg_per_m"], path + ".linear_density_kg_per_m");
    p.mass_kg = p.linear_density * p.length_m;
  } else if (kind == "cylinder") {
    rd.keys(j, path, {"kind", "length_m", "radius_m", "mass_kg"},
            {"length_m", "radius_m", "mass_kg"});
    p.kind = PartKind::Cylinder;
    p.length_m = rd.positive(j["length_m"], path + ".length_m");
    p.radius_m = rd.positive(j["radius_m"], path + ".radius_m");
    p.mass_kg = rd.non_negative(j["mass_kg"], path + ".mass_kg");
  } else if (kind == "sphere") {
    rd.keys(j, path, {"kind", "diameter_m", "mass_kg"}, {"diameter_m", "mass_kg"});
    p.kind = PartKind::Sphere;
    p.length_m = rd.positive(j["diameter_m"], path + ".diameter_m");
    p.radius_m = p.length_m / 2;
    p.mass_kg = rd.non_negative(j["mass_kg"], path + ".mass_kg");
  } else {
    rd.fail(path + ".kind",
            "must be one of \"rod\", \"cylinder\", \"sphere\" (got \"" + kind + "\")");
  }
  return p;
}

// The JSON path of a key below `parent`: $.a.b for plain keys, $["a b"]
// (JSON-escaped) for any other.
std::string child_path(const std::string& parent, const std::string& key) {
  bool plain = !key.empty() && !std::isdigit(static_cast<unsigned char>(key[0]));
  for (char c : key)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-')) plain = false;
  return plain ? parent + "." + key : parent + "[" + json(key).dump() + "]";
}

// Follows the parser's events (nlohmann-json's parser callback) to know the
// JSON path of the value being read, so that what the plain parser accepts
// silently or reports without a place is refused here with its path: a
// duplicate key (the last would win), a number that overflows a double,
// nesting deeper than any description needs.
class StrictJson {
 public:
  explicit StrictJson(const std::string& source) : source_(source) {}

  // The path of the value the parser is reading now.
  std::string current() const {
    if (st_.empty()) return "$";
    const Frame& f = st_.back();
    return f.object ? child_path(f.path, f.key) : f.path + "[" + std::to_string(f.index) + "]";
  }

  bool event(json::parse_event_t e, const json& parsed) {
    using E = json::parse_event_t;
    switch (e) {
      case E::object_start:
      case E::array_start:
        if (st_.size() >= kMaxDepth)
          fail(current(), "nested deeper than " + std::to_string(kMaxDepth) + " levels");
        st_.push_back({e == E::object_start, current(), {}, {}, 0});
        break;
      case E::key: {
        Frame& f = st_.back();
        const std::string k = parsed.get<std::string>();
        if (!f.keys.insert(k).second)
          fail(child_path(f.path, k), "duplicate key (each key may appear once in an object)");
        f.key = k;
        break;
      }
      case E::value:
        if (!st_.empty() && !st_.back().object) ++st_.back().index;
        break;
      case E::object_end:
      case E::array_end:
        st_.pop_back();
        if (!st_.empty() && !st_.back().object) ++st_.back().index;
        break;
    }
    return true;
  }

  [[noreturn]] void fail(const std::string& path, const std::string& rule) const {
    throw InputError(source_ + ": " + path + ": " + rule);
  }

 private:
  static constexpr size_t kMaxDepth = 64;
  struct Frame {
    bool object;
    std::string path;
    std::set<std::string> keys;
    std::string key;
    size_t index;
  };
  const std::string& source_;
  std::vector<Frame> st_;
};

// "<source>:<line>:<column>: not valid JSON: <what>" from the parser's error
// (its text names the line and column but not the file).
[[noreturn]] void syntax_error(const std::string& source, const std::string& text,
                               const json::parse_error& e) {
  const size_t at = std::min<size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
  size_t line = 1, col = 1;
  for (size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  std::string what = e.what();
  const size_t c = what.find("column ");
  const size_t colon = c == std::string::npos ? std::string::npos : what.find(": ", c);
  if (colon != std::string::npos) what = what.substr(colon + 2);
  throw InputError(source + ":" + std::to_string(line) + ":" + std::to_string(col) +
                   ": not valid JSON: " + io::escaped(what));
}

json parse_strict(const std::string& text, const std::string& source) {
  StrictJson strict(source);
  try {
    return json::parse(
        text, [&](int, json::parse_event_t e, json& parsed) { return strict.event(e, parsed); });
  } catch (const json::parse_error& e) {
    syntax_error(source, text, e);
  } catch (const json::out_of_range&) {
    // The only range error of the parser: a number beyond a double's range.
    strict.fail(strict.current(), "number out of range (overflows a double)");
  }
}

// The name becomes part of file names (`gen`) and of the tables' name field.
void check_name(const Reader& rd, const std::string& name) {
  bool ok = !name.empty() && name.size() <= kMaxNameBytes && name[0] != '.';
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) && static_cast<unsigned char>(c) < 0x80) &&
        c != '.' && c != '_' && c != '-')
      ok = false;
  if (!ok)
    rd.fail("$.name", "must be 1 to " + std::to_string(kMaxNameBytes) +
                          " characters from A-Z a-z 0-9 . _ - not beginning with a dot (it "
                          "becomes part of file names); got " +
                          io::quoted(name));
}

}  // namespace

Spacecraft spacecraft_from_json_text(const std::string& text, const std::string& source) {
  const json j = parse_strict(text, source);
  const Reader rd{source};
  rd.keys(j, "$", {"format", "name", "body", "tanks", "booms"},
          {"format", "name", "body", "booms"});
  if (!j["format"].is_string() || j["format"].get<std::string>() != "boomtab.spacecraft/1")
    rd.fail("$.format", "must be \"boomtab.spacecraft/1\"");
  if (!j["name"].is_string()) rd.fail("$.name", "must be a string");
  check_name(rd, j["name"].get<std::string>());

  Spacecraft sc;
  sc.name = j["name"].get<std::string>();
  const json& b = j["body"];
  rd.keys(b, "$.body", {"dry_mass_kg", "dry_cm_m", "dry_inertia_kgm2"},
          {"dry_mass_kg", "dry_cm_m", "dry_inertia_kgm2"});
  sc.dry_mass_kg = rd.positive(b["dry_mass_kg"], "$.body.dry_mass_kg");
  sc.dry_cm_m = rd.vec3(b["dry_cm_m"], "$.body.dry_cm_m");
  sc.dry_inertia = rd.mat3(b["dry_inertia_kgm2"], "$.body.dry_inertia_kgm2");
  check_inertia(rd, sc.dry_inertia, "$.body.dry_inertia_kgm2");

  if (j.contains("tanks")) {
    if (!j["tanks"].is_array()) rd.fail("$.tanks", "must be an array");
    for (size_t k = 0; k < j["tanks"].size(); ++k) {
      const std::string p = "$.tanks[" + std::to_string(k) + "]";
      const json& t = j["tanks"][k];
      rd.keys(t, p, {"position_m", "capacity_kg", "radius_m"}, {"position_m", "capacity_kg"});
      Tank tk;
      tk.position_m = rd.vec3(t["position_m"], p + ".position_m");
      tk.capacity_kg = rd.non_negative(t["capacity_kg"], p + ".capacity_kg");
      if (t.contains("radius_m")) tk.radius_m = rd.positive(t["radius_m"], p + ".radius_m");
      sc.tanks.push_back(tk);
    }
  }

  if (!j["booms"].is_array() || j["booms"].empty()) rd.fail("$.booms", "must be a non-empty array");
  if (j["booms"].size() > 8)
    rd.fail("$.booms", "at most 8 booms are supported (the C library's BT_MAX_BOOMS)");
  for (size_t k = 0; k < j["booms"].size(); ++k) {
    const std::string p = "$.booms[" + std::to_string(k) + "]";
    const json& bj = j["booms"][k];
    rd.keys(bj, p, {"attachment_m", "spool_m", "parts"}, {"attachment_m", "parts"});
    Boom bm;
    bm.attachment_m = rd.vec3(bj["attachment_m"], p + ".attachment_m");
    if (std::hypot(bm.attachment_m.x(), bm.attachment_m.y()) < 1e-3)
      rd.fail(p + ".attachment_m",
              "must lie off the Z axis (a radial boom needs a radial direction)");
    bm.spool_m = bj.contains("spool_m") ? rd.vec3(bj["spool_m"], p + ".spool_m") : bm.attachment_m;
    if (!bj["parts"].is_array() || bj["parts"].empty())
      rd.fail(p + ".parts", "must be a non-empty array (empty boom)");
    if (bj["parts"].size() > 16) rd.fail(p + ".parts", "at most 16 parts per boom");
    for (size_t i = 0; i < bj["parts"].size(); ++i)
      bm.parts.parts.push_back(
          read_part(rd, bj["parts"][i], p + ".parts[" + std::to_string(i) + "]"));
    if (!(bm.parts.total_mass() > 0)) rd.fail(p + ".parts", "boom has no mass");
    sc.booms.push_back(bm);
  }
  return sc;
}

Spacecraft load_spacecraft(const std::string& path) {
  std::string text;
  try {
    text = io::read_file(path, kMaxSpacecraftBytes, "spacecraft description");
  } catch (const io::FileError& e) {
    throw InputError(e.what());
  }
  return spacecraft_from_json_text(text, path);
}

std::string spacecraft_to_json_text(const Spacecraft& sc) {
  auto v3 = [](const Vector3d& v) { return json::array({v[0], v[1], v[2]}); };
  json j;
  j["format"] = "boomtab.spacecraft/1";
  j["name"] = sc.name;
  json m = json::array();
  for (int r = 0; r < 3; ++r)
    m.push_back(json::array({sc.dry_inertia(r, 0), sc.dry_inertia(r, 1), sc.dry_inertia(r, 2)}));
  j["body"] = {
      {"dry_mass_kg", sc.dry_mass_kg}, {"dry_cm_m", v3(sc.dry_cm_m)}, {"dry_inertia_kgm2", m}};
  j["tanks"] = json::array();
  for (const Tank& t : sc.tanks) {
    json tj = {{"position_m", v3(t.position_m)}, {"capacity_kg", t.capacity_kg}};
    if (t.radius_m > 0) tj["radius_m"] = t.radius_m;
    j["tanks"].push_back(tj);
  }
  j["booms"] = json::array();
  for (const Boom& b : sc.booms) {
    json parts = json::array();
    for (const Part& p : b.parts.parts) {
      switch (p.kind) {
        case PartKind::Rod:
          parts.push_back({{"kind", "rod"},
                           {"length_m", p.length_m},
                           {"linear_density_kg_per_m", p.linear_density}});
          break;
        case PartKind::Cylinder:
          parts.push_back({{"kind", "cylinder"},
                           {"length_m", p.length_m},
                           {"radius_m", p.radius_m},
                           {"mass_kg", p.mass_kg}});
          break;
        case PartKind::Sphere:
          parts.push_back({{"kind", "sphere"}, {"diameter_m", p.length_m}, {"mass_kg", p.mass_kg}});
          break;
      }
    }
    j["booms"].push_back(
        {{"attachment_m", v3(b.attachment_m)}, {"spool_m", v3(b.spool_m)}, {"parts", parts}});
  }
  return j.dump(2) + "\n";
}

uint64_t spacecraft_hash(const Spacecraft& sc) {
  const std::string s = spacecraft_to_json_text(sc);
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

Spacecraft default_spacecraft() {
  static const char* const text =
#include "default_spacecraft.inc"
      ;
  return spacecraft_from_json_text(text, "built-in default spacecraft (tables/mms-like.json)");
}

}  // namespace boomtab
