/* Loading a table: validate every byte the evaluators will ever read, then
 * record where things are.  After BT_OK, evaluation code may read any
 * offset recorded here without further checks; that is why every count is
 * bounded and every offset is checked against the length first.  Checks
 * run in the order of FORMAT.md sec. 6 so each defect has one code. */
#include <math.h>

#include "bt_internal.h"

static const unsigned char bt_magic[8] = {0x42, 0x54, 0x41, 0x42, 0x0D, 0x0A, 0x1A, 0x0A};

static int fail(bt_table *t, int code, uint64_t off, int32_t section, int32_t curve) {
  t->loaded = 0;
  t->fail_offset = (uint32_t)off;
  t->fail_section = section;
  t->fail_curve = curve;
  return code;
}

/* NUL-terminated inside the field, zero bytes after the terminator. */
static int text_ok(const unsigned char *p, uint32_t n) {
  uint32_t i, end = n;
  for (i = 0; i < n; i++)
    if (p[i] == 0) {
      end = i;
      break;
    }
  if (end == n) return 0;
  for (i = end; i < n; i++)
    if (p[i] != 0) return 0;
  return 1;
}

static int check_header(bt_table *t) {
  const unsigned char *p = t->bytes;
  uint32_t off;
  t->boom_count = bt_rd_u32(p + 20);
  t->pair_count = bt_rd_u32(p + 24);
  if (t->boom_count < 1u || t->boom_count > BT_MAX_BOOMS) return fail(t, BT_E_COUNT, 20, -1, -1);
  if (t->pair_count > BT_MAX_PAIRS) return fail(t, BT_E_COUNT, 24, -1, -1);
  if (bt_rd_u32(p + 28) & BT_FLAGS_MUST_UNDERSTAND) return fail(t, BT_E_RESERVED, 28, -1, -1);
  if (bt_rd_u32(p + 92) != 0u) return fail(t, BT_E_RESERVED, 92, -1, -1);
  if (bt_rd_u64(p + 184) != 0u) return fail(t, BT_E_RESERVED, 184, -1, -1);
  for (off = 40; off < 184; off += 8) {
    if (off == 88) continue; /* u32 samples + u32 reserved */
    if (!isfinite(bt_rd_f64(p + off))) return fail(t, BT_E_NONFINITE, off, -1, -1);
  }
  t->spacecraft_hash = bt_rd_u64(p + 32);
  t->fuel_fraction = bt_rd_f64(p + 40);
  t->total_mass_kg = bt_rd_f64(p + 48);
  t->budget.tilt_deg = bt_rd_f64(p + 56);
  t->budget.cm_m = bt_rd_f64(p + 64);
  t->budget.inertia_rel = bt_rd_f64(p + 72);
  t->budget.pair_tilt_deg = bt_rd_f64(p + 80);
  t->budget.samples = bt_rd_u32(p + 88);
  if (!(t->fuel_fraction >= 0.0 && t->fuel_fraction <= 1.0)) return fail(t, BT_E_RANGE, 40, -1, -1);
  if (!(t->total_mass_kg > 0.0)) return fail(t, BT_E_RANGE, 48, -1, -1);
  for (off = 56; off < 88; off += 8)
    if (bt_rd_f64(p + off) < 0.0) return fail(t, BT_E_RANGE, off, -1, -1);
  for (off = 0; off < 3; off++) t->intact_cm_m[off] = bt_rd_f64(p + 96 + 8 * off);
  for (off = 0; off < 6; off++) t->intact_inertia[off] = bt_rd_f64(p + 120 + 8 * off);
  for (off = 0; off < 2; off++) t->intact_tilt[off] = bt_rd_f64(p + 168 + 8 * off);
  if (!text_ok(p + 192, BT_NAME_BYTES)) return fail(t, BT_E_STRING, 192, -1, -1);
  if (!text_ok(p + 256, BT_VERSION_BYTES)) return fail(t, BT_E_STRING, 256, -1, -1);
  t->spacecraft_name = (const char *)(p + 192);
  t->generator_version = (const char *)(p + 256);
  return BT_OK;
}

/* n float64 at off: finite (NONFINITE), strictly increasing (KNOTS); when
 * span > 0 (knots, grid nodes), first == 0, last == span exactly and steps
 * >= BT_MIN_SPACING_M, which keeps every slope and cubic finite (KNOTS). */
static int check_nodes(bt_table *t, uint32_t off, uint32_t n, double span, int32_t sec) {
  uint32_t k;
  double prev = 0.0;
  for (k = 0; k < n; k++) {
    double x = bt_rd_f64(t->bytes + off + 8u * k);
    if (!isfinite(x)) return fail(t, BT_E_NONFINITE, off + 8u * k, sec, -1);
    if (k > 0 && !(x > prev)) return fail(t, BT_E_KNOTS, off + 8u * k, sec, -1);
    if (k > 0 && span > 0.0 && !(x - prev >= BT_MIN_SPACING_M))
      return fail(t, BT_E_KNOTS, off + 8u * k, sec, -1);
    prev = x;
  }
  if (span > 0.0 && (bt_rd_f64(t->bytes + off) != 0.0 || prev != span))
    return fail(t, BT_E_KNOTS, off, sec, -1);
  return BT_OK;
}

static int check_floats(bt_table *t, uint32_t off, uint32_t count, int32_t sec) {
  uint32_t i;
  for (i = 0; i < count; i++)
    if (!isfinite(bt_rd_f32(t->bytes + off + 4u * i)))
      return fail(t, BT_E_NONFINITE, off + 4u * i, sec, -1);
  return BT_OK;
}

static int check_boom(bt_table *t, uint32_t i, uint32_t off, uint32_t size) {
  bt_boom_view *b = &t->boom[i];
  const unsigned char *p = t->bytes + off;
  int32_t sec = (int32_t)i;
  int rc, m, q;
  uint32_t k;
  double r;
  if (size < BT_BOOM_FIXED) return fail(t, BT_E_SIZE_MISMATCH, off, sec, -1);
  b->n_knots = bt_rd_u32(p);
  b->n_parts = bt_rd_u32(p + 4);
  if (b->n_knots < 2u || b->n_knots > BT_MAX_KNOTS) return fail(t, BT_E_COUNT, off, sec, -1);
  if (b->n_parts > BT_MAX_PARTS) return fail(t, BT_E_COUNT, off + 4u, sec, -1);
  if ((uint64_t)BT_BOOM_FIXED + 8u * b->n_parts + 200u * b->n_knots != size)
    return fail(t, BT_E_SIZE_MISMATCH, off, sec, -1);
  if (bt_rd_u32(p + 8) != 0u || bt_rd_u32(p + 12) != 0u)
    return fail(t, BT_E_RESERVED, off + 8u, sec, -1);
  for (k = 0; k < 4; k++)
    if (!isfinite(bt_rd_f64(p + 16 + 8 * k)))
      return fail(t, BT_E_NONFINITE, off + 16u + 8u * k, sec, -1);
  b->length_m = bt_rd_f64(p + 16);
  for (k = 0; k < 3; k++) b->attachment_m[k] = bt_rd_f64(p + 24 + 8 * k);
  r = hypot(b->attachment_m[0], b->attachment_m[1]);
  if (!(b->length_m > 0.0 && b->length_m <= BT_MAX_LENGTH_M))
    return fail(t, BT_E_RANGE, off + 16u, sec, -1);
  if (!(r > 0.0) || !isfinite(r)) return fail(t, BT_E_RANGE, off + 24u, sec, -1);
  b->u[0] = b->attachment_m[0] / r;
  b->u[1] = b->attachment_m[1] / r;
  b->u[2] = 0.0;
  b->v[0] = -b->u[1];
  b->v[1] = b->u[0];
  b->v[2] = 0.0;
  for (m = 0; m < BT_MODE_COUNT; m++)
    for (q = 0; q < BT_Q_COUNT; q++) {
      int8_t f = (int8_t)p[48 + m * BT_Q_COUNT + q];
      if (f < -1 || f > 1)
        return fail(t, BT_E_RANGE, off + 48u + (uint32_t)(m * BT_Q_COUNT + q), sec,
                    m * BT_Q_COUNT + q);
      b->monotone[m][q] = f;
    }
  b->section_offset = off;
  b->section_bytes = size;
  b->parts_offset = off + BT_BOOM_FIXED;
  b->knots_offset = b->parts_offset + 8u * b->n_parts;
  b->coef_offset = b->knots_offset + 8u * b->n_knots;
  /* Part ends: finite, strictly increasing, inside (0, L]. */
  if ((rc = check_nodes(t, b->parts_offset, b->n_parts, 0.0, sec)) != BT_OK) return rc;
  if (b->n_parts > 0 && (!(bt_rd_f64(t->bytes + b->parts_offset) > 0.0) ||
                         bt_rd_f64(t->bytes + b->knots_offset - 8u) > b->length_m))
    return fail(t, BT_E_KNOTS, b->parts_offset, sec, -1);
  if ((rc = check_nodes(t, b->knots_offset, b->n_knots, b->length_m, sec)) != BT_OK) return rc;
  if ((rc = check_floats(t, b->coef_offset, 48u * b->n_knots, sec)) != BT_OK) return rc;
  for (m = 0; m < BT_MODE_COUNT; m++)
    for (q = 0; q < BT_Q_COUNT; q++) {
      int32_t c = m * BT_Q_COUNT + q;
      uint32_t co = bt_coef_at(b, m, q, 0);
      long bad;
      if (q == BT_Q_PHI &&
          (b->monotone[m][q] != -1 || bt_rd_f32(t->bytes + co + 8u * (b->n_knots - 1u)) != 0.0))
        return fail(t, BT_E_PHI_CURVE, co, sec, c);
      if (b->monotone[m][q] == 0) continue;
      bad = bt_check_monotone(t->bytes + b->knots_offset, t->bytes + co, b->n_knots,
                              b->monotone[m][q]);
      if (bad >= 0) return fail(t, BT_E_NOT_MONOTONE, co + 8u * (uint32_t)bad, sec, c);
    }
  return BT_OK;
}

static int check_pair(bt_table *t, uint32_t i, uint32_t off, uint32_t size) {
  bt_pair_view *pv = &t->pair[i];
  const unsigned char *p = t->bytes + off;
  int32_t sec = 100 + (int32_t)i;
  uint32_t j;
  int rc;
  if (size < BT_PAIR_FIXED) return fail(t, BT_E_SIZE_MISMATCH, off, sec, -1);
  pv->boom_i = bt_rd_u32(p);
  pv->boom_j = bt_rd_u32(p + 4);
  pv->mode_i = bt_rd_u32(p + 8);
  pv->mode_j = bt_rd_u32(p + 12);
  pv->n_i = bt_rd_u32(p + 16);
  pv->n_j = bt_rd_u32(p + 20);
  if (!(pv->boom_i < pv->boom_j && pv->boom_j < t->boom_count))
    return fail(t, BT_E_RANGE, off, sec, -1);
  if (pv->mode_i >= BT_MODE_COUNT || pv->mode_j >= BT_MODE_COUNT)
    return fail(t, BT_E_RANGE, off + 8u, sec, -1);
  if (pv->n_i < 2u || pv->n_i > BT_MAX_GRID || pv->n_j < 2u || pv->n_j > BT_MAX_GRID)
    return fail(t, BT_E_COUNT, off + 16u, sec, -1);
  if ((uint64_t)BT_PAIR_FIXED + 8u * (pv->n_i + pv->n_j) +
          16u * (uint64_t)BT_PQ_COUNT * pv->n_i * pv->n_j !=
      size)
    return fail(t, BT_E_SIZE_MISMATCH, off, sec, -1);
  pv->section_offset = off;
  pv->section_bytes = size;
  pv->xi_offset = off + BT_PAIR_FIXED;
  pv->xj_offset = pv->xi_offset + 8u * pv->n_i;
  pv->d_offset = pv->xj_offset + 8u * pv->n_j;
  if ((rc = check_nodes(t, pv->xi_offset, pv->n_i, t->boom[pv->boom_i].length_m, sec)) != BT_OK)
    return rc;
  if ((rc = check_nodes(t, pv->xj_offset, pv->n_j, t->boom[pv->boom_j].length_m, sec)) != BT_OK)
    return rc;
  if ((rc = check_floats(t, pv->d_offset, 4u * BT_PQ_COUNT * pv->n_i * pv->n_j, sec)) != BT_OK)
    return rc;
  for (j = 0; j < i; j++) {
    const bt_pair_view *o = &t->pair[j];
    if (o->boom_i == pv->boom_i && o->boom_j == pv->boom_j && o->mode_i == pv->mode_i &&
        o->mode_j == pv->mode_j)
      return fail(t, BT_E_DUPLICATE_PAIR, off, sec, -1);
  }
  return BT_OK;
}

/* Directory: entries name sections that tile [dir end, CRC) in order. */
static int check_sections(bt_table *t) {
  uint32_t n = t->boom_count + t->pair_count, i;
  uint64_t body_end = t->size - 4u, at = (uint64_t)t->header_bytes + BT_DIR_ENTRY * n;
  if (at > body_end) return fail(t, BT_E_SIZE_MISMATCH, t->header_bytes, -1, -1);
  for (i = 0; i < n; i++) {
    const unsigned char *e = t->bytes + t->header_bytes + BT_DIR_ENTRY * i;
    uint32_t off = bt_rd_u32(e), size = bt_rd_u32(e + 4);
    int32_t sec = i < t->boom_count ? (int32_t)i : 100 + (int32_t)(i - t->boom_count);
    int rc;
    if (off != at || size > body_end - at)
      return fail(t, BT_E_SIZE_MISMATCH, t->header_bytes + BT_DIR_ENTRY * i, sec, -1);
    rc = i < t->boom_count ? check_boom(t, i, off, size)
                           : check_pair(t, i - t->boom_count, off, size);
    if (rc != BT_OK) return rc;
    at += size;
  }
  if (at != body_end) return fail(t, BT_E_SIZE_MISMATCH, (uint32_t)at, -1, -1);
  return BT_OK;
}

int bt_table_load(bt_table *t, const void *buf, size_t len) {
  const unsigned char *p = (const unsigned char *)buf;
  uint32_t total;
  int rc;
  if (t == NULL) return BT_E_NULL;
  memset(t, 0, sizeof *t);
  t->fail_section = -1;
  t->fail_curve = -1;
  if (p == NULL) return BT_E_NULL;
  t->bytes = p;
  if (len < 8) return fail(t, BT_E_TRUNCATED, len, -1, -1);
  if (memcmp(p, bt_magic, 8) != 0) return fail(t, BT_E_BAD_MAGIC, 0, -1, -1);
  if (len < 20) return fail(t, BT_E_TRUNCATED, len, -1, -1);
  t->version_major = bt_rd_u16(p + 8);
  t->version_minor = bt_rd_u16(p + 10);
  if (t->version_major != BT_FORMAT_MAJOR) return fail(t, BT_E_VERSION, 8, -1, -1);
  t->header_bytes = bt_rd_u32(p + 12);
  total = bt_rd_u32(p + 16);
  if (t->header_bytes < BT_HDR_BYTES_V1 || t->header_bytes > BT_HDR_BYTES_MAX ||
      t->header_bytes % 8u != 0u)
    return fail(t, BT_E_SIZE_MISMATCH, 12, -1, -1);
  if (total < t->header_bytes + 4u) return fail(t, BT_E_SIZE_MISMATCH, 16, -1, -1);
  if (len < total) return fail(t, BT_E_TRUNCATED, len, -1, -1);
  if (len > total) return fail(t, BT_E_SIZE_MISMATCH, 16, -1, -1);
  t->size = total;
  t->crc32 = bt_rd_u32(p + total - 4u);
  if (bt_crc32(0, p, total - 4u) != t->crc32) return fail(t, BT_E_CRC, total - 4u, -1, -1);
  if ((rc = check_header(t)) != BT_OK) return rc;
  if ((rc = check_sections(t)) != BT_OK) return rc;
  t->loaded = BT_TABLE_LOADED;
  return BT_OK;
}
