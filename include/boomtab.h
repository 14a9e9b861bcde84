/* boomtab.h — the boomtab C99 table library: the whole API and its manual.
 *
 * A boomtab table (tables/FORMAT.md) holds the mass properties of one
 * spacecraft at one fuel fill fraction as functions of where a radial wire
 * boom broke or stopped deploying.  The library validates tables
 * (bt_table_load), evaluates mass properties for a boom state (bt_eval, and
 * between fuel states bt_eval_fuel), inverts one boom's MPA change into the
 * break location (bt_invert) and tells which boom broke, where and how sure
 * from the MPAs before and after (bt_locate).  Derivations, accuracy and
 * measured figures: docs/api.md.
 *
 * Rules every function keeps (a flight-code contract):
 *   - C99, libc and libm only; no heap, no global mutable state, no
 *     recursion, no abort.  Every loop is bounded by a constant or by a
 *     count the loader validated; each function below states its bound.
 *   - Re-entrant and thread-safe: a function touches only its arguments.  A
 *     loaded bt_table is read-only and may be shared by any number of threads.
 *   - Outputs are written only on BT_OK unless the function says otherwise.
 *   - Stack figures are the deepest static path inside the library (gcc
 *     -fstack-usage, -O2) on x86-64 / Cortex-M4; libm comes on top.
 *
 * Conventions:
 *   - Booms are 0-based (the command line is 1-based).  Every index and
 *     count is uint32_t; a mode is a uint32_t holding an enum bt_mode value,
 *     a quantity one holding an enum bt_quantity value.
 *   - Units: SI (m, kg, kg m^2, rad) unless a name says _deg.
 *   - Frame: the Observatory Coordinate System (OCS), nominal spin axis +Z.
 *   - Noise: every sigma is a 1-sigma named for its quantity.  mpa_sigma_rad
 *     is the MPA's 1-sigma per transverse axis of one observation (the
 *     project's convention everywhere); phi_sigma_rad is the 1-sigma of PHI,
 *     the angle between two MPAs (bt_phi_sigma_from_mpa_sigma converts).
 */
#ifndef BOOMTAB_H
#define BOOMTAB_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------ version
 * The library's semantic version, its single source (mk/install.mk reads
 * these lines for boomtab.pc).  Independent of the table format version. */
#define BT_VERSION_MAJOR 0
#define BT_VERSION_MINOR 3
#define BT_VERSION_PATCH 0
#define BT_VERSION_STR2_(a, b, c) #a "." #b "." #c
#define BT_VERSION_STR_(a, b, c) BT_VERSION_STR2_(a, b, c)
#define BT_VERSION_STRING BT_VERSION_STR_(BT_VERSION_MAJOR, BT_VERSION_MINOR, BT_VERSION_PATCH)

/* ------------------------------------------------------------ limits */
#define BT_FORMAT_MAJOR 1u      /* the loader rejects any other major */
#define BT_FORMAT_MINOR 1u      /* newest minor this library knows */
#define BT_MAX_BOOMS 8u         /* booms per table */
#define BT_MAX_PAIRS 32u        /* pair grids per table */
#define BT_MAX_KNOTS 1024u      /* knots per boom */
#define BT_MAX_PARTS 64u        /* part boundaries per boom */
#define BT_MAX_GRID 256u        /* nodes per pair-grid axis */
#define BT_MAX_COMPACT 112u     /* compact pair sections per table (28 pairs x 4 modes) */
#define BT_MAX_RANK 8u          /* terms per quantity of a compact pair section */
#define BT_MAX_TABLES 64u       /* tables in one table set (fuel states) */
#define BT_MAX_LENGTH_M 1.0e6   /* boom length bound, m */
#define BT_MIN_SPACING_M 1.0e-6 /* smallest knot / grid-node step, m */
#define BT_SEG_CELLS 64u        /* cells of a boom's knot index (bt_seg_index) */
#define BT_SEG_CROWDED 0x8000u  /* bt_seg_index.cell flag: two or more knots */
#define BT_NAME_BYTES 64u       /* spacecraft name field, NUL included */
#define BT_VERSION_BYTES 64u    /* generator version field, NUL included */
#define BT_NO_INDEX 0xFFFFFFFFu /* "no index" where an index field has none */

/* Tabulated quantities per boom and mode, in stored order. */
enum bt_quantity {
  BT_Q_TAU1 = 0, /* tan(phi1) of the MPA about this boom's own frame */
  BT_Q_TAU2,     /* tan(phi2) of the MPA about this boom's own frame */
  BT_Q_PHI,      /* net MPA change from intact, rad; non-increasing, 0 at L */
  BT_Q_CMX,
  BT_Q_CMY,
  BT_Q_CMZ, /* spacecraft CM, m */
  BT_Q_JXX,
  BT_Q_JYY,
  BT_Q_JZZ, /* inertia tensor about the CM, kg m^2 */
  BT_Q_JXY,
  BT_Q_JXZ,
  BT_Q_JYZ, /* tensor elements (= -integral xy dm) */
  BT_Q_COUNT
};

/* Pair-grid quantities (interaction terms), in stored order. */
enum bt_pair_quantity {
  BT_PQ_TX = 0,
  BT_PQ_TY, /* OCS tilt: m_x/m_z, m_y/m_z */
  BT_PQ_CMX,
  BT_PQ_CMY,
  BT_PQ_CMZ,
  BT_PQ_JXX,
  BT_PQ_JYY,
  BT_PQ_JZZ,
  BT_PQ_JXY,
  BT_PQ_JXZ,
  BT_PQ_JYZ,
  BT_PQ_COUNT
};

/* How a shortened boom is shortened. */
enum bt_mode {
  BT_MODE_SEVERED = 0,    /* the lost part is gone */
  BT_MODE_UNDEPLOYED = 1, /* the missing length sits on the spool (body) */
  BT_MODE_COUNT = 2
};

/* ------------------------------------------------------------ status codes
 * Every function that can fail returns an int status: 0 on success, else
 * one code per failure, the same code whatever the entry point.  Ranges:
 *     10..39   the table bytes break a rule of tables/FORMAT.md (bt_table_load)
 *     40..79   the arguments break a rule, or have no answer
 *     80..99   a numerical method failed
 *    100..119  the tables given together are not one table set, or the set
 *              cannot answer for the fuel asked
 * Unused values in these ranges are free for later codes.
 * BT_STATUS_LIST(X) calls X(name, value, text) once per code; the enum,
 * bt_strerror and the tests are generated from it. */
#define BT_STATUS_LIST(X)                                                                         \
  X(BT_OK, 0, "success")                                                                          \
  X(BT_E_TRUNCATED, 10, "table truncated: buffer shorter than its size fields")                   \
  X(BT_E_BAD_MAGIC, 11, "not a boomtab table (bad magic bytes)")                                  \
  X(BT_E_VERSION, 12, "unsupported table format major version")                                   \
  X(BT_E_SIZE_MISMATCH, 13, "table size fields disagree (header, directory, sections or length)") \
  X(BT_E_CRC, 14, "table CRC-32 mismatch (corrupted contents)")                                   \
  X(BT_E_COUNT, 15, "table count out of limits (booms, pairs, knots, parts or grid nodes)")       \
  X(BT_E_RESERVED, 16, "table reserved field or unknown required flag is not zero")               \
  X(BT_E_STRING, 17, "table text field not NUL-terminated and zero-padded")                       \
  X(BT_E_NONFINITE, 18, "table holds a NaN or infinite number")                                   \
  X(BT_E_RANGE, 19,                                                                               \
    "table value out of range (fuel fraction, mass, length, budget, flag, pair boom or mode, "    \
    "attachment on the axis)")                                                                    \
  X(BT_E_KNOTS, 20,                                                                               \
    "table knots or grid nodes not increasing from 0 to the boom length in steps >= 1 "           \
    "micrometre, or part ends out of (0, L]")                                                     \
  X(BT_E_NOT_MONOTONE, 21,                                                                        \
    "table monotone-flagged curve is not monotone (values or Fritsch-Carlson derivative bound)")  \
  X(BT_E_PHI_CURVE, 22,                                                                           \
    "table PHI curve not flagged non-increasing, negative, or not 0 at the boom tip")             \
  X(BT_E_DUPLICATE_PAIR, 23, "table has two pair grids for the same booms and modes")             \
  X(BT_E_NULL, 40, "required pointer argument is NULL")                                           \
  X(BT_E_NOT_LOADED, 41, "table view was not loaded successfully")                                \
  X(BT_E_INPUT_NONFINITE, 42, "input is NaN or infinite")                                         \
  X(BT_E_FRACTION, 43, "boom fraction outside [0, 1]")                                            \
  X(BT_E_BOOM_INDEX, 44, "boom index not in the table")                                           \
  X(BT_E_BOOM_COUNT, 45, "state boom count differs from the table's")                             \
  X(BT_E_MODE, 46, "boom mode is neither severed nor undeployed")                                 \
  X(BT_E_SIGMA, 47,                                                                               \
    "sigma out of range (must be > 0, or >= 0 for fuel and model sigma, and small enough that "   \
    "3 sigma and its square are finite)")                                                         \
  X(BT_E_UNSUPPORTED, 48, "unsupported state: three or more booms shortened")                     \
  X(BT_E_NO_PAIR_GRID, 49,                                                                        \
    "unsupported state: two booms shortened and the table has no pair grid for them and "         \
    "their modes")                                                                                \
  X(BT_E_NO_SOLUTION, 50, "no solution: PHI outside the boom's curve by more than its 3 sigma")   \
  X(BT_E_ZERO_VECTOR, 51, "direction vector is zero")                                             \
  X(BT_E_QUANTITY, 52, "curve quantity is not one of enum bt_quantity")                           \
  X(BT_E_LOCATION, 53, "break location outside [0, L] of its boom")                               \
  X(BT_E_DIRECTION, 54, "an MPA has a non-positive z component (tilt undefined)")                 \
  X(BT_E_PRIOR, 55, "no-break prior outside (0, 1)")                                              \
  X(BT_E_NO_FIT, 56, "the MPA shift lies outside every boom's curve (no hypothesis fits)")        \
  X(BT_E_NO_CONVERGENCE, 80, "eigen-solve did not converge within its sweep bound")               \
  X(BT_E_DEGENERATE, 81,                                                                          \
    "result undefined (degenerate tilt, non-finite CM, tensor or likelihood)")                    \
  X(BT_E_SET_COUNT, 100, "table set: no tables, or more than BT_MAX_TABLES")                      \
  X(BT_E_SET_SPACECRAFT, 101, "table set: tables of different spacecraft (hash differs)")         \
  X(BT_E_SET_GEOMETRY, 102, "table set: tables differ in boom count, length or attachment")       \
  X(BT_E_SET_FUEL_DUPLICATE, 103, "table set: two tables at the same fuel fraction")              \
  X(BT_E_FUEL_RANGE, 104, "fuel outside the tables' fuel range (never extrapolated)")

#define BT_STATUS_ENUM_(name, value, text) name = value,
enum bt_status { BT_STATUS_LIST(BT_STATUS_ENUM_) };
#undef BT_STATUS_ENUM_

/* bt_strerror — the text of a status code.
 *
 * A static, non-empty text for every code of BT_STATUS_LIST, distinct from
 * every other; "unknown boomtab status" for any other value.  Never NULL.
 *
 * Returns: the text.
 * Bounds: one pass over the codes of BT_STATUS_LIST; stack 8 B / 0 B. */
const char *bt_strerror(int status);

/* bt_crc32 — CRC-32 of a buffer (IEEE 802.3, reflected, as zlib's crc32()).
 *
 * Pass crc = 0 to start and the previous result to continue; "123456789"
 * gives 0xCBF43926.  A NULL buf returns crc unchanged.
 *
 * Returns: the CRC.
 * Bounds: 8 table look-ups per 8 bytes (slice-by-8, 8 KiB of const tables;
 * from 2 KiB two interleaved halves joined by <= 30 steps of 32); stack
 * 64 B / 44 B.  Built with -DBT_CRC_SMALL: one look-up per byte, 1 KiB of
 * tables, same values; stack 0 B on the Cortex-M4. */
uint32_t bt_crc32(uint32_t crc, const void *buf, size_t len);

/* ------------------------------------------------------------ table view
 * Filled by bt_table_load; plain data the caller allocates (5.5 KiB on
 * LP64).  Fields are documented so tools may read them; only bt_table_load
 * writes them.  Byte offsets are into the caller's buffer `bytes`. */

typedef struct bt_budget { /* achieved fit error, from the generator */
  double tilt_deg, cm_m, inertia_rel, pair_tilt_deg;
  uint32_t samples;
} bt_budget;

typedef struct bt_boom_view {
  double length_m;
  double attachment_m[3];
  double u[3], v[3]; /* tilt frame: unit XY of the attachment, Z x u */
  uint32_t n_knots, n_parts;
  uint32_t section_offset, section_bytes;
  uint32_t parts_offset;                      /* n_parts float64: part ends, ascending */
  uint32_t knots_offset;                      /* n_knots float64 */
  uint32_t coef_offset;                       /* float32 [mode][quantity][knot][y, dy] */
  int8_t monotone[BT_MODE_COUNT][BT_Q_COUNT]; /* +1, -1, 0 */
} bt_boom_view;

typedef struct bt_pair_view {
  uint32_t boom_i, boom_j; /* boom_i < boom_j */
  uint32_t mode_i, mode_j;
  uint32_t n_i, n_j; /* grid nodes per axis */
  uint32_t section_offset, section_bytes;
  uint32_t xi_offset, xj_offset; /* float64 nodes */
  uint32_t d_offset;             /* float32 [quantity][a][b][v, di, dj, dij] */
} bt_pair_view;

/* The knot index of one boom, built by bt_table_load from its knots: X in
 * [0, L] lies in cell (uint32_t)(X * scale), the last cell taking what
 * lands past it; cell[c] is how many of knots 1 .. n_knots-1 lie in
 * earlier cells, | BT_SEG_CROWDED when two or more lie in cell c.  A
 * curve look-up reads its segment from the cell with one knot compare (a
 * crowded cell searches the knots instead).  Last in bt_table, so the
 * fields before it keep short offsets on small targets. */
typedef struct bt_seg_index {
  double scale; /* BT_SEG_CELLS / length_m */
  uint16_t cell[BT_SEG_CELLS];
} bt_seg_index;

/* Which part of a table a load failure lies in (bt_table.fail_section). */
enum bt_section {
  BT_SECTION_HEADER = 0, /* the header, the directory, sizes and CRC */
  BT_SECTION_BOOM = 1,   /* boom section fail_index */
  BT_SECTION_PAIR = 2,   /* pair section fail_index */
  BT_SECTION_COMPACT = 3 /* compact pair section fail_index (format 1.1) */
};

/* A compact pair section (FORMAT.md sec. 4b): the OCS tilt interaction of
 * two booms shortened at once as `rank` separable terms on the booms' own
 * knots. */
typedef struct bt_compact_view {
  uint8_t boom_i, boom_j; /* boom_i < boom_j */
  uint8_t mode_i, mode_j;
  uint32_t rank;           /* 0 .. BT_MAX_RANK terms per tilt component */
  uint32_t section_offset; /* data of term (q, k) at section_offset +
                              bt_fmt_compact_term(q, k, rank, n_i, n_j) */
  uint32_t section_bytes;
} bt_compact_view;

typedef struct bt_table {
  const unsigned char *bytes; /* the caller's buffer (not copied) */
  size_t size;                /* = total_bytes */
  uint32_t loaded;            /* BT_TABLE_LOADED once valid, else 0 */
  uint16_t version_major, version_minor;
  uint32_t header_bytes;
  uint32_t boom_count, pair_count;
  uint32_t crc32;
  uint64_t spacecraft_hash;
  double fuel_fraction, total_mass_kg;
  bt_budget budget;
  double intact_cm_m[3];
  double intact_inertia[6];      /* xx yy zz xy xz yz, tensor elements */
  double intact_tilt[2];         /* tx, ty */
  const char *spacecraft_name;   /* NUL-terminated, inside `bytes` */
  const char *generator_version; /* NUL-terminated, inside `bytes` */
  bt_boom_view boom[BT_MAX_BOOMS];
  bt_pair_view pair[BT_MAX_PAIRS];
  uint32_t compact_count; /* compact pair sections (format 1.1; 0 in 1.0) */
  bt_compact_view compact[BT_MAX_COMPACT];
  /* Where a load failed (for messages only; BT_NO_INDEX where none). */
  uint32_t fail_offset;           /* byte offset of the field that broke the rule,
                                     or the buffer length for BT_E_TRUNCATED */
  uint32_t fail_section;          /* enum bt_section */
  uint32_t fail_index;            /* which boom or pair section (0-based) */
  uint32_t fail_mode;             /* the curve's enum bt_mode ... */
  uint32_t fail_quantity;         /* ... and enum bt_quantity */
  bt_seg_index seg[BT_MAX_BOOMS]; /* boom i's knot index (library 0.3.0) */
} bt_table;

#define BT_TABLE_LOADED 0x42544142u /* "BTAB" */

/* bt_table_load — validate table bytes and make a view of them.
 *
 * Checks `len` bytes at `buf` against tables/FORMAT.md in the order of its
 * sec. 6 (length and magic, major version, sizes, CRC-32, header fields,
 * directory, then every section: counts, sizes, finite values, knots,
 * monotone and PHI rules, pair uniqueness) and fills *t as a zero-copy view:
 * the buffer must stay unchanged for as long as the view is used.  `len`
 * must be exactly the table's size; no alignment is needed (reads are
 * byte-wise little-endian, so big-endian hosts read the same numbers).  *t
 * is written even on failure: loaded = 0 and fail_* say where.
 *
 * Returns: BT_OK; BT_E_NULL; the first load failure, 10..39.
 * Bounds: linear in the table size (one CRC pass, one pass over the
 * values, and one over each boom's knots for its index); stack 224 B /
 * 320 B. */
int bt_table_load(bt_table *t, const void *buf, size_t len);

/* bt_curve_eval — one tabulated curve at one location.
 *
 * Value and d/dX of quantity `quantity` of boom `boom` in mode `mode` at X =
 * x_m, clamped to [0, L]; between knots the cubic Hermite interpolant.
 *
 * Returns: BT_OK; BT_E_NULL, BT_E_NOT_LOADED, BT_E_BOOM_INDEX, BT_E_MODE,
 * BT_E_QUANTITY, BT_E_INPUT_NONFINITE.
 * Bounds: one index cell and one knot compare; in a cell holding two or
 * more knots one knot search instead (<= 40 knots: n / 4 + 3 compares;
 * more: <= 32 halvings); stack 112 B / 240 B. */
int bt_curve_eval(const bt_table *t, uint32_t boom, uint32_t mode, uint32_t quantity, double x_m,
                  double *y, double *dy);

/* ------------------------------------------------------------ evaluation */

typedef struct bt_boom_state {
  double fraction; /* remaining fraction f in [0, 1]; f < 1 is "shortened" */
  uint32_t mode;   /* enum bt_mode; checked even when f = 1 */
} bt_boom_state;

typedef struct bt_state {
  uint32_t n_booms;  /* must equal the table's boom_count */
  uint32_t ref_boom; /* reference boom for phi1/phi2 */
  bt_boom_state boom[BT_MAX_BOOMS];
} bt_state;

/* bt_state_init — a state with every boom intact.
 *
 * Sets n_booms, every one of the BT_MAX_BOOMS entries to fraction 1 in
 * severed mode, and reference boom 0.  A NULL s does nothing.
 *
 * Bounds: BT_MAX_BOOMS steps; stack 8 B / 0 B. */
void bt_state_init(bt_state *s, uint32_t n_booms);

typedef struct bt_eval_result {
  double cm_m[3];
  double inertia[3][3];        /* about the CM, OCS axes, tensor convention */
  double principal_moments[3]; /* the tensor's eigenvalues, descending */
  double principal_axes[3][3]; /* orthonormal frame: column 0 = mpa, columns
                                  1, 2 the transverse axes (bt_eval) */
  double mpa[3];               /* unit, mpa[2] > 0, from the tilt curves */
  double phi1_deg, phi2_deg;   /* MPA tilt about the reference boom's u, v */
  uint32_t n_shortened;        /* booms with f < 1 */
} bt_eval_result;

/* bt_eval — mass properties of a boom state.
 *
 * With every boom intact, the table's intact block; with one boom k short,
 * boom k's curves at X = f L (MPA ~ tau1 u_k + tau2 v_k + z); with two booms
 * i < j short, q_i(X_i) + q_j(X_j) - q_intact plus the interaction term of
 * the pair grid for (i, j, mode_i, mode_j), for CM, inertia and OCS tilt.
 * MPA from the tilt, phi1/phi2 = atan of its components about the
 * reference boom's u, v.  Principal moments: the eigenvalues of the
 * returned tensor J (within a few eps |J| of bt_eigen_sym3).  Principal
 * axes: the frame about the MPA, column 0 = mpa (the tilt's axis, whose
 * budget the table is validated against), columns 1, 2 the eigenvectors of
 * J restricted to the plane orthogonal to it (larger moment first, each
 * signed so its largest-magnitude component is positive).  A^T J A is
 * diagonal but for the MPA's row and column, whose two entries have the
 * root-sum-square |J m - (m^T J m) m|: the tilt's residual as an
 * eigenvector of J (on the shipped tables at most 1.4e-6 of the moment
 * gap; docs/api.md).  Three or more booms short are not tabulated.
 *
 * Returns: BT_OK; BT_E_NULL, BT_E_NOT_LOADED, BT_E_BOOM_COUNT,
 * BT_E_BOOM_INDEX (reference boom), BT_E_INPUT_NONFINITE, BT_E_FRACTION,
 * BT_E_MODE, BT_E_UNSUPPORTED, BT_E_NO_PAIR_GRID, BT_E_DEGENERATE.
 * Bounds: BT_MAX_BOOMS state checks, BT_MAX_PAIRS grid look-ups, 4 knot
 * searches, the frame and moments in a fixed sequence (bt_eigen_sym3 for
 * the moments when the tilt is more than 1e-4 of the moment gap from an
 * eigenvector of J); stack 672 B / 712 B. */
int bt_eval(const bt_table *t, const bt_state *s, bt_eval_result *out);

/* bt_pair_tilt — OCS tilt of the MPA with two booms shortened at once.
 *
 * (m_x/m_z, m_y/m_z) with boom_a broken at X = x_a in mode_a and boom_b at
 * x_b in mode_b (booms in either order), every other boom whole: the two
 * single-break tilts minus the intact one plus the interaction term, from
 * the table's compact pair section for the booms and modes (FORMAT.md
 * sec. 4b) or else from its full pair grid.  The one two-boom quantity
 * compact tables carry; bt_eval needs the full grid for CM and inertia.
 *
 * Returns: BT_OK; BT_E_NULL, BT_E_NOT_LOADED, BT_E_BOOM_INDEX (also for
 * boom_a = boom_b), BT_E_MODE, BT_E_INPUT_NONFINITE, BT_E_LOCATION,
 * BT_E_NO_PAIR_GRID.
 * Bounds: <= BT_MAX_COMPACT + BT_MAX_PAIRS section look-ups, 4 knot
 * searches, 4 BT_MAX_RANK terms. */
int bt_pair_tilt(const bt_table *t, uint32_t boom_a, uint32_t mode_a, double x_a, uint32_t boom_b,
                 uint32_t mode_b, double x_b, double tilt[2]);

/* bt_eigen_sym3 — eigen-decomposition of a symmetric 3x3 matrix.
 *
 * Cyclic Jacobi on the upper triangle; values descending, column k of
 * `vectors` the unit eigenvector of values[k], signed so that its
 * largest-magnitude component is positive.  Accurate for nearly equal
 * values (two close transverse moments).  bt_eval's moments are tested
 * against it and fall back to it when the table's tilt is far from an
 * eigenvector of its tensor.
 *
 * Returns: BT_OK; BT_E_NULL, BT_E_INPUT_NONFINITE, BT_E_NO_CONVERGENCE.
 * Bounds: BT_JACOBI_MAX_SWEEPS sweeps of 3 rotations; stack 352 B / 416 B. */
#define BT_JACOBI_MAX_SWEEPS 32
int bt_eigen_sym3(const double a[3][3], double values[3], double vectors[3][3]);

/* ------------------------------------------------------------ inversion */

typedef struct bt_invert_result {
  double x_m;           /* break location from the attachment */
  double f_b;           /* x_m / L */
  double dphi_dx;       /* PHI'(x_m), rad/m (<= 0) */
  double dphi;          /* the Delta PHI used: 3 phi_sigma_rad */
  double dx_3sigma_m;   /* paper Eq. 35: Delta PHI / |PHI'(x_m)|, capped at L */
  double interval_m[2]; /* [PHI^-1(phi + dphi), PHI^-1(phi - dphi)] in [0, L] */
  uint32_t clipped;     /* 1: phi lay outside [0, PHI(0)] (by less than dphi)
                           and x_m was set to the nearer end */
} bt_invert_result;

/* bt_invert — break location of one boom from its net MPA change.
 *
 * Solves PHI(X) = phi_rad on boom `boom`'s PHI curve in mode `mode` (paper
 * Eq. 35) with Delta PHI = 3 phi_sigma_rad, phi_sigma_rad being the 1-sigma
 * of PHI (from the MPA's 1-sigma per transverse axis:
 * bt_phi_sigma_from_mpa_sigma).  On a flat stretch the smallest X is
 * returned and the width is capped at L.  A phi outside [0, PHI(0)] by less
 * than Delta PHI clips to the nearer end.
 *
 * Returns: BT_OK; BT_E_NULL, BT_E_NOT_LOADED, BT_E_BOOM_INDEX, BT_E_MODE,
 * BT_E_INPUT_NONFINITE, BT_E_SIGMA, BT_E_NO_SOLUTION.
 * Bounds: 3 inversions of <= 32 bisection + 64 root steps, one curve look-up;
 * stack 288 B / 376 B. */
int bt_invert(const bt_table *t, uint32_t boom, uint32_t mode, double phi_rad, double phi_sigma_rad,
              bt_invert_result *out);

/* bt_phi_sigma_from_mpa_sigma — the 1-sigma of PHI from the MPA's.
 *
 * PHI is the angle between two MPA observations, each with 1-sigma
 * mpa_sigma_rad per transverse axis.  Following the paper (Eq. 35: Delta
 * PHI is twice the MPA's 3-sigma error) the two errors add linearly:
 * 2 mpa_sigma_rad.  Independent errors would add in quadrature (sqrt(2)
 * mpa_sigma_rad), so this is the conservative reading (docs/api.md).
 *
 * Returns: 2 mpa_sigma_rad, unchecked (bt_invert checks what it is given).
 * Bounds: no loop; stack 8 B / 8 B. */
double bt_phi_sigma_from_mpa_sigma(double mpa_sigma_rad);

/* bt_phi_from_mpa — PHI, the angle between two MPA directions.
 *
 * The vectors need not be unit; each is scaled by its largest component and
 * PHI = atan2(|a x b|, a . b), accurate for tiny and large angles.
 *
 * Returns: BT_OK, *phi_rad in [0, pi]; BT_E_NULL, BT_E_INPUT_NONFINITE,
 * BT_E_ZERO_VECTOR.
 * Bounds: no loop; stack 104 B / 192 B. */
int bt_phi_from_mpa(const double before[3], const double after[3], double *phi_rad);

/* ------------------------------------------------------------ table sets
 * The functions that take several tables (bt_fuel_select, bt_eval_fuel,
 * bt_locate, bt_locate_neg2ll) take a table set: tables of one spacecraft
 * at distinct fuel fill fractions, in any order. */

/* bt_table_set_check — whether tables form one table set.
 *
 * Checks that there are 1..BT_MAX_TABLES tables, each non-NULL and loaded,
 * with the spacecraft hash of the first, its geometry (boom count, every
 * boom's length and attachment, to 1e-9 m) and a fuel fraction no other
 * table has.  Every multi-table function runs this check first.  On
 * failure *bad_index (if not NULL) is the index of the first table that
 * failed, BT_NO_INDEX for a bad count; it is written always.
 *
 * Returns: BT_OK; BT_E_NULL, BT_E_SET_COUNT, BT_E_NOT_LOADED,
 * BT_E_SET_SPACECRAFT, BT_E_SET_GEOMETRY, BT_E_SET_FUEL_DUPLICATE.
 * Bounds: <= n_tables (4 BT_MAX_BOOMS + n_tables) comparisons; stack 16 B / 96 B. */
int bt_table_set_check(const bt_table *const tables[], uint32_t n_tables, uint32_t *bad_index);

/* ------------------------------------------------------------ fuel interpolation */

#define BT_FUEL_MAX_NODES 4u /* tables one interpolated result comes from */

/* bt_fuel_select — which tables bt_eval_fuel uses for a fuel, and weights.
 *
 * Exactly on a table's fuel fraction: that table alone, weight 1.
 * Otherwise the two tables bracketing `fuel` and the next ones outward,
 * nearest first, up to BT_FUEL_MAX_NODES, with the weights of the Lagrange
 * polynomial through their fractions (a cubic; one-sided near the ends of
 * the range).  idx[0..*n_used-1] index tables[] in ascending fuel; the
 * weights sum to 1.  A fuel outside the tables' range is refused.
 *
 * Returns: BT_OK; BT_E_NULL, the codes of bt_table_set_check,
 * BT_E_INPUT_NONFINITE, BT_E_FUEL_RANGE.
 * Bounds: bt_table_set_check, then <= 6 n_tables + 16 steps; stack 176 B / 244 B. */
int bt_fuel_select(const bt_table *const tables[], uint32_t n_tables, double fuel,
                   uint32_t idx[BT_FUEL_MAX_NODES], double weight[BT_FUEL_MAX_NODES],
                   uint32_t *n_used);

/* bt_eval_fuel — mass properties of a boom state at any fuel of a table set.
 *
 * bt_eval's tabulated quantities on each table bt_fuel_select picks, then
 * their weighted sum: CM, inertia tensor and OCS tilt (m_x/m_z, m_y/m_z);
 * principal moments, frame, MPA and phi1/phi2 are computed once, from the
 * interpolated tensor and tilt.
 * Exactly on a table's fuel, that table's bt_eval result bit for bit.
 *
 * Returns: BT_OK; the codes of bt_fuel_select and of bt_eval.
 * Bounds: bt_fuel_select, <= 4 times bt_eval's look-ups, one principal
 * frame and moments as bt_eval's; stack 864 B / 904 B. */
int bt_eval_fuel(const bt_table *const tables[], uint32_t n_tables, double fuel, const bt_state *s,
                 bt_eval_result *out);

/* ------------------------------------------------------------ break location
 * Which boom broke, where and how sure, from the whole 2-D MPA shift
 * s = t(after) - t(before), t = (m_x/m_z, m_y/m_z).  Hypotheses: no break,
 * and every boom and mode with X uniform on [0, L]; noise 2 mpa_sigma^2 +
 * model_sigma^2 per axis; a Gaussian fuel error marginalised exactly.  The
 * interval is the likelihood-ratio set {X : -2 ln L(X) <= min +
 * BT_LOCATE_DCHI2}, a union of segments.  Model, scan and integration:
 * docs/api.md and docs/locate.md. */

#define BT_LOCATE_MAX_SEGMENTS 8u /* interval segments per candidate */
#define BT_LOCATE_SUB 16u         /* scan cells per knot interval */
#define BT_LOCATE_MAX_STEPS 512u  /* integration steps per scan cell */
#define BT_LOCATE_DCHI2 9.0       /* likelihood-ratio level: 3 sigma, 1 dof */
#define BT_LOCATE_FIT_CHI2 40.0   /* best chi2 above this: no hypothesis fits */

typedef struct bt_locate_options {
  double mpa_sigma_rad;   /* the MPA's 1-sigma per transverse axis of each
                             observation, > 0 (default 0.001 deg) */
  double fuel_fraction;   /* fill fraction of the observations, inside the
                             tables' fuel range (no default: NaN) */
  double fuel_sigma;      /* its 1-sigma, absolute, >= 0 (default 0: known) */
  double prior_no_break;  /* prior of "no break", (0, 1) (default 0.5) */
  double model_sigma_rad; /* the tables' tilt error against the model,
                             1-sigma per transverse axis, >= 0 (default 0) */
} bt_locate_options;

/* bt_locate_options_init — the defaults above; a NULL o does nothing.
 * Bounds: no loop; stack 8 B / 0 B. */
void bt_locate_options_init(bt_locate_options *o);

typedef struct bt_locate_candidate {
  uint32_t boom;       /* 0-based */
  uint32_t mode;       /* enum bt_mode */
  double probability;  /* posterior */
  double log_evidence; /* ln of (1/L) int L(X) dX, same constant as no-break */
  double x_m, f_b;     /* maximum-likelihood X and X / L */
  double chi2_min;     /* shift chi2 r^T C^-1 r at x_m (2 dof) */
  uint32_t n_segments; /* 1..BT_LOCATE_MAX_SEGMENTS */
  uint32_t merged;     /* 1: more segments than room, the last ones joined */
  double segment_m[BT_LOCATE_MAX_SEGMENTS][2]; /* ascending [lo, hi] */
} bt_locate_candidate;

typedef struct bt_locate_result {
  double no_break_probability;
  double chi2_no_break;        /* |s|^2 / (2 mpa_sigma^2 + model_sigma^2) */
  double shift[2];             /* observed OCS tilt shift s */
  uint32_t table_lo, table_hi; /* the tables interpolated for the fuel */
  double fuel_weight;          /* weight of table_hi at the nominal fuel */
  uint32_t n_candidates;       /* boom_count * 2, by probability, descending */
  bt_locate_candidate candidate[BT_MAX_BOOMS * BT_MODE_COUNT];
} bt_locate_result;

/* bt_locate — which boom broke, where, and how sure.
 *
 * From the MPAs before and after (need not be unit; m_z > 0), on a table set
 * at the fuel opt->fuel_fraction: the posterior of no break and of every
 * boom and mode, each candidate's maximum-likelihood X and its
 * likelihood-ratio interval, sorted by probability.  The predicted shift is
 * interpolated linearly between the two tables bracketing the fuel, and the
 * fuel slope between its neighbours gives the fuel-error term; a fuel
 * outside the tables' range is refused.  When even the best hypothesis has
 * chi2 above BT_LOCATE_FIT_CHI2 the result is still written, for diagnosis.
 *
 * Returns: BT_OK; BT_E_NO_FIT (out written); BT_E_NULL, the codes of
 * bt_table_set_check, BT_E_INPUT_NONFINITE, BT_E_SIGMA, BT_E_FUEL_RANGE,
 * BT_E_PRIOR, BT_E_ZERO_VECTOR, BT_E_DIRECTION; BT_E_DEGENERATE (out
 * undefined) when table values so large that their squares overflow leave
 * no finite likelihood.
 * Bounds: per boom and mode (n_knots - 1) BT_LOCATE_SUB scan cells of
 * <= BT_LOCATE_MAX_STEPS integration steps plus <= 60 golden and 40
 * bisection steps, in a scan pass and an integration pass that runs at most
 * twice; stack 896 B / 864 B plus the caller's bt_locate_result (3000 B). */
int bt_locate(const bt_table *const tables[], uint32_t n_tables, const double before[3],
              const double after[3], const bt_locate_options *opt, bt_locate_result *out);

/* bt_locate_neg2ll — the likelihood bt_locate scans, at given locations.
 *
 * -2 ln L(X) of hypothesis (boom, mode) at the n_x locations x_m[] (each in
 * [0, L]), in bt_locate's constant (no break has chi2_no_break), so a
 * candidate's interval ends are where it equals its value at x_m plus
 * BT_LOCATE_DCHI2.  Same inputs and checks as bt_locate.  For plots and
 * checks.
 *
 * Returns: BT_OK; the codes of bt_locate except BT_E_NO_FIT, and
 * BT_E_BOOM_INDEX, BT_E_MODE, BT_E_LOCATION.
 * Bounds: n_x evaluations of 4 curve look-ups each; stack 464 B / 568 B. */
int bt_locate_neg2ll(const bt_table *const tables[], uint32_t n_tables, const double before[3],
                     const double after[3], const bt_locate_options *opt, uint32_t boom,
                     uint32_t mode, uint32_t n_x, const double *x_m, double *neg2ll);

/* ------------------------------------------------------------ two booms at once
 * Both break locations (X_i, X_j) of two booms shortened in one event, from
 * the same observation and noise as bt_locate, on the tables' pair
 * sections (compact or full: bt_pair_tilt's two-boom tilt).  Per
 * hypothesis (boom_i < boom_j, mode_i, mode_j): -2 ln L on a grid of each
 * boom's parts (BT_PAIR_MAIN_CELLS cells on the first part, the main wire,
 * BT_PAIR_PART_CELLS on each other), Gauss-Newton refinement of the
 * profiles' minima, the Fisher information at the best, and the consistent
 * set traced as the profile along the weak axis.  The method is the
 * generator's (gen/locate/two_boom.hpp), on the tables instead of the full
 * model; docs/api.md. */
#define BT_PAIR_MAIN_CELLS 24u  /* grid cells on a boom's first part */
#define BT_PAIR_PART_CELLS 4u   /* grid cells on each other part */
#define BT_PAIR_MAX_NODES 64u   /* grid nodes per boom (more parts: BT_E_UNSUPPORTED) */
#define BT_PAIR_CURVE_REFINE 3u /* profile slices per grid cell when refined */
#define BT_PAIR_MAX_STARTS 8u   /* profile minima refined */
#define BT_PAIR_MAX_CURVE (BT_PAIR_MAX_NODES * BT_PAIR_CURVE_REFINE)
#define BT_PAIR_DCHI2 11.829158  /* likelihood-ratio level: 99.73 %, 2 dof */
#define BT_PAIR_IDENT_EXTENT 0.1 /* identifiable: 3-sigma weak extent <= this x shorter L */

/* A point of the (X_i, X_j) plane with its -2 ln L. */
typedef struct bt_pair_point {
  double x_m[2];   /* X on boom_i, X on boom_j */
  double neg2ll;   /* -2 ln L, bt_locate's constant */
  double fisher_w; /* curve points: Fisher information across the curve, 1/m^2 */
} bt_pair_point;

/* bt_locate_pair's memory of one boom's last side of a two-boom tilt on
 * one table (kept in the caller's candidate, not on the stack; most
 * evaluations move one boom only).  Not a result. */
typedef struct bt_pair_side {
  const bt_table *table; /* NULL: empty */
  double x;
  double tilt[2];
  double terms[2 * BT_MAX_RANK];
} bt_pair_side;

typedef struct bt_pair_candidate {
  uint32_t boom_i, boom_j; /* boom_i < boom_j */
  uint32_t mode_i, mode_j;
  double x_m[2], f_b[2];          /* maximum likelihood, and X / L */
  double chi2_min, neg2ll_min;    /* at x_m */
  double fisher[2][2];            /* J^T C^-1 J at x_m, 1/m^2 */
  double eigenvalues[2];          /* of fisher, ascending */
  double weak_axis[2];            /* unit eigenvector of eigenvalues[0] */
  uint32_t rank;                  /* 0, 1 or 2 (2: smaller > 1e-12 larger) */
  double condition;               /* larger / smaller eigenvalue (inf below rank 2) */
  double sigma_m[2], correlation; /* from fisher^-1 (inf, 0 below rank 2) */
  double weak_extent_m;           /* sqrt(BT_PAIR_DCHI2 / eigenvalues[0]) */
  double interval_m[2][2];        /* x_m -+ sqrt(DCHI2 (F^-1)_aa), clipped to [0, L] */
  uint32_t identifiable;          /* 1: rank 2, weak extent and curve span small */
  uint32_t n_solutions;           /* distinct minima inside the set, best first */
  bt_pair_point solution[BT_PAIR_MAX_STARTS];
  uint32_t curve_along_first; /* 1: the curve is parameterised by X_i */
  uint32_t n_curve;           /* profile slices inside the set, by u ascending */
  bt_pair_point curve[BT_PAIR_MAX_CURVE];
  double log_evidence;  /* ln (1/(L_i L_j)) int int L, bt_locate's constant */
  double probability;   /* set by bt_pair_posterior */
  uint32_t evaluations; /* likelihood evaluations */
  /* The grid, kept as its two profiles: for node k of axis a (0: boom_i),
   * the other axis' node with the lowest -2 ln L and that value. */
  uint32_t n_nodes[2];
  uint32_t grid_best[2][BT_PAIR_MAX_NODES];
  double grid_f[2][BT_PAIR_MAX_NODES];
  double grid_x[2][BT_PAIR_MAX_NODES]; /* the nodes, m */
  bt_pair_side side[4][2];             /* scratch: per table read (up to 4) and boom */
} bt_pair_candidate;

/* bt_locate_pair — one two-boom hypothesis.
 *
 * Same observation, options and checks as bt_locate, for booms boom_a and
 * boom_b (either order; out holds them ascending) in modes mode_a, mode_b.
 * Every table of the set must hold a pair section for them.
 *
 * Returns: BT_OK; the codes of bt_locate except BT_E_NO_FIT;
 * BT_E_BOOM_INDEX (also for equal booms), BT_E_MODE, BT_E_NO_PAIR_GRID,
 * BT_E_UNSUPPORTED (a boom whose parts need more than BT_PAIR_MAX_NODES
 * grid nodes), BT_E_DEGENERATE (no finite likelihood on the grid).
 * Bounds: a grid of <= BT_PAIR_MAX_NODES^2 evaluations, <= 2
 * BT_PAIR_MAX_STARTS Gauss-Newton refinements of <= 30 steps, <=
 * BT_PAIR_MAX_CURVE profile slices of one scan and <= 40 golden steps;
 * stack: docs/api.md. */
int bt_locate_pair(const bt_table *const tables[], uint32_t n_tables, const double before[3],
                   const double after[3], const bt_locate_options *opt, uint32_t boom_a,
                   uint32_t mode_a, uint32_t boom_b, uint32_t mode_b, bt_pair_candidate *out);

/* bt_pair_posterior — two booms against no break and single breaks.
 *
 * Each pair candidate's probability among the n pairs (their evidences
 * with equal priors), and into *two_boom (if not NULL) the probability of
 * "two booms" against bt_locate's mixture of no break and every single
 * break, with prior prior_two_boom for two booms spread equally over the n
 * pair hypotheses, and single->no_break's prior prior_no_break (as given to
 * bt_locate).  The generator's `locate` combines them the same way.
 *
 * Returns: BT_OK; BT_E_NULL; BT_E_PRIOR (a prior outside (0, 1), n = 0);
 * BT_E_DEGENERATE (no finite evidence).  Bounds: 2 n + candidates sums. */
int bt_pair_posterior(const bt_locate_result *single, double prior_no_break, double prior_two_boom,
                      bt_pair_candidate *pairs, uint32_t n, double *two_boom);

#ifdef __cplusplus
}
#endif
#endif /* BOOMTAB_H */
