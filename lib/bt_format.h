/* bt_format.h — the byte layout of a boomtab table, format 1.x
 * (tables/FORMAT.md), written once for every program that reads or writes
 * table bytes: the loader (lib/table.c), the generator's writer
 * (gen/tables/table_write.cpp) and the test fixtures (tests/lib/fixture.h).
 *
 * Offsets are in bytes: header fields from the start of the table, section
 * fields from the start of their section.  Every value is little-endian.
 * Not installed and not part of the API: a reader of tables uses
 * bt_table_load and the bt_table view; this file is for the programs that
 * make or check the bytes themselves.  C99 and C++. */
#ifndef BT_FORMAT_H
#define BT_FORMAT_H

#include <stdint.h>

#include "boomtab.h"

/* ------------------------------------------------------------ framing */
#define BT_MAGIC_BYTES 8u /* "BTAB\r\n\x1a\n" */
#define BT_MAGIC_INIT \
  { 0x42, 0x54, 0x41, 0x42, 0x0D, 0x0A, 0x1A, 0x0A }
#define BT_CRC_BYTES 4u /* trailing CRC-32 of every byte before it */
#define BT_HDR_BYTES_V1 320u
#define BT_HDR_BYTES_V11 328u /* with the compact count (1.1) */
#define BT_HDR_BYTES_MAX 4096u
#define BT_HDR_ALIGN 8u /* header_bytes is a multiple of this */
#define BT_FLAGS_MUST_UNDERSTAND 0x0000FFFFu
#define BT_FLAG_COMPACT_PAIRS 0x00000001u    /* 1.1: compact pair sections follow the pairs */
#define BT_FLAGS_KNOWN BT_FLAG_COMPACT_PAIRS /* must-understand bits this reader knows */
#define BT_TEXT_BYTES 64u                    /* each text field, NUL included */

/* ------------------------------------------------------------ header (FORMAT.md sec. 2) */
#define BT_HDR_MAGIC 0u               /* u8[8] */
#define BT_HDR_VERSION_MAJOR 8u       /* u16 */
#define BT_HDR_VERSION_MINOR 10u      /* u16 */
#define BT_HDR_HEADER_BYTES 12u       /* u32: the directory starts here */
#define BT_HDR_TOTAL_BYTES 16u        /* u32: whole table, CRC included */
#define BT_HDR_BOOM_COUNT 20u         /* u32 */
#define BT_HDR_PAIR_COUNT 24u         /* u32 */
#define BT_HDR_FLAGS 28u              /* u32 */
#define BT_HDR_SPACECRAFT_HASH 32u    /* u64 */
#define BT_HDR_FUEL_FRACTION 40u      /* f64: first of the f64 fields */
#define BT_HDR_TOTAL_MASS 48u         /* f64 */
#define BT_HDR_BUDGET_TILT 56u        /* f64: first budget */
#define BT_HDR_BUDGET_CM 64u          /* f64 */
#define BT_HDR_BUDGET_INERTIA 72u     /* f64 */
#define BT_HDR_BUDGET_PAIR_TILT 80u   /* f64: last budget */
#define BT_HDR_BUDGET_SAMPLES 88u     /* u32 */
#define BT_HDR_RESERVED_U32 92u       /* u32, zero */
#define BT_HDR_INTACT_CM 96u          /* f64[3] */
#define BT_HDR_INTACT_INERTIA 120u    /* f64[6]: xx yy zz xy xz yz */
#define BT_HDR_INTACT_TILT 168u       /* f64[2]: tx ty; the last f64 field */
#define BT_HDR_RESERVED_U64 184u      /* u64, zero */
#define BT_HDR_SPACECRAFT_NAME 192u   /* text */
#define BT_HDR_GENERATOR_VERSION 256u /* text */
#define BT_HDR_FRAME_BYTES 20u        /* magic, versions and the two sizes */
#define BT_HDR_COMPACT_COUNT 320u     /* u32 (1.1, with BT_FLAG_COMPACT_PAIRS) */
#define BT_HDR_RESERVED_V11 324u      /* u32, zero */

/* ------------------------------------------------------------ directory */
#define BT_DIR_ENTRY_BYTES 8u /* per section: */
#define BT_DIR_OFFSET 0u      /* u32: section offset in the table */
#define BT_DIR_SIZE 4u        /* u32: section bytes */

/* ------------------------------------------------------------ boom section (sec. 3) */
#define BT_BOOM_N_KNOTS 0u      /* u32 */
#define BT_BOOM_N_PARTS 4u      /* u32 */
#define BT_BOOM_RESERVED 8u     /* u32[2], zero */
#define BT_BOOM_LENGTH 16u      /* f64 */
#define BT_BOOM_ATTACHMENT 24u  /* f64[3] */
#define BT_BOOM_MONOTONE 48u    /* i8[mode][quantity]: -1, 0, +1 */
#define BT_BOOM_FIXED_BYTES 72u /* then f64 part ends, f64 knots, coefficients */
#define BT_KNOT_COEF_BYTES 8u   /* one knot of one curve: f32 y, f32 dy/dX */
#define BT_CURVES_PER_BOOM ((uint32_t)BT_MODE_COUNT * (uint32_t)BT_Q_COUNT)

/* Curve (mode, quantity) in stored order, 0 .. BT_CURVES_PER_BOOM - 1. */
static inline uint32_t bt_fmt_curve(uint32_t mode, uint32_t quantity) {
  return mode * (uint32_t)BT_Q_COUNT + quantity;
}
/* Where the part ends, the knots and the coefficients start in a boom
 * section, and the section's size. */
static inline uint32_t bt_fmt_boom_parts(void) {
  return BT_BOOM_FIXED_BYTES;
}
static inline uint32_t bt_fmt_boom_knots(uint32_t n_parts) {
  return BT_BOOM_FIXED_BYTES + 8u * n_parts;
}
static inline uint32_t bt_fmt_boom_coefs(uint32_t n_parts, uint32_t n_knots) {
  return bt_fmt_boom_knots(n_parts) + 8u * n_knots;
}
/* Offset of knot k of curve c = bt_fmt_curve(mode, q) from the first coefficient. */
static inline uint32_t bt_fmt_coef(uint32_t curve, uint32_t n_knots, uint32_t k) {
  return BT_KNOT_COEF_BYTES * (curve * n_knots + k);
}
/* 72 + 8 n_parts + 200 n_knots (8 for the knot, 8 for each of 24 curves);
 * 64-bit so counts read from a hostile table cannot wrap. */
static inline uint64_t bt_fmt_boom_bytes(uint64_t n_knots, uint64_t n_parts) {
  return BT_BOOM_FIXED_BYTES + 8u * n_parts +
         (8u + BT_KNOT_COEF_BYTES * BT_CURVES_PER_BOOM) * n_knots;
}

/* ------------------------------------------------------------ pair section (sec. 4) */
#define BT_PAIR_BOOM_I 0u       /* u32 */
#define BT_PAIR_BOOM_J 4u       /* u32 */
#define BT_PAIR_MODE_I 8u       /* u32 */
#define BT_PAIR_MODE_J 12u      /* u32 */
#define BT_PAIR_N_I 16u         /* u32 */
#define BT_PAIR_N_J 20u         /* u32 */
#define BT_PAIR_FIXED_BYTES 24u /* then f64 xi nodes, f64 xj nodes, grid data */
#define BT_PAIR_NODE_BYTES 16u  /* one node of one quantity: f32 v, di, dj, dij */

static inline uint32_t bt_fmt_pair_xi(void) {
  return BT_PAIR_FIXED_BYTES;
}
static inline uint32_t bt_fmt_pair_xj(uint32_t n_i) {
  return BT_PAIR_FIXED_BYTES + 8u * n_i;
}
static inline uint32_t bt_fmt_pair_data(uint32_t n_i, uint32_t n_j) {
  return bt_fmt_pair_xj(n_i) + 8u * n_j;
}
/* Offset of node (a, b) of pair quantity q from the first grid value. */
static inline uint32_t bt_fmt_pair_node(uint32_t q, uint32_t n_i, uint32_t n_j, uint32_t a,
                                        uint32_t b) {
  return BT_PAIR_NODE_BYTES * ((q * n_i + a) * n_j + b);
}
/* 24 + 8 (n_i + n_j) + 176 n_i n_j. */
static inline uint64_t bt_fmt_pair_bytes(uint64_t n_i, uint64_t n_j) {
  return BT_PAIR_FIXED_BYTES + 8u * (n_i + n_j) +
         (uint64_t)BT_PAIR_NODE_BYTES * (uint32_t)BT_PQ_COUNT * n_i * n_j;
}

/* ------------------------------------------------------------ compact pair section (sec. 4b) */
#define BT_CPAIR_BOOM_I 0u       /* u32 */
#define BT_CPAIR_BOOM_J 4u       /* u32 */
#define BT_CPAIR_MODE_I 8u       /* u32 */
#define BT_CPAIR_MODE_J 12u      /* u32 */
#define BT_CPAIR_RANK 16u        /* u32: terms per tilt component */
#define BT_CPAIR_RESERVED 20u    /* u32, zero */
#define BT_CPAIR_FIXED_BYTES 24u /* then the terms */
#define BT_CPAIR_QUANTITIES 2u   /* BT_PQ_TX, BT_PQ_TY */

/* Offset of term k of tilt component q (0: tx, 1: ty) from the section
 * start: u at boom i's n_i knots, then v at boom j's n_j knots, each knot
 * a (f32 value, f32 d/dX) pair. */
static inline uint32_t bt_fmt_compact_term(uint32_t q, uint32_t k, uint32_t rank, uint32_t n_i,
                                           uint32_t n_j) {
  return BT_CPAIR_FIXED_BYTES + BT_KNOT_COEF_BYTES * ((q * rank + k) * (n_i + n_j));
}
/* 24 + 16 rank (n_i + n_j). */
static inline uint64_t bt_fmt_compact_bytes(uint64_t rank, uint64_t n_i, uint64_t n_j) {
  return BT_CPAIR_FIXED_BYTES + BT_KNOT_COEF_BYTES * BT_CPAIR_QUANTITIES * rank * (n_i + n_j);
}

/* ------------------------------------------------------------ whole table */
/* Header, directory and CRC; the sections come on top. */
static inline uint64_t bt_fmt_frame_bytes(uint64_t header_bytes, uint64_t n_sections) {
  return header_bytes + BT_DIR_ENTRY_BYTES * n_sections + BT_CRC_BYTES;
}

#endif
