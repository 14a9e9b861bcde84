// Table writer (tables/FORMAT.md v1.1). Every offset and size comes from
// lib/bt_format.h, the layout the C loader reads; the enums of the table
// image are the library's, checked below.
#include "tables/table_write.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "boomtab.h"
#include "bt_format.h"

namespace boomtab {

// The table image's enums are the library's, in the same stored order (as
// ints: the two enum types differ).
constexpr bool same(int a, int b) {
  return a == b;
}
static_assert(same(TQ_TAU1, BT_Q_TAU1) && same(TQ_TAU2, BT_Q_TAU2) && same(TQ_PHI, BT_Q_PHI) &&
                  same(TQ_CMX, BT_Q_CMX) && same(TQ_CMY, BT_Q_CMY) && same(TQ_CMZ, BT_Q_CMZ) &&
                  same(TQ_JXX, BT_Q_JXX) && same(TQ_JYY, BT_Q_JYY) && same(TQ_JZZ, BT_Q_JZZ) &&
                  same(TQ_JXY, BT_Q_JXY) && same(TQ_JXZ, BT_Q_JXZ) && same(TQ_JYZ, BT_Q_JYZ) &&
                  same(TQ_COUNT, BT_Q_COUNT),
              "TableQuantity must equal enum bt_quantity");
static_assert(same(TM_SEVERED, BT_MODE_SEVERED) && same(TM_UNDEPLOYED, BT_MODE_UNDEPLOYED) &&
                  same(TM_COUNT, BT_MODE_COUNT),
              "TableMode must equal enum bt_mode");
static_assert(same(PQ_TX, BT_PQ_TX) && same(PQ_TY, BT_PQ_TY) && same(PQ_CMX, BT_PQ_CMX) &&
                  same(PQ_CMY, BT_PQ_CMY) && same(PQ_CMZ, BT_PQ_CMZ) && same(PQ_JXX, BT_PQ_JXX) &&
                  same(PQ_JYY, BT_PQ_JYY) && same(PQ_JZZ, BT_PQ_JZZ) && same(PQ_JXY, BT_PQ_JXY) &&
                  same(PQ_JXZ, BT_PQ_JXZ) && same(PQ_JYZ, BT_PQ_JYZ) && same(PQ_COUNT, BT_PQ_COUNT),
              "PairQuantity must equal enum bt_pair_quantity");
static_assert(kTableFormatMajor == BT_FORMAT_MAJOR && kTableFormatMinor <= BT_FORMAT_MINOR,
              "the writer's format version must be one the library reads");

namespace {

constexpr std::size_t kTextBytes = BT_TEXT_BYTES;
constexpr unsigned char kMagic[BT_MAGIC_BYTES] = BT_MAGIC_INIT;
// Slack for "monotone by construction" data before rounding: beyond it the
// fit is wrong and the writer refuses rather than repairs.
constexpr double kMonoRelSlack = 1e-6;

[[noreturn]] void bad(const std::string& field, const std::string& rule) {
  throw std::invalid_argument("table image: " + field + ": " + rule);
}

std::string idx(const std::string& base, std::size_t i) {
  return base + "[" + std::to_string(i) + "]";
}

// Little-endian writes at fixed offsets into a buffer of the final size.
struct Out {
  std::vector<uint8_t> b;
  void u8(std::size_t at, uint8_t v) { b[at] = v; }
  void u16(std::size_t at, uint16_t v) {
    for (int i = 0; i < 2; i++) b[at + i] = uint8_t(v >> (8 * i));
  }
  void u32(std::size_t at, uint32_t v) {
    for (int i = 0; i < 4; i++) b[at + i] = uint8_t(v >> (8 * i));
  }
  void u64(std::size_t at, uint64_t v) {
    for (int i = 0; i < 8; i++) b[at + i] = uint8_t(v >> (8 * i));
  }
  void f64(std::size_t at, double d) {
    uint64_t u;
    std::memcpy(&u, &d, 8);
    u64(at, u);
  }
  void f32(std::size_t at, float f) {
    uint32_t u;
    std::memcpy(&u, &f, 4);
    u32(at, u);
  }
  // Text fields are zero-padded: the buffer starts zeroed.
  void text(std::size_t at, const std::string& s) { std::copy(s.begin(), s.end(), b.begin() + at); }
};

void finite(double v, const std::string& field) {
  if (!std::isfinite(v)) bad(field, "must be finite");
}
void nonneg(double v, const std::string& field) {
  finite(v, field);
  if (v < 0) bad(field, "must be >= 0");
}
void text_field(const std::string& s, const std::string& field) {
  if (s.size() > kTextBytes - 1) bad(field, "longer than 63 bytes");
  if (s.find('\0') != std::string::npos) bad(field, "contains a NUL byte");
}

// Float32 of a finite double; refuses values float32 cannot hold.
float to_f32(double v, const std::string& field) {
  finite(v, field);
  if (std::fabs(v) > double(std::numeric_limits<float>::max()))
    bad(field, "exceeds the float32 range");
  return float(v);
}

// Strictly increasing, finite; first == 0 and last == span exactly.
void check_nodes(const std::vector<double>& x, double span, std::size_t max_n,
                 const std::string& f) {
  if (x.size() < 2 || x.size() > max_n) bad(f, "needs 2.." + std::to_string(max_n) + " nodes");
  for (std::size_t k = 0; k < x.size(); k++) {
    finite(x[k], idx(f, k));
    if (k > 0 && !(x[k] - x[k - 1] >= BT_MIN_SPACING_M))
      bad(idx(f, k), "must exceed the previous node by >= 1e-6 m");
  }
  if (x.front() != 0.0) bad(idx(f, 0), "must be exactly 0");
  if (x.back() != span) bad(idx(f, x.size() - 1), "must equal the boom length exactly");
}

// The loader's secant bound (lib/hermite.c), computed identically when Y
// holds the rounded values (and used on the unrounded ones to judge the fit).
template <class Y>
double fc_bound(const std::vector<double>& x, const std::vector<Y>& y, std::size_t k) {
  double b = std::numeric_limits<double>::infinity();
  if (k + 1 < y.size())
    b = std::min(b, 3.0 * std::fabs((double(y[k + 1]) - double(y[k])) / (x[k + 1] - x[k])));
  if (k > 0)
    b = std::min(b, 3.0 * std::fabs((double(y[k]) - double(y[k - 1])) / (x[k] - x[k - 1])));
  return b;
}

// Rounds one curve to float32 (y, dy) pairs. A monotone curve keeps its
// order (rounding to nearest is monotone), and each slope is then clipped
// into [0, bound] in the curve's direction, with bound from the rounded
// values, stepping down one float ulp until the loader's test passes.
void round_curve(const HermiteCurve& c, const std::vector<double>& x, bool is_phi,
                 const std::string& f, std::vector<float>& y, std::vector<float>& dy) {
  const std::size_t n = x.size();
  if (c.y.size() != n || c.dy.size() != n) bad(f, "needs one value and one slope per knot");
  if (c.monotone < -1 || c.monotone > 1) bad(f + ".monotone", "must be -1, 0 or +1");
  if (is_phi && c.monotone != -1) bad(f + ".monotone", "PHI must be flagged non-increasing (-1)");
  y.assign(n, 0.0f);
  dy.assign(n, 0.0f);
  double scale = 0;
  for (std::size_t k = 0; k < n; k++) {
    finite(c.y[k], idx(f + ".y", k));
    finite(c.dy[k], idx(f + ".dy", k));
    scale = std::max(scale, std::fabs(c.y[k]));
  }
  const double s = c.monotone, tol = kMonoRelSlack * std::max(scale, 1e-12);
  for (std::size_t k = 0; k < n; k++) {
    double v = c.y[k];
    if (is_phi) {
      if (v < -tol) bad(idx(f + ".y", k), "PHI must be >= 0");
      if (k + 1 == n && std::fabs(v) > 1e-9) bad(idx(f + ".y", k), "PHI must be 0 at X = L");
      v = (k + 1 == n) ? 0.0 : std::max(v, 0.0);
    }
    y[k] = to_f32(v, idx(f + ".y", k));
    dy[k] = to_f32(c.dy[k], idx(f + ".dy", k));
    if (s != 0 && k > 0) {
      if (s * (c.y[k] - c.y[k - 1]) < -tol)
        bad(idx(f + ".y", k), "breaks the curve's monotone flag");
      if (s * (double(y[k]) - double(y[k - 1])) < 0) y[k] = y[k - 1];  // within slack: flatten
    }
  }
  if (s == 0) return;
  for (std::size_t k = 0; k < n; k++) {
    double a = s * c.dy[k];
    const double bound = fc_bound(x, y, k), exact = fc_bound(x, c.y, k);
    if (a < -tol) bad(idx(f + ".dy", k), "slope of the wrong sign for a monotone curve");
    if (a > exact * (1 + kMonoRelSlack) + tol)
      bad(idx(f + ".dy", k), "slope beyond 3x a neighbouring secant (Fritsch-Carlson)");
    a = std::clamp(a, 0.0, bound);
    float fa = float(a);
    for (int i = 0; i < 4 && double(fa) > bound; i++) fa = std::nextafter(fa, 0.0f);
    if (double(fa) > bound) fa = 0.0f;
    dy[k] = fa == 0.0f ? 0.0f : float(s) * fa;
  }
}

// A pair section's booms and modes (full or compact): 0 <= i < j < count.
template <class Pair>
void check_pair_ids(const Pair& g, std::size_t boom_count, const std::string& f) {
  if (!(g.boom_i >= 0 && g.boom_i < g.boom_j && std::size_t(g.boom_j) < boom_count))
    bad(f, "needs 0 <= boom_i < boom_j < boom count");
  if (g.mode_i < 0 || g.mode_i >= TM_COUNT || g.mode_j < 0 || g.mode_j >= TM_COUNT)
    bad(f, "mode must be 0 or 1");
}

void check_image(const TableImage& img) {
  text_field(img.spacecraft_name, "spacecraft_name");
  text_field(img.generator_version, "generator_version");
  finite(img.fuel_fraction, "fuel_fraction");
  if (img.fuel_fraction < 0 || img.fuel_fraction > 1) bad("fuel_fraction", "must be in [0, 1]");
  finite(img.total_mass_kg, "total_mass_kg");
  if (!(img.total_mass_kg > 0)) bad("total_mass_kg", "must be > 0");
  nonneg(img.budget.tilt_deg, "budget.tilt_deg");
  nonneg(img.budget.cm_m, "budget.cm_m");
  nonneg(img.budget.inertia_rel, "budget.inertia_rel");
  nonneg(img.budget.pair_tilt_deg, "budget.pair_tilt_deg");
  for (int i = 0; i < 3; i++) finite(img.intact_cm_m[i], idx("intact_cm_m", i));
  for (int i = 0; i < 6; i++) finite(img.intact_inertia[i], idx("intact_inertia", i));
  for (int i = 0; i < 2; i++) finite(img.intact_tilt[i], idx("intact_tilt", i));
  if (img.booms.empty() || img.booms.size() > BT_MAX_BOOMS) bad("booms", "needs 1..8 booms");
  if (img.pairs.size() > BT_MAX_PAIRS) bad("pairs", "at most 32 pair grids");
  if (img.compact_pairs.size() > BT_MAX_COMPACT)
    bad("compact_pairs", "at most " + std::to_string(BT_MAX_COMPACT) + " compact pair grids");
  for (std::size_t b = 0; b < img.booms.size(); b++) {
    const BoomSection& s = img.booms[b];
    const std::string f = idx("booms", b);
    finite(s.length_m, f + ".length_m");
    if (!(s.length_m > 0 && s.length_m <= BT_MAX_LENGTH_M))
      bad(f + ".length_m", "must be in (0, 1e6] m");
    for (int i = 0; i < 3; i++) finite(s.attachment_m[i], idx(f + ".attachment_m", i));
    if (!(std::hypot(s.attachment_m[0], s.attachment_m[1]) > 0))
      bad(f + ".attachment_m", "must not lie on the spin axis");
    if (s.part_ends_m.size() > BT_MAX_PARTS) bad(f + ".part_ends_m", "at most 64 part ends");
    for (std::size_t k = 0; k < s.part_ends_m.size(); k++) {
      const double e = s.part_ends_m[k];
      finite(e, idx(f + ".part_ends_m", k));
      if (!(e > (k ? s.part_ends_m[k - 1] : 0.0)) || e > s.length_m)
        bad(idx(f + ".part_ends_m", k), "must increase strictly inside (0, L]");
    }
    check_nodes(s.knots_m, s.length_m, BT_MAX_KNOTS, f + ".knots_m");
  }
  for (std::size_t p = 0; p < img.pairs.size(); p++) {
    const PairGrid& g = img.pairs[p];
    const std::string f = idx("pairs", p);
    check_pair_ids(g, img.booms.size(), f);
    check_nodes(g.xi_m, img.booms[g.boom_i].length_m, BT_MAX_GRID, f + ".xi_m");
    check_nodes(g.xj_m, img.booms[g.boom_j].length_m, BT_MAX_GRID, f + ".xj_m");
    for (int q = 0; q < PQ_COUNT; q++)
      if (g.d[q].size() != 4 * g.xi_m.size() * g.xj_m.size())
        bad(idx(f + ".d", q), "needs 4 values per grid node");
    for (std::size_t o = 0; o < p; o++) {
      const PairGrid& h = img.pairs[o];
      if (h.boom_i == g.boom_i && h.boom_j == g.boom_j && h.mode_i == g.mode_i &&
          h.mode_j == g.mode_j)
        bad(f, "duplicates " + idx("pairs", o));
    }
  }
}

// Compact pair sections: booms, modes, rank and term sizes, uniqueness.
void check_compact(const TableImage& img) {
  for (std::size_t p = 0; p < img.compact_pairs.size(); p++) {
    const CompactPair& g = img.compact_pairs[p];
    const std::string f = idx("compact_pairs", p);
    check_pair_ids(g, img.booms.size(), f);
    if (g.rank() > int(BT_MAX_RANK) || g.q[1].size() != g.q[0].size())
      bad(f, "needs the same rank <= " + std::to_string(BT_MAX_RANK) + " for tx and ty");
    const std::size_t ni = img.booms[g.boom_i].knots_m.size(),
                      nj = img.booms[g.boom_j].knots_m.size();
    for (const auto& terms : g.q)
      for (const CompactTerm& t : terms)
        if (t.u.size() != ni || t.du.size() != ni || t.v.size() != nj || t.dv.size() != nj)
          bad(f, "terms need one value and slope per knot of each boom");
    for (std::size_t o = 0; o < p; o++) {
      const CompactPair& h = img.compact_pairs[o];
      if (h.boom_i == g.boom_i && h.boom_j == g.boom_j && h.mode_i == g.mode_i &&
          h.mode_j == g.mode_j)
        bad(f, "duplicates " + idx("compact_pairs", o));
    }
  }
}

// Compact pair section at `at` (FORMAT.md sec. 4b).
void write_compact(Out& o, std::size_t at, const TableImage& img, const CompactPair& g,
                   const std::string& f) {
  const uint32_t r = uint32_t(g.rank()), ni = uint32_t(img.booms[g.boom_i].knots_m.size()),
                 nj = uint32_t(img.booms[g.boom_j].knots_m.size());
  o.u32(at + BT_CPAIR_BOOM_I, uint32_t(g.boom_i));
  o.u32(at + BT_CPAIR_BOOM_J, uint32_t(g.boom_j));
  o.u32(at + BT_CPAIR_MODE_I, uint32_t(g.mode_i));
  o.u32(at + BT_CPAIR_MODE_J, uint32_t(g.mode_j));
  o.u32(at + BT_CPAIR_RANK, r);
  for (uint32_t q = 0; q < BT_CPAIR_QUANTITIES; q++)
    for (uint32_t k = 0; k < r; k++) {
      const CompactTerm& t = g.q[q][k];
      const std::size_t c = at + bt_fmt_compact_term(q, k, r, ni, nj);
      const std::string ff = idx(idx(f + ".q", q), k);
      for (uint32_t a = 0; a < ni; a++) {
        o.f32(c + 8 * a, to_f32(t.u[a], ff + ".u"));
        o.f32(c + 8 * a + 4, to_f32(t.du[a], ff + ".du"));
      }
      for (uint32_t b = 0; b < nj; b++) {
        o.f32(c + 8 * (ni + b), to_f32(t.v[b], ff + ".v"));
        o.f32(c + 8 * (ni + b) + 4, to_f32(t.dv[b], ff + ".dv"));
      }
    }
}

// Boom section at `at` (FORMAT.md sec. 3).
void write_boom(Out& o, std::size_t at, const BoomSection& s, const std::string& f) {
  const uint32_t n = uint32_t(s.knots_m.size()), np = uint32_t(s.part_ends_m.size());
  o.u32(at + BT_BOOM_N_KNOTS, n);
  o.u32(at + BT_BOOM_N_PARTS, np);
  o.f64(at + BT_BOOM_LENGTH, s.length_m);
  for (int i = 0; i < 3; i++) o.f64(at + BT_BOOM_ATTACHMENT + 8 * i, s.attachment_m[i]);
  for (int m = 0; m < TM_COUNT; m++)
    for (int q = 0; q < TQ_COUNT; q++)
      o.u8(at + BT_BOOM_MONOTONE + bt_fmt_curve(m, q), uint8_t(int8_t(s.mode[m].q[q].monotone)));
  for (uint32_t k = 0; k < np; k++) o.f64(at + bt_fmt_boom_parts() + 8 * k, s.part_ends_m[k]);
  for (uint32_t k = 0; k < n; k++) o.f64(at + bt_fmt_boom_knots(np) + 8 * k, s.knots_m[k]);
  const std::size_t coefs = at + bt_fmt_boom_coefs(np, n);
  std::vector<float> y, dy;
  for (int m = 0; m < TM_COUNT; m++)
    for (int q = 0; q < TQ_COUNT; q++) {
      round_curve(s.mode[m].q[q], s.knots_m, q == TQ_PHI,
                  f + "." + table_mode_name(m) + "." + table_quantity_name(q), y, dy);
      for (uint32_t k = 0; k < n; k++) {
        const std::size_t c = coefs + bt_fmt_coef(bt_fmt_curve(m, q), n, k);
        o.f32(c, y[k]);
        o.f32(c + 4, dy[k]);
      }
    }
}

// Pair section at `at` (FORMAT.md sec. 4).
void write_pair(Out& o, std::size_t at, const PairGrid& g, const std::string& f) {
  const uint32_t ni = uint32_t(g.xi_m.size()), nj = uint32_t(g.xj_m.size());
  o.u32(at + BT_PAIR_BOOM_I, uint32_t(g.boom_i));
  o.u32(at + BT_PAIR_BOOM_J, uint32_t(g.boom_j));
  o.u32(at + BT_PAIR_MODE_I, uint32_t(g.mode_i));
  o.u32(at + BT_PAIR_MODE_J, uint32_t(g.mode_j));
  o.u32(at + BT_PAIR_N_I, ni);
  o.u32(at + BT_PAIR_N_J, nj);
  for (uint32_t k = 0; k < ni; k++) o.f64(at + bt_fmt_pair_xi() + 8 * k, g.xi_m[k]);
  for (uint32_t k = 0; k < nj; k++) o.f64(at + bt_fmt_pair_xj(ni) + 8 * k, g.xj_m[k]);
  // g.d[q] holds the 4 values of node (a, b) at 4 (a nj + b), the stored order.
  const std::size_t data = at + bt_fmt_pair_data(ni, nj);
  for (int q = 0; q < PQ_COUNT; q++)
    for (std::size_t i = 0; i < g.d[q].size(); i++)
      o.f32(data + bt_fmt_pair_node(q, ni, nj, 0, 0) + 4 * i,
            to_f32(g.d[q][i], idx(idx(f + ".d", q), i)));
}

// Header fields (FORMAT.md sec. 2); the sizes and the directory come apart.
// A table without compact pair sections is written as format 1.0, byte for
// byte as before 1.1.
uint32_t header_bytes(const TableImage& img) {
  return img.compact_pairs.empty() ? BT_HDR_BYTES_V1 : BT_HDR_BYTES_V11;
}

void write_header(Out& o, const TableImage& img, std::size_t total) {
  const bool compact = !img.compact_pairs.empty();
  std::copy(kMagic, kMagic + BT_MAGIC_BYTES, o.b.begin() + BT_HDR_MAGIC);
  o.u16(BT_HDR_VERSION_MAJOR, kTableFormatMajor);
  o.u16(BT_HDR_VERSION_MINOR, compact ? kTableFormatMinor : 0);
  o.u32(BT_HDR_HEADER_BYTES, header_bytes(img));
  if (compact) o.u32(BT_HDR_COMPACT_COUNT, uint32_t(img.compact_pairs.size()));
  o.u32(BT_HDR_TOTAL_BYTES, uint32_t(total));
  o.u32(BT_HDR_BOOM_COUNT, uint32_t(img.booms.size()));
  o.u32(BT_HDR_PAIR_COUNT, uint32_t(img.pairs.size()));
  o.u32(BT_HDR_FLAGS, compact ? BT_FLAG_COMPACT_PAIRS : 0u);
  o.u64(BT_HDR_SPACECRAFT_HASH, img.spacecraft_hash);
  o.f64(BT_HDR_FUEL_FRACTION, img.fuel_fraction);
  o.f64(BT_HDR_TOTAL_MASS, img.total_mass_kg);
  o.f64(BT_HDR_BUDGET_TILT, img.budget.tilt_deg);
  o.f64(BT_HDR_BUDGET_CM, img.budget.cm_m);
  o.f64(BT_HDR_BUDGET_INERTIA, img.budget.inertia_rel);
  o.f64(BT_HDR_BUDGET_PAIR_TILT, img.budget.pair_tilt_deg);
  o.u32(BT_HDR_BUDGET_SAMPLES, img.budget.samples);
  for (int i = 0; i < 3; i++) o.f64(BT_HDR_INTACT_CM + 8 * i, img.intact_cm_m[i]);
  for (int i = 0; i < 6; i++) o.f64(BT_HDR_INTACT_INERTIA + 8 * i, img.intact_inertia[i]);
  for (int i = 0; i < 2; i++) o.f64(BT_HDR_INTACT_TILT + 8 * i, img.intact_tilt[i]);
  o.text(BT_HDR_SPACECRAFT_NAME, img.spacecraft_name);
  o.text(BT_HDR_GENERATOR_VERSION, img.generator_version);
}

}  // namespace

const char* table_quantity_name(int q) {
  static const char* const names[TQ_COUNT] = {"TAU1", "TAU2", "PHI", "CMX", "CMY", "CMZ",
                                              "JXX",  "JYY",  "JZZ", "JXY", "JXZ", "JYZ"};
  return q >= 0 && q < TQ_COUNT ? names[q] : "?";
}

const char* table_mode_name(int m) {
  return m == TM_SEVERED ? "severed" : m == TM_UNDEPLOYED ? "undeployed" : "?";
}

std::size_t boom_section_bytes(std::size_t n_knots, std::size_t n_parts) {
  return std::size_t(bt_fmt_boom_bytes(n_knots, n_parts));
}

std::size_t pair_section_bytes(std::size_t n_i, std::size_t n_j) {
  return std::size_t(bt_fmt_pair_bytes(n_i, n_j));
}

std::size_t compact_pairs_bytes(const TableImage& img) {
  std::size_t n = 0;
  for (const CompactPair& g : img.compact_pairs)
    n += std::size_t(bt_fmt_compact_bytes(g.rank(), img.booms[g.boom_i].knots_m.size(),
                                          img.booms[g.boom_j].knots_m.size())) +
         BT_DIR_ENTRY_BYTES;
  return img.compact_pairs.empty() ? 0 : n + BT_HDR_BYTES_V11 - BT_HDR_BYTES_V1;
}

std::vector<uint8_t> table_bytes(const TableImage& img) {
  check_image(img);
  check_compact(img);
  const uint32_t kHeaderBytes = header_bytes(img);
  const std::size_t nb = img.booms.size(), np = img.pairs.size(), nc = img.compact_pairs.size();
  std::vector<std::size_t> size(nb + np + nc);
  for (std::size_t i = 0; i < nb; i++)
    size[i] = boom_section_bytes(img.booms[i].knots_m.size(), img.booms[i].part_ends_m.size());
  for (std::size_t i = 0; i < np; i++)
    size[nb + i] = pair_section_bytes(img.pairs[i].xi_m.size(), img.pairs[i].xj_m.size());
  for (std::size_t i = 0; i < nc; i++) {
    const CompactPair& g = img.compact_pairs[i];
    size[nb + np + i] = std::size_t(bt_fmt_compact_bytes(
        g.rank(), img.booms[g.boom_i].knots_m.size(), img.booms[g.boom_j].knots_m.size()));
  }
  std::size_t total = std::size_t(bt_fmt_frame_bytes(kHeaderBytes, nb + np + nc));
  for (std::size_t v : size) total += v;
  if (total > 0xFFFFFFF0u) bad("table", "larger than 4 GiB");
  Out o;
  o.b.assign(total, 0);
  write_header(o, img, total);
  // Directory, then the sections back to back in its order, booms first.
  std::size_t at = kHeaderBytes + BT_DIR_ENTRY_BYTES * (nb + np + nc);
  for (std::size_t i = 0; i < nb + np + nc; i++) {
    const std::size_t entry = kHeaderBytes + BT_DIR_ENTRY_BYTES * i;
    o.u32(entry + BT_DIR_OFFSET, uint32_t(at));
    o.u32(entry + BT_DIR_SIZE, uint32_t(size[i]));
    if (i < nb)
      write_boom(o, at, img.booms[i], idx("booms", i));
    else if (i < nb + np)
      write_pair(o, at, img.pairs[i - nb], idx("pairs", i - nb));
    else
      write_compact(o, at, img, img.compact_pairs[i - nb - np], idx("compact_pairs", i - nb - np));
    at += size[i];
  }
  if (at + BT_CRC_BYTES != total) throw std::logic_error("table writer: size bookkeeping is wrong");
  o.u32(at, bt_crc32(0, o.b.data(), at));
  return o.b;
}

std::string table_c_source(const std::vector<uint8_t>& bytes, const std::string& symbol) {
  bool ok = !symbol.empty() && !std::isdigit(static_cast<unsigned char>(symbol[0]));
  for (char c : symbol) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
  if (!ok)
    throw std::invalid_argument("table_c_source: symbol '" + symbol + "' is not a C identifier");
  if (bytes.empty()) throw std::invalid_argument("table_c_source: no table bytes");
  std::ostringstream s;
  s << "/* boomtab table (tables/FORMAT.md), " << bytes.size()
    << " bytes. Generated; do not edit. Load with\n"
    << " * bt_table_load(&t, " << symbol << ", " << symbol << "_len). */\n"
    << "const unsigned char " << symbol << "[" << bytes.size() << "] = {\n";
  char hex[8];
  for (std::size_t i = 0; i < bytes.size(); i++) {
    std::snprintf(hex, sizeof hex, "0x%02x", bytes[i]);
    s << (i % 12 == 0 ? "  " : " ") << hex << (i + 1 < bytes.size() ? "," : "")
      << (i % 12 == 11 || i + 1 == bytes.size() ? "\n" : "");
  }
  s << "};\nconst unsigned long " << symbol << "_len = " << bytes.size() << "ul;\n";
  return s.str();
}

}  // namespace boomtab
