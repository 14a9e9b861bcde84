/* Loading a table: validate every byte the evaluators will ever read, then
 * record where things are.  After BT_OK, evaluation code may read any
 * offset recorded here without further checks; that is why every count is
 * bounded and every offset is checked against the length first.  Checks
 * run in the order of FORMAT.md sec. 6 so each defect has one code.  Every
 * offset comes from lib/bt_format.h. */
#include <math.h>

#include "bt_internal.h"

static const unsigned char bt_magic[BT_MAGIC_BYTES] = BT_MAGIC_INIT;

/* Records where the load failed; returns `code`. */
static int fail(bt_table *t, int code, uint64_t off, uint32_t section, uint32_t index,
                uint32_t curve) {
  t->loaded = 0;
  t->fail_offset = (uint32_t)off;
  t->fail_section = section;
  t->fail_index = index;
  t->fail_mode = curve == BT_NO_INDEX ? BT_NO_INDEX : curve / (uint32_t)BT_Q_COUNT;
  t->fail_quantity = curve == BT_NO_INDEX ? BT_NO_INDEX : curve % (uint32_t)BT_Q_COUNT;
  return code;
}
static int fail_header(bt_table *t, int code, uint64_t off) {
  return fail(t, code, off, BT_SECTION_HEADER, BT_NO_INDEX, BT_NO_INDEX);
}

/* The section a node or float check belongs to. */
typedef struct where {
  uint32_t section, index;
} where;

static int fail_in(bt_table *t, int code, uint64_t off, where w) {
  return fail(t, code, off, w.section, w.index, BT_NO_INDEX);
}

/* NUL-terminated inside the field, zero bytes after the terminator. */
static int text_ok(const unsigned char *p, uint32_t n) {
  uint32_t i, end = n;
  for (i = 0; i < n && end == n; i++)
    if (p[i] == 0) end = i;
  if (end == n) return 0;
  for (i = end; i < n; i++)
    if (p[i] != 0) return 0;
  return 1;
}

/* The compact pair count (format 1.1): with BT_FLAG_COMPACT_PAIRS the
 * header holds it (1..BT_MAX_COMPACT) and a zero word after it.  Without
 * the flag the table has no compact sections, and header words past 320
 * are skipped as a 1.0 reader skips them. */
static int check_compact_count(bt_table *t) {
  const unsigned char *p = t->bytes;
  t->compact_count = 0u;
  if ((bti_rd_u32(p + BT_HDR_FLAGS) & BT_FLAG_COMPACT_PAIRS) == 0u) return BT_OK;
  if (t->header_bytes < BT_HDR_BYTES_V11)
    return fail_header(t, BT_E_SIZE_MISMATCH, BT_HDR_HEADER_BYTES);
  t->compact_count = bti_rd_u32(p + BT_HDR_COMPACT_COUNT);
  if (t->compact_count < 1u || t->compact_count > BT_MAX_COMPACT)
    return fail_header(t, BT_E_COUNT, BT_HDR_COMPACT_COUNT);
  if (bti_rd_u32(p + BT_HDR_RESERVED_V11) != 0u)
    return fail_header(t, BT_E_RESERVED, BT_HDR_RESERVED_V11);
  return BT_OK;
}

/* Counts, flags and reserved fields, then every f64 finite. */
static int check_header_words(bt_table *t) {
  const unsigned char *p = t->bytes;
  uint32_t off;
  int rc;
  t->boom_count = bti_rd_u32(p + BT_HDR_BOOM_COUNT);
  t->pair_count = bti_rd_u32(p + BT_HDR_PAIR_COUNT);
  if (t->boom_count < 1u || t->boom_count > BT_MAX_BOOMS)
    return fail_header(t, BT_E_COUNT, BT_HDR_BOOM_COUNT);
  if (t->pair_count > BT_MAX_PAIRS) return fail_header(t, BT_E_COUNT, BT_HDR_PAIR_COUNT);
  if ((rc = check_compact_count(t)) != BT_OK) return rc;
  if (bti_rd_u32(p + BT_HDR_FLAGS) & BT_FLAGS_MUST_UNDERSTAND & ~BT_FLAGS_KNOWN)
    return fail_header(t, BT_E_RESERVED, BT_HDR_FLAGS);
  if (bti_rd_u32(p + BT_HDR_RESERVED_U32) != 0u)
    return fail_header(t, BT_E_RESERVED, BT_HDR_RESERVED_U32);
  if (bti_rd_u64(p + BT_HDR_RESERVED_U64) != 0u)
    return fail_header(t, BT_E_RESERVED, BT_HDR_RESERVED_U64);
  /* The f64 fields run from the fuel fraction to the intact tilt; the one
   * 8-byte word between them that is not an f64 holds samples + reserved. */
  for (off = BT_HDR_FUEL_FRACTION; off < BT_HDR_RESERVED_U64; off += 8u) {
    if (off == BT_HDR_BUDGET_SAMPLES) continue;
    if (!bti_finite(bti_rd_f64(p + off))) return fail_header(t, BT_E_NONFINITE, off);
  }
  return BT_OK;
}

static int check_header(bt_table *t) {
  const unsigned char *p = t->bytes;
  uint32_t off, i;
  int rc;
  if ((rc = check_header_words(t)) != BT_OK) return rc;
  t->spacecraft_hash = bti_rd_u64(p + BT_HDR_SPACECRAFT_HASH);
  t->fuel_fraction = bti_rd_f64(p + BT_HDR_FUEL_FRACTION);
  t->total_mass_kg = bti_rd_f64(p + BT_HDR_TOTAL_MASS);
  t->budget.tilt_deg = bti_rd_f64(p + BT_HDR_BUDGET_TILT);
  t->budget.cm_m = bti_rd_f64(p + BT_HDR_BUDGET_CM);
  t->budget.inertia_rel = bti_rd_f64(p + BT_HDR_BUDGET_INERTIA);
  t->budget.pair_tilt_deg = bti_rd_f64(p + BT_HDR_BUDGET_PAIR_TILT);
  t->budget.samples = bti_rd_u32(p + BT_HDR_BUDGET_SAMPLES);
  if (!(t->fuel_fraction >= 0.0 && t->fuel_fraction <= 1.0))
    return fail_header(t, BT_E_RANGE, BT_HDR_FUEL_FRACTION);
  if (!(t->total_mass_kg > 0.0)) return fail_header(t, BT_E_RANGE, BT_HDR_TOTAL_MASS);
  for (off = BT_HDR_BUDGET_TILT; off <= BT_HDR_BUDGET_PAIR_TILT; off += 8u)
    if (bti_rd_f64(p + off) < 0.0) return fail_header(t, BT_E_RANGE, off);
  for (i = 0; i < 3; i++) t->intact_cm_m[i] = bti_rd_f64(p + BT_HDR_INTACT_CM + 8u * i);
  for (i = 0; i < 6; i++) t->intact_inertia[i] = bti_rd_f64(p + BT_HDR_INTACT_INERTIA + 8u * i);
  for (i = 0; i < 2; i++) t->intact_tilt[i] = bti_rd_f64(p + BT_HDR_INTACT_TILT + 8u * i);
  if (!text_ok(p + BT_HDR_SPACECRAFT_NAME, BT_NAME_BYTES))
    return fail_header(t, BT_E_STRING, BT_HDR_SPACECRAFT_NAME);
  if (!text_ok(p + BT_HDR_GENERATOR_VERSION, BT_VERSION_BYTES))
    return fail_header(t, BT_E_STRING, BT_HDR_GENERATOR_VERSION);
  t->spacecraft_name = (const char *)(p + BT_HDR_SPACECRAFT_NAME);
  t->generator_version = (const char *)(p + BT_HDR_GENERATOR_VERSION);
  return BT_OK;
}

/* n float64 at off: finite (NONFINITE), strictly increasing (KNOTS); when
 * span > 0 (knots, grid nodes), first == 0, last == span exactly and steps
 * >= BT_MIN_SPACING_M, which keeps every slope and cubic finite (KNOTS). */
static int check_nodes(bt_table *t, uint32_t off, uint32_t n, double span, where w) {
  uint32_t k;
  double prev = 0.0;
  for (k = 0; k < n; k++) {
    const double x = bti_rd_f64(t->bytes + off + 8u * k);
    if (!bti_finite(x)) return fail_in(t, BT_E_NONFINITE, off + 8u * k, w);
    if (k > 0 && !(x > prev)) return fail_in(t, BT_E_KNOTS, off + 8u * k, w);
    if (k > 0 && span > 0.0 && !(x - prev >= BT_MIN_SPACING_M))
      return fail_in(t, BT_E_KNOTS, off + 8u * k, w);
    prev = x;
  }
  if (span > 0.0 && (bti_rd_f64(t->bytes + off) != 0.0 || prev != span))
    return fail_in(t, BT_E_KNOTS, off, w);
  return BT_OK;
}

/* count float32 at off, all finite.  A binary32 is NaN or infinite exactly
 * when its 8 exponent bits are all ones.  First two at a time on the raw
 * 64-bit word (no conversion, no branch): adding 2^23 to a 32-bit lane
 * masked to its exponent sets the lane's top bit exactly when the exponent
 * is all ones, and cannot carry into the next lane.  Only a table that
 * fails looks again, one float at a time, for the offset to report. */
static int check_floats(bt_table *t, uint32_t off, uint32_t count, where w) {
  const unsigned char *p = t->bytes + off;
  const uint64_t exp2 = 0x7F8000007F800000u, one2 = 0x0080000000800000u;
  uint64_t bad = 0;
  uint32_t i;
  for (i = 0; i + 2u <= count; i += 2u) bad |= ((bti_rd_u64(p + 4u * i) & exp2) + one2);
  if (i < count) bad |= ((uint64_t)(bti_rd_u32(p + 4u * i) & 0x7F800000u) + 0x00800000u);
  if ((bad & 0x8000000080000000u) == 0u) return BT_OK;
  for (i = 0; i < count; i++)
    if ((bti_rd_u32(p + 4u * i) & 0x7F800000u) == 0x7F800000u) break;
  return fail_in(t, BT_E_NONFINITE, off + 4u * i, w);
}

/* The fixed part of boom section i: counts against the section size,
 * reserved words, length, attachment (and the tilt frame from it). */
static int check_boom_fixed(bt_table *t, uint32_t i, uint32_t off, uint32_t size) {
  bt_boom_view *b = &t->boom[i];
  const unsigned char *p = t->bytes + off;
  const where w = {BT_SECTION_BOOM, i};
  uint32_t k;
  double r;
  if (size < BT_BOOM_FIXED_BYTES) return fail_in(t, BT_E_SIZE_MISMATCH, off, w);
  b->n_knots = bti_rd_u32(p + BT_BOOM_N_KNOTS);
  b->n_parts = bti_rd_u32(p + BT_BOOM_N_PARTS);
  if (b->n_knots < 2u || b->n_knots > BT_MAX_KNOTS)
    return fail_in(t, BT_E_COUNT, off + BT_BOOM_N_KNOTS, w);
  if (b->n_parts > BT_MAX_PARTS) return fail_in(t, BT_E_COUNT, off + BT_BOOM_N_PARTS, w);
  if (bt_fmt_boom_bytes(b->n_knots, b->n_parts) != size)
    return fail_in(t, BT_E_SIZE_MISMATCH, off, w);
  if (bti_rd_u32(p + BT_BOOM_RESERVED) != 0u || bti_rd_u32(p + BT_BOOM_RESERVED + 4u) != 0u)
    return fail_in(t, BT_E_RESERVED, off + BT_BOOM_RESERVED, w);
  for (k = 0; k < 4; k++) /* length and attachment: four f64 in a row */
    if (!bti_finite(bti_rd_f64(p + BT_BOOM_LENGTH + 8u * k)))
      return fail_in(t, BT_E_NONFINITE, off + BT_BOOM_LENGTH + 8u * k, w);
  b->length_m = bti_rd_f64(p + BT_BOOM_LENGTH);
  for (k = 0; k < 3; k++) b->attachment_m[k] = bti_rd_f64(p + BT_BOOM_ATTACHMENT + 8u * k);
  r = hypot(b->attachment_m[0], b->attachment_m[1]);
  if (!(b->length_m > 0.0 && b->length_m <= BT_MAX_LENGTH_M))
    return fail_in(t, BT_E_RANGE, off + BT_BOOM_LENGTH, w);
  /* hypot of two finite values is finite or +inf; +inf fails here too */
  if (!(r > 0.0) || !bti_finite(r)) return fail_in(t, BT_E_RANGE, off + BT_BOOM_ATTACHMENT, w);
  b->u[0] = b->attachment_m[0] / r;
  b->u[1] = b->attachment_m[1] / r;
  b->u[2] = 0.0;
  b->v[0] = -b->u[1];
  b->v[1] = b->u[0];
  b->v[2] = 0.0;
  b->section_offset = off;
  b->section_bytes = size;
  b->parts_offset = off + bt_fmt_boom_parts();
  b->knots_offset = off + bt_fmt_boom_knots(b->n_parts);
  b->coef_offset = off + bt_fmt_boom_coefs(b->n_parts, b->n_knots);
  return BT_OK;
}

/* Monotone flags: -1, 0 or +1 for every curve. */
static int check_flags(bt_table *t, uint32_t i) {
  bt_boom_view *b = &t->boom[i];
  const uint32_t at = b->section_offset + BT_BOOM_MONOTONE;
  uint32_t c;
  for (c = 0; c < BT_CURVES_PER_BOOM; c++) {
    const int8_t f = (int8_t)t->bytes[at + c];
    if (f < -1 || f > 1) return fail(t, BT_E_RANGE, at + c, BT_SECTION_BOOM, i, c);
    b->monotone[c / BT_Q_COUNT][c % BT_Q_COUNT] = f;
  }
  return BT_OK;
}

/* Curve c of boom i: PHI's flag and end value, then the monotone rules. */
static int check_curve(bt_table *t, uint32_t i, uint32_t c) {
  const bt_boom_view *b = &t->boom[i];
  const uint32_t mode = c / BT_Q_COUNT, q = c % BT_Q_COUNT;
  const uint32_t co = bti_coef_at(b, mode, q, 0);
  const int sign = b->monotone[mode][q];
  uint32_t bad;
  if (q == BT_Q_PHI &&
      (sign != -1 || bti_rd_f32(t->bytes + bti_coef_at(b, mode, q, b->n_knots - 1u)) != 0.0))
    return fail(t, BT_E_PHI_CURVE, co, BT_SECTION_BOOM, i, c);
  if (sign == 0) return BT_OK;
  bad = bti_check_monotone(t->bytes + b->knots_offset, t->bytes + co, b->n_knots, sign);
  if (bad != BT_NO_INDEX)
    return fail(t, BT_E_NOT_MONOTONE, co + BT_KNOT_COEF_BYTES * bad, BT_SECTION_BOOM, i, c);
  return BT_OK;
}

/* Boom section i at [off, off + size). */
static int check_boom(bt_table *t, uint32_t i, uint32_t off, uint32_t size) {
  const bt_boom_view *b = &t->boom[i];
  const where w = {BT_SECTION_BOOM, i};
  uint32_t c;
  int rc;
  if ((rc = check_boom_fixed(t, i, off, size)) != BT_OK) return rc;
  if ((rc = check_flags(t, i)) != BT_OK) return rc;
  /* Part ends: finite, strictly increasing, inside (0, L]. */
  if ((rc = check_nodes(t, b->parts_offset, b->n_parts, 0.0, w)) != BT_OK) return rc;
  if (b->n_parts > 0 && (!(bti_rd_f64(t->bytes + b->parts_offset) > 0.0) ||
                         bti_rd_f64(t->bytes + b->knots_offset - 8u) > b->length_m))
    return fail_in(t, BT_E_KNOTS, b->parts_offset, w);
  if ((rc = check_nodes(t, b->knots_offset, b->n_knots, b->length_m, w)) != BT_OK) return rc;
#ifndef BT_NO_SEG_INDEX
  bti_seg_index(t, i); /* left unset under BT_NO_SEG_INDEX: never read */
#endif
  rc = check_floats(t, b->coef_offset, 2u * BT_CURVES_PER_BOOM * b->n_knots, w);
  if (rc != BT_OK) return rc;
  for (c = 0; c < BT_CURVES_PER_BOOM; c++)
    if ((rc = check_curve(t, i, c)) != BT_OK) return rc;
  return BT_OK;
}

/* Booms and modes, the 16 leading bytes a pair and a compact pair section
 * share: boom_i < boom_j < B, both modes valid. */
static int check_ids(bt_table *t, uint32_t off, where w, uint32_t id[4]) {
  uint32_t k;
  for (k = 0; k < 4; k++) id[k] = bti_rd_u32(t->bytes + off + 4u * k);
  if (!(id[0] < id[1] && id[1] < t->boom_count)) return fail_in(t, BT_E_RANGE, off, w);
  if (!bti_mode_ok(id[2]) || !bti_mode_ok(id[3]))
    return fail_in(t, BT_E_RANGE, off + BT_PAIR_MODE_I, w);
  return BT_OK;
}

/* A section of directory entries [first, e) with the same booms and modes
 * as the section at off (the ids are validated words, so bytes compare). */
static int duplicate(bt_table *t, uint32_t first, uint32_t e, uint32_t off, where w) {
  uint32_t k;
  for (k = first; k < e; k++) {
    const uint32_t o = bti_rd_u32(t->bytes + t->header_bytes + BT_DIR_ENTRY_BYTES * k);
    if (memcmp(t->bytes + o, t->bytes + off, 16u) == 0)
      return fail_in(t, BT_E_DUPLICATE_PAIR, off, w);
  }
  return BT_OK;
}

/* The fixed part of pair section i: booms, modes, node counts, size. */
static int check_pair_fixed(bt_table *t, uint32_t i, uint32_t off, uint32_t size) {
  bt_pair_view *pv = &t->pair[i];
  const unsigned char *p = t->bytes + off;
  const where w = {BT_SECTION_PAIR, i};
  uint32_t id[4];
  int rc;
  if (size < BT_PAIR_FIXED_BYTES) return fail_in(t, BT_E_SIZE_MISMATCH, off, w);
  if ((rc = check_ids(t, off, w, id)) != BT_OK) return rc;
  pv->boom_i = id[0];
  pv->boom_j = id[1];
  pv->mode_i = id[2];
  pv->mode_j = id[3];
  pv->n_i = bti_rd_u32(p + BT_PAIR_N_I);
  pv->n_j = bti_rd_u32(p + BT_PAIR_N_J);
  if (pv->n_i < 2u || pv->n_i > BT_MAX_GRID || pv->n_j < 2u || pv->n_j > BT_MAX_GRID)
    return fail_in(t, BT_E_COUNT, off + BT_PAIR_N_I, w);
  if (bt_fmt_pair_bytes(pv->n_i, pv->n_j) != size) return fail_in(t, BT_E_SIZE_MISMATCH, off, w);
  pv->section_offset = off;
  pv->section_bytes = size;
  pv->xi_offset = off + bt_fmt_pair_xi();
  pv->xj_offset = off + bt_fmt_pair_xj(pv->n_i);
  pv->d_offset = off + bt_fmt_pair_data(pv->n_i, pv->n_j);
  return BT_OK;
}

/* Pair section i at [off, off + size). */
static int check_pair(bt_table *t, uint32_t i, uint32_t off, uint32_t size) {
  const bt_pair_view *pv = &t->pair[i];
  const where w = {BT_SECTION_PAIR, i};
  int rc;
  if ((rc = check_pair_fixed(t, i, off, size)) != BT_OK) return rc;
  if ((rc = check_nodes(t, pv->xi_offset, pv->n_i, t->boom[pv->boom_i].length_m, w)) != BT_OK)
    return rc;
  if ((rc = check_nodes(t, pv->xj_offset, pv->n_j, t->boom[pv->boom_j].length_m, w)) != BT_OK)
    return rc;
  rc = check_floats(t, pv->d_offset, 4u * (uint32_t)BT_PQ_COUNT * pv->n_i * pv->n_j, w);
  if (rc != BT_OK) return rc;
  return duplicate(t, t->boom_count, t->boom_count + i, off, w);
}

/* Compact pair section c at [off, off + size): booms, modes, rank, the
 * reserved word, size against the two booms' knot counts, finite terms,
 * no duplicate.  Every term is a Hermite curve of finite float32 data on
 * validated knots, so each u, v and sum of BT_MAX_RANK products is finite. */
static int check_compact(bt_table *t, uint32_t c, uint32_t off, uint32_t size) {
  bt_compact_view *cv = &t->compact[c];
  const where w = {BT_SECTION_COMPACT, c};
  const uint32_t first = t->boom_count + t->pair_count;
  uint32_t id[4];
  int rc;
  if (size < BT_CPAIR_FIXED_BYTES) return fail_in(t, BT_E_SIZE_MISMATCH, off, w);
  if ((rc = check_ids(t, off, w, id)) != BT_OK) return rc;
  cv->rank = bti_rd_u32(t->bytes + off + BT_CPAIR_RANK);
  if (cv->rank > BT_MAX_RANK) return fail_in(t, BT_E_COUNT, off + BT_CPAIR_RANK, w);
  if (bti_rd_u32(t->bytes + off + BT_CPAIR_RESERVED) != 0u)
    return fail_in(t, BT_E_RESERVED, off + BT_CPAIR_RESERVED, w);
  if (bt_fmt_compact_bytes(cv->rank, t->boom[id[0]].n_knots, t->boom[id[1]].n_knots) != size)
    return fail_in(t, BT_E_SIZE_MISMATCH, off, w);
  cv->boom_i = (uint8_t)id[0];
  cv->boom_j = (uint8_t)id[1];
  cv->mode_i = (uint8_t)id[2];
  cv->mode_j = (uint8_t)id[3];
  cv->section_offset = off;
  cv->section_bytes = size;
  rc = check_floats(t, off + BT_CPAIR_FIXED_BYTES, (size - BT_CPAIR_FIXED_BYTES) / 4u, w);
  if (rc != BT_OK) return rc;
  return duplicate(t, first, first + c, off, w);
}

/* Section i of the directory: boom, pair or compact pair. */
static int check_section(bt_table *t, uint32_t i, uint32_t off, uint32_t size) {
  const uint32_t np = t->boom_count + t->pair_count;
  if (i < t->boom_count) return check_boom(t, i, off, size);
  if (i < np) return check_pair(t, i - t->boom_count, off, size);
  return check_compact(t, i - np, off, size);
}

static where section_of(const bt_table *t, uint32_t i) {
  const uint32_t np = t->boom_count + t->pair_count;
  where w;
  w.section = i < t->boom_count ? BT_SECTION_BOOM : i < np ? BT_SECTION_PAIR : BT_SECTION_COMPACT;
  w.index = i < t->boom_count ? i : i < np ? i - t->boom_count : i - np;
  return w;
}

/* Directory: entries name sections that tile [directory end, CRC) in
 * order, booms first, then pairs, then compact pairs. */
static int check_sections(bt_table *t) {
  const uint32_t n = t->boom_count + t->pair_count + t->compact_count;
  const uint64_t body_end = t->size - BT_CRC_BYTES;
  uint64_t at = (uint64_t)t->header_bytes + BT_DIR_ENTRY_BYTES * n;
  uint32_t i;
  if (at > body_end) return fail_header(t, BT_E_SIZE_MISMATCH, t->header_bytes);
  for (i = 0; i < n; i++) {
    const uint32_t entry = t->header_bytes + BT_DIR_ENTRY_BYTES * i;
    const uint32_t off = bti_rd_u32(t->bytes + entry + BT_DIR_OFFSET);
    const uint32_t size = bti_rd_u32(t->bytes + entry + BT_DIR_SIZE);
    int rc;
    if (off != at || size > body_end - at)
      return fail_in(t, BT_E_SIZE_MISMATCH, entry, section_of(t, i));
    rc = check_section(t, i, off, size);
    if (rc != BT_OK) return rc;
    at += size;
  }
  if (at != body_end) return fail_header(t, BT_E_SIZE_MISMATCH, at);
  return BT_OK;
}

/* Length, magic, version, sizes and CRC: everything before the fields. */
static int check_frame(bt_table *t, size_t len) {
  const unsigned char *p = t->bytes;
  uint32_t total;
  if (len < BT_MAGIC_BYTES) return fail_header(t, BT_E_TRUNCATED, len);
  if (memcmp(p, bt_magic, BT_MAGIC_BYTES) != 0) return fail_header(t, BT_E_BAD_MAGIC, 0);
  if (len < BT_HDR_FRAME_BYTES) return fail_header(t, BT_E_TRUNCATED, len);
  t->version_major = bti_rd_u16(p + BT_HDR_VERSION_MAJOR);
  t->version_minor = bti_rd_u16(p + BT_HDR_VERSION_MINOR);
  if (t->version_major != BT_FORMAT_MAJOR)
    return fail_header(t, BT_E_VERSION, BT_HDR_VERSION_MAJOR);
  t->header_bytes = bti_rd_u32(p + BT_HDR_HEADER_BYTES);
  total = bti_rd_u32(p + BT_HDR_TOTAL_BYTES);
  if (t->header_bytes < BT_HDR_BYTES_V1 || t->header_bytes > BT_HDR_BYTES_MAX ||
      t->header_bytes % BT_HDR_ALIGN != 0u)
    return fail_header(t, BT_E_SIZE_MISMATCH, BT_HDR_HEADER_BYTES);
  if (total < t->header_bytes + BT_CRC_BYTES)
    return fail_header(t, BT_E_SIZE_MISMATCH, BT_HDR_TOTAL_BYTES);
  if (len < total) return fail_header(t, BT_E_TRUNCATED, len);
  if (len > total) return fail_header(t, BT_E_SIZE_MISMATCH, BT_HDR_TOTAL_BYTES);
  t->size = total;
  t->crc32 = bti_rd_u32(p + total - BT_CRC_BYTES);
  if (bt_crc32(0, p, total - BT_CRC_BYTES) != t->crc32)
    return fail_header(t, BT_E_CRC, total - BT_CRC_BYTES);
  return BT_OK;
}

int bt_table_load(bt_table *t, const void *buf, size_t len) {
  int rc;
  if (t == NULL) return BT_E_NULL;
  memset(t, 0, sizeof *t);
  t->fail_section = BT_SECTION_HEADER;
  t->fail_index = t->fail_mode = t->fail_quantity = BT_NO_INDEX;
  if (buf == NULL) return BT_E_NULL;
  t->bytes = (const unsigned char *)buf;
  if ((rc = check_frame(t, len)) != BT_OK) return rc;
  if ((rc = check_header(t)) != BT_OK) return rc;
  if ((rc = check_sections(t)) != BT_OK) return rc;
  t->loaded = BT_TABLE_LOADED;
  return BT_OK;
}
