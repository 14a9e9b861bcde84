/* Test fixture: builds valid boomtab table bytes (tables/FORMAT.md) in C
 * from analytic curves, so every test binary (each links alone) has a
 * table with known answers without the C++ generator.
 *
 * Every curve is a cubic in w = L - X,
 *     q(X) = I_q + A w + B w^2 + C w^3,
 * so cubic Hermite data (value and slope at the knots) reproduces it
 * exactly up to the float32 rounding of the stored coefficients; at X = L
 * each curve equals the intact value.  Monotone-flagged curves (tau1, tau2,
 * PHI) use C = 0 and A, B >= 0: strictly decreasing with slopes at most 2x
 * the neighbouring secants, inside the Fritsch-Carlson box with margin.
 * The pair grid holds D_q = K_q (L - Xi)(L - Xj), which bicubic Hermite
 * reproduces exactly.  Header-only: everything is static. */
#ifndef BT_FIXTURE_H
#define BT_FIXTURE_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "boomtab.h"
#include "../../lib/bt_format.h" /* the table layout, shared with the loader and writer */

#define FX_L 16.0 /* every boom's length, m */
#define FX_FUEL 0.3
#define FX_MASS 1360.0
#define FX_TX0 1.0e-4 /* intact OCS tilt */
#define FX_TY0 -2.0e-4
#define FX_HDR BT_HDR_BYTES_V1
#define FX_PAIR_NODES 5u
#define FX_CAP 65536u /* enough for every spec the tests use */

typedef struct fx_spec {
  uint32_t n_booms; /* 1..8 */
  uint32_t n_knots; /* >= 2 */
  uint32_t n_parts; /* 0..3 */
  int with_pair;    /* adds grids (0,1,severed,severed) [and (0,1,sev,undep)] */
} fx_spec;

static const fx_spec fx_default = {4, 9, 3, 1};

static const double fx_cm0[3] = {0.005, 0.002, 0.70};
static const double fx_j0[6] = {1200.0, 1300.0, 1900.0, -2.0, 3.0, -1.5};

static inline void fx_attachment(uint32_t b, uint32_t n_booms, double a[3]) {
  double th = (-30.0 + 360.0 / (double)n_booms * (double)b) * 3.14159265358979323846 / 180.0;
  a[0] = 1.597 * cos(th);
  a[1] = 1.597 * sin(th);
  a[2] = 1.051;
}

static inline void fx_frame(uint32_t b, uint32_t n_booms, double u[3], double v[3]) {
  double a[3], r;
  fx_attachment(b, n_booms, a);
  r = hypot(a[0], a[1]);
  u[0] = a[0] / r;
  u[1] = a[1] / r;
  u[2] = 0.0;
  v[0] = -u[1];
  v[1] = u[0];
  v[2] = 0.0;
}

static inline int fx_monotone(int q) {
  return (q == BT_Q_TAU1 || q == BT_Q_TAU2 || q == BT_Q_PHI) ? -1 : 0;
}

static inline double fx_intact(uint32_t b, uint32_t n_booms, int q) {
  double u[3], v[3];
  fx_frame(b, n_booms, u, v);
  if (q == BT_Q_TAU1) return FX_TX0 * u[0] + FX_TY0 * u[1];
  if (q == BT_Q_TAU2) return FX_TX0 * v[0] + FX_TY0 * v[1];
  if (q == BT_Q_PHI) return 0.0;
  if (q <= BT_Q_CMZ) return fx_cm0[q - BT_Q_CMX];
  return fx_j0[q - BT_Q_JXX];
}

static inline void fx_abc(uint32_t b, int m, int q, double c[3]) {
  static const double base[BT_Q_COUNT][3] = {
      {1.0e-3, 2.0e-5, 0.0},     {4.0e-4, 1.0e-5, 0.0},     {6.0e-4, 1.5e-4, 0.0},
      {-2.0e-5, 1.0e-7, 1.0e-8}, {1.0e-5, -2.0e-7, 5.0e-9}, {3.0e-6, 1.0e-7, -2.0e-9},
      {-0.5, -0.01, 1.0e-4},     {-0.4, -0.02, 2.0e-4},     {-0.9, -0.03, -1.0e-4},
      {0.01, 1.0e-3, -1.0e-5},   {0.02, -1.0e-3, 2.0e-5},   {-0.01, 2.0e-4, 1.0e-5}};
  double s = (1.0 + 0.125 * (double)b) * (m == BT_MODE_UNDEPLOYED ? 0.75 : 1.0);
  int i;
  for (i = 0; i < 3; i++) c[i] = base[q][i] * s;
}

/* Analytic value and d/dX of curve (b, m, q) at X. */
static inline double fx_value(uint32_t b, uint32_t n_booms, int m, int q, double x) {
  double c[3], w = FX_L - x;
  fx_abc(b, m, q, c);
  return fx_intact(b, n_booms, q) + w * (c[0] + w * (c[1] + w * c[2]));
}
static inline double fx_deriv(uint32_t b, int m, int q, double x) {
  double c[3], w = FX_L - x;
  fx_abc(b, m, q, c);
  return -(c[0] + w * (2.0 * c[1] + w * 3.0 * c[2]));
}

/* Pair interaction coefficient per pair quantity (tx, ty, cm, J). */
static inline double fx_pair_k(int pq, int mode_j) {
  static const double k[BT_PQ_COUNT] = {2e-6, -1e-6, 1e-7, -2e-7, 3e-7, 1e-3,
                                        2e-3, -3e-3, 1e-4, -1e-4, 2e-4};
  return k[pq] * (mode_j == BT_MODE_UNDEPLOYED ? 0.5 : 1.0);
}

static inline double fx_knot(uint32_t k, uint32_t n) {
  return FX_L * (double)k / (double)(n - 1u);
}

/* ---------------------------------------------------------- byte writers */
static inline void fx_u16(unsigned char *p, unsigned v) {
  p[0] = (unsigned char)v;
  p[1] = (unsigned char)(v >> 8);
}
static inline void fx_u32(unsigned char *p, uint32_t v) {
  int i;
  for (i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static inline void fx_u64(unsigned char *p, uint64_t v) {
  int i;
  for (i = 0; i < 8; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static inline void fx_f64(unsigned char *p, double d) {
  uint64_t u;
  memcpy(&u, &d, 8);
  fx_u64(p, u);
}
static inline void fx_f32(unsigned char *p, double d) {
  float f = (float)d;
  uint32_t u;
  memcpy(&u, &f, 4);
  fx_u32(p, u);
}
static inline uint32_t fx_rd_u32(const unsigned char *p) {
  return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

static inline uint32_t fx_boom_bytes(const fx_spec *s) {
  return (uint32_t)bt_fmt_boom_bytes(s->n_knots, s->n_parts);
}
static inline uint32_t fx_pair_bytes(void) {
  return (uint32_t)bt_fmt_pair_bytes(FX_PAIR_NODES, FX_PAIR_NODES);
}
static inline uint32_t fx_pair_count(const fx_spec *s) {
  return (s->with_pair && s->n_booms >= 2) ? 2u : 0u;
}

/* Recomputes the trailing CRC-32 after a test edits the bytes. */
static inline void fx_fix_crc(unsigned char *buf, size_t len) {
  fx_u32(buf + len - BT_CRC_BYTES, bt_crc32(0, buf, len - BT_CRC_BYTES));
}

/* Offset of boom b's section / pair p's section, read from the directory. */
static inline uint32_t fx_section(const unsigned char *buf, uint32_t i) {
  return fx_rd_u32(buf + fx_rd_u32(buf + BT_HDR_HEADER_BYTES) + BT_DIR_ENTRY_BYTES * i +
                   BT_DIR_OFFSET);
}
static inline uint32_t fx_knots_at(const unsigned char *buf, uint32_t b) {
  uint32_t o = fx_section(buf, b);
  return o + bt_fmt_boom_knots(fx_rd_u32(buf + o + BT_BOOM_N_PARTS));
}
/* Offset of (y, dy) of knot k of curve (m, q) in boom b. */
static inline uint32_t fx_coef_at(const unsigned char *buf, uint32_t b, int m, int q, uint32_t k) {
  uint32_t o = fx_section(buf, b), n = fx_rd_u32(buf + o + BT_BOOM_N_KNOTS);
  return fx_knots_at(buf, b) + 8u * n + bt_fmt_coef(bt_fmt_curve((uint32_t)m, (uint32_t)q), n, k);
}

static inline void fx_write_boom(unsigned char *p, const fx_spec *s, uint32_t b) {
  uint32_t n = s->n_knots, k;
  int m, q;
  double a[3];
  unsigned char *c;
  fx_u32(p + BT_BOOM_N_KNOTS, n);
  fx_u32(p + BT_BOOM_N_PARTS, s->n_parts);
  fx_f64(p + BT_BOOM_LENGTH, FX_L);
  fx_attachment(b, s->n_booms, a);
  for (k = 0; k < 3; k++) fx_f64(p + BT_BOOM_ATTACHMENT + 8 * k, a[k]);
  for (m = 0; m < BT_MODE_COUNT; m++)
    for (q = 0; q < BT_Q_COUNT; q++)
      p[BT_BOOM_MONOTONE + bt_fmt_curve((uint32_t)m, (uint32_t)q)] =
          (unsigned char)(signed char)fx_monotone(q);
  for (k = 0; k < s->n_parts; k++)
    fx_f64(p + bt_fmt_boom_parts() + 8 * k, FX_L * (0.90 + 0.05 * (double)k));
  for (k = 0; k < n; k++) fx_f64(p + bt_fmt_boom_knots(s->n_parts) + 8 * k, fx_knot(k, n));
  /* the coefficients in stored order: mode, quantity, knot */
  c = p + bt_fmt_boom_coefs(s->n_parts, n);
  for (m = 0; m < BT_MODE_COUNT; m++)
    for (q = 0; q < BT_Q_COUNT; q++)
      for (k = 0; k < n; k++, c += 8) {
        double x = fx_knot(k, n);
        fx_f32(c, fx_value(b, s->n_booms, m, q, x));
        fx_f32(c + 4, fx_deriv(b, m, q, x));
      }
}

static inline void fx_write_pair(unsigned char *p, int mode_j) {
  uint32_t n = FX_PAIR_NODES, a, bb;
  int q;
  unsigned char *d;
  fx_u32(p + BT_PAIR_BOOM_I, 0);
  fx_u32(p + BT_PAIR_BOOM_J, 1);
  fx_u32(p + BT_PAIR_MODE_I, BT_MODE_SEVERED);
  fx_u32(p + BT_PAIR_MODE_J, (uint32_t)mode_j);
  fx_u32(p + BT_PAIR_N_I, n);
  fx_u32(p + BT_PAIR_N_J, n);
  for (a = 0; a < n; a++) {
    fx_f64(p + bt_fmt_pair_xi() + 8 * a, fx_knot(a, n));
    fx_f64(p + bt_fmt_pair_xj(n) + 8 * a, fx_knot(a, n));
  }
  /* the nodes in stored order: quantity, a, b */
  d = p + bt_fmt_pair_data(n, n);
  for (q = 0; q < BT_PQ_COUNT; q++)
    for (a = 0; a < n; a++)
      for (bb = 0; bb < n; bb++, d += 16) {
        double K = fx_pair_k(q, mode_j), wi = FX_L - fx_knot(a, n), wj = FX_L - fx_knot(bb, n);
        fx_f32(d, K * wi * wj);
        fx_f32(d + 4, -K * wj);
        fx_f32(d + 8, -K * wi);
        fx_f32(d + 12, K);
      }
}

/* Writes the table; returns its size, or 0 if `cap` is too small. */
static inline size_t fx_build(unsigned char *buf, size_t cap, const fx_spec *s) {
  uint32_t np = fx_pair_count(s), ns = s->n_booms + np, i, at;
  size_t total = (size_t)bt_fmt_frame_bytes(FX_HDR, ns) + (size_t)s->n_booms * fx_boom_bytes(s) +
                 np * fx_pair_bytes();
  static const unsigned char magic[BT_MAGIC_BYTES] = BT_MAGIC_INIT;
  if (total > cap) return 0;
  memset(buf, 0, total);
  memcpy(buf + BT_HDR_MAGIC, magic, BT_MAGIC_BYTES);
  fx_u16(buf + BT_HDR_VERSION_MAJOR, BT_FORMAT_MAJOR);
  fx_u16(buf + BT_HDR_VERSION_MINOR, 0);
  fx_u32(buf + BT_HDR_HEADER_BYTES, FX_HDR);
  fx_u32(buf + BT_HDR_TOTAL_BYTES, (uint32_t)total);
  fx_u32(buf + BT_HDR_BOOM_COUNT, s->n_booms);
  fx_u32(buf + BT_HDR_PAIR_COUNT, np);
  fx_u64(buf + BT_HDR_SPACECRAFT_HASH, 0x0123456789ABCDEFull);
  fx_f64(buf + BT_HDR_FUEL_FRACTION, FX_FUEL);
  fx_f64(buf + BT_HDR_TOTAL_MASS, FX_MASS);
  fx_f64(buf + BT_HDR_BUDGET_TILT, 1e-4);
  fx_f64(buf + BT_HDR_BUDGET_CM, 1e-6);
  fx_f64(buf + BT_HDR_BUDGET_INERTIA, 1e-7);
  fx_f64(buf + BT_HDR_BUDGET_PAIR_TILT, 2e-4);
  fx_u32(buf + BT_HDR_BUDGET_SAMPLES, 4096);
  for (i = 0; i < 3; i++) fx_f64(buf + BT_HDR_INTACT_CM + 8 * i, fx_cm0[i]);
  for (i = 0; i < 6; i++) fx_f64(buf + BT_HDR_INTACT_INERTIA + 8 * i, fx_j0[i]);
  fx_f64(buf + BT_HDR_INTACT_TILT, FX_TX0);
  fx_f64(buf + BT_HDR_INTACT_TILT + 8, FX_TY0);
  memcpy(buf + BT_HDR_SPACECRAFT_NAME, "fixture", 7);
  memcpy(buf + BT_HDR_GENERATOR_VERSION, "fixture.h 1", 11);
  at = FX_HDR + BT_DIR_ENTRY_BYTES * ns;
  for (i = 0; i < ns; i++) {
    uint32_t size = i < s->n_booms ? fx_boom_bytes(s) : fx_pair_bytes();
    fx_u32(buf + FX_HDR + BT_DIR_ENTRY_BYTES * i + BT_DIR_OFFSET, at);
    fx_u32(buf + FX_HDR + BT_DIR_ENTRY_BYTES * i + BT_DIR_SIZE, size);
    if (i < s->n_booms)
      fx_write_boom(buf + at, s, i);
    else
      fx_write_pair(buf + at, i == s->n_booms ? BT_MODE_SEVERED : BT_MODE_UNDEPLOYED);
    at += size;
  }
  fx_fix_crc(buf, total);
  return total;
}

/* The default fixture built into `buf` and loaded into `t`, for a cmocka
 * group set-up: returns 0 on success (cmocka's convention). */
static inline int fx_load_default(bt_table *t, unsigned char *buf, size_t cap) {
  const size_t n = fx_build(buf, cap, &fx_default);
  return n == 0 || bt_table_load(t, buf, n) != BT_OK;
}

#endif
